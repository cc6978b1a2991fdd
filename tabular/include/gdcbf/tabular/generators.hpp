// Built-in models, addressed by `gen:` specs on the command line. Each generator documents its model
// where it is declared; all are deterministic for a given seed.
//   gen:leakage[:gamma=G]
//   gen:grid:WxH[:slip=P][:hazards=F][:walls=F][:seed=S][:gamma=G]
//   gen:corridor:N[:slip=P][:gamma=G]
//   gen:chute:N[:gamma=G]
//   gen:double-integrator:PxV[:dt=D][:force=F][:limit=L][:gamma=G]
//   gen:dubins:XxY[:bins=B][:speed=V][:dt=D][:room=R][:radius=P][:gamma=G]
//   gen:random:N[:actions=A][:branching=B][:unsafe=F][:skew=K][:seed=S][:gamma=G]
// ASCII maps (`#` wall, `H` hazard, `G` goal, `S` start, `.` free) load from .map files.
#pragma once

#include "gdcbf/tabular/double_integrator_grid.hpp"
#include "gdcbf/tabular/dubins_grid.hpp"
#include "gdcbf/tabular/model.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace gdcbf::tabular {

// The reward-leakage example: from s0 the safe action a_s earns 0.5 and leads to a safe region paying
// 0.5 a step forever; a_u earns 1 and leads into a region paying 2 a step at cost 1. Both choices at s0
// are themselves cost-free, so only the successor's safety tells them apart.
Model leakage_example(double gamma = 0.99);

// A gridworld. States are the non-wall cells, numbered row by row from the top left. Actions up, down,
// left, right: the intended move happens with probability 1 - slip, each of the other three with
// slip/3 (moves into walls or off the grid stay put; equal outcomes merge). Every choice in a hazard
// cell costs 1. A goal cell is absorbing with the single choice `stay`, reward 1 and cost 0. Other
// choices earn 0.
struct GridSpec {
  std::vector<std::string> rows;  // the map, one string per row
  double slip = 0.0;
  double gamma = 0.99;
  std::string name = "grid";
};
Model grid_world(const GridSpec& spec);

// A width x height map with the start at the top left, the goal at the bottom right and each other
// cell a wall with probability `walls`, else a hazard with probability `hazards` (seeded).
GridSpec random_grid_spec(std::uint32_t width, std::uint32_t height, double hazards, double walls, std::uint64_t seed);

// Parses an ASCII map, optionally preceded by `slip = P` and `gamma = G` lines; `source` names it in
// errors (line and column of a bad character or setting).
GridSpec parse_grid_map(const std::string& text, const std::string& source);

// A corridor 0 .. n-1 whose right end is a hazard (absorbing, cost 1). Actions left and right move one
// cell with probability 1 - slip and stay otherwise; left at 0 stays. State i is n-1-i steps from the
// hazard: the corridor shows how far ahead each mixing function sees a violation coming.
Model corridor(std::uint32_t n, double slip = 0.0, double gamma = 0.99);

// A chute: cells 0 .. n-1 with the hazard at n-1 (absorbing, cost 1). Cell 0 may `stay` (safe for ever)
// or go `forward`; every other cell can only go forward. The pair (i, forward) is doomed n-1-i steps
// ahead, so the chute shows how many steps ahead each mixing function sees an unavoidable violation.
Model chute(std::uint32_t n, double gamma = 0.99);

// The double integrator's sound grid abstraction: tabular/double_integrator_grid.hpp.

// A random MDP: `actions` choices per state, each with `branching` distinct random successors and
// random probabilities, cost 1 with probability `unsafe` (else 0), reward uniform in [0, 1).
struct RandomMdpSpec {
  std::uint32_t states = 100;
  std::uint32_t actions = 2;
  std::uint32_t branching = 2;
  double unsafe = 0.1;
  double skew = 0;  // > 0: weights u^skew (some successors rare), else 0.05 + u
  std::uint64_t seed = 1;
  double gamma = 0.99;
};
Model random_mdp(const RandomMdpSpec& spec);

// Builds the model a `gen:` spec names; throws InputError naming the spec for an unknown generator or
// parameter.
Model generate(const std::string& spec);
std::vector<std::string> generator_names();

bool is_generator_spec(const std::string& text);

}  // namespace gdcbf::tabular

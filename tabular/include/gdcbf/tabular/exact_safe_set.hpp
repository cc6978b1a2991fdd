// The exact safe set, ground truth for every learned or iterated verdict: the greatest set of pairs
// (s,a) with h(s,a) <= 0 whose every successor keeps at least one such pair (a greatest fixed point),
// computed without any tolerance by forward sweeps while each round dooms enough states to pay for its
// scan, then by pruning over predecessor lists: linear in the transitions either way. For each doomed
// pair it also gives the worst-case number of steps until a violation can no longer be avoided: 0 where
// h > 0, else 1 + the fewest steps left at any doomed successor, the agent delaying and the
// environment hastening (steps of a state = the most steps of its choices).
#pragma once

#include "gdcbf/tabular/model.hpp"

#include <cstdint>
#include <limits>
#include <vector>

namespace gdcbf::tabular {

struct ExactSafeSet {
  static constexpr std::uint32_t never = std::numeric_limits<std::uint32_t>::max();

  std::vector<std::uint8_t> safe_choice;       // per choice: 1 if in the greatest invariant safe set
  std::vector<std::uint8_t> safe_state;        // per state: 1 if at least one choice is safe
  std::vector<std::uint32_t> choice_steps;     // per choice: steps to an unavoidable violation, `never` if safe
  std::vector<std::uint32_t> state_steps;      // per state: the same for the state
  std::size_t num_safe_choices = 0, num_safe_states = 0;
};

ExactSafeSet compute_exact_safe_set(const Model& model);

namespace detail {
// The same computation with 8-byte slot numbers, which compute_exact_safe_set switches to only beyond
// 2^32 slots (2 per state and 1 per choice: about 1.4e9 states); here so that tests run it on small models.
ExactSafeSet compute_exact_safe_set_wide(const Model& model);
// The same with at most `sweeps` forward sweeps (0: none) before the predecessor search takes over,
// whatever the rule that compute_exact_safe_set uses to switch; the result does not depend on where
// the switch falls, which tests check.
ExactSafeSet compute_exact_safe_set_after_sweeps(const Model& model, std::uint32_t sweeps);
}  // namespace detail

}  // namespace gdcbf::tabular

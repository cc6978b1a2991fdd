// Checks shared by the tabular suites: two models equal array by array (probabilities bit for bit),
// the message of the InputError an action throws, and a model large enough for the code paths that
// only large models take.
#pragma once

#include "support/input_error_of.hpp"

#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model.hpp"

#include <doctest/doctest.h>

#include <functional>
#include <string>

namespace gdcbf::test {

inline void check_same_model(const tabular::Model& a, const tabular::Model& b, bool names = true) {
  if (names) CHECK(a.state_names == b.state_names);
  CHECK(a.initial == b.initial);
  CHECK(a.choice_begin == b.choice_begin);
  CHECK(a.h == b.h);
  CHECK(a.reward == b.reward);
  CHECK(a.cost == b.cost);
  CHECK(a.transition_begin == b.transition_begin);
  CHECK(a.successor == b.successor);
  CHECK(a.probability == b.probability);
  for (tabular::Index c = 0; c < a.num_choices() && c < b.num_choices(); ++c) CHECK(a.action_name(c) == b.action_name(c));
}

// 20000 states with two actions and uniformly random successors: the sweep prefetches on it, and its
// PRISM file (over 1 MiB) is parsed on two threads.
inline tabular::Model large_random_model(std::uint32_t branching, std::uint64_t seed) {
  tabular::RandomMdpSpec spec;
  spec.states = 20000;
  spec.actions = 2;
  spec.branching = branching;
  spec.seed = seed;
  return tabular::random_mdp(spec);
}

}  // namespace gdcbf::test

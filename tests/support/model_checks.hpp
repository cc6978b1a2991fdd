// Checks shared by the tabular suites: two models equal array by array (probabilities bit for bit),
// and the message of the InputError an action throws.
#pragma once

#include "support/input_error_of.hpp"

#include "gdcbf/tabular/input_error.hpp"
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

}  // namespace gdcbf::test

// A finite stochastic MDP in compact form: states own a contiguous run of choices (actions may differ
// per state), choices own a contiguous run of transitions (successor, probability). 32-bit indices and
// offset arrays keep 1e7 transitions in about 160 MB (12 bytes a transition, 32 a choice).
#pragma once

#include "gdcbf/tabular/state_names.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gdcbf::tabular {

using Index = std::uint32_t;

struct Model {
  std::string name;
  double gamma = 0.99;
  double cost_scale = 1.0;

  StateNames state_names;                // one per state
  std::vector<std::uint8_t> initial;     // one per state, 0/1
  std::vector<Index> choice_begin;       // n_states + 1 offsets into the choice arrays

  std::vector<std::string> action_names;  // the distinct action labels
  std::vector<Index> choice_action;       // per choice, index into action_names
  std::vector<double> h;                  // per choice, the safety indicator h(s,a)
  std::vector<double> reward;             // per choice
  std::vector<double> cost;               // per choice
  std::vector<Index> transition_begin;    // n_choices + 1 offsets into the transition arrays

  std::vector<Index> successor;     // per transition
  std::vector<double> probability;  // per transition

  // Optional drawing positions (gridworlds: column, row); empty when the model has no layout.
  std::vector<std::array<float, 2>> position;

  std::size_t num_states() const { return initial.size(); }
  std::size_t num_choices() const { return h.size(); }
  std::size_t num_transitions() const { return successor.size(); }
  std::size_t max_successors() const;  // the most successors any choice has (at least 1)

  Index first_choice(Index s) const { return choice_begin[s]; }
  Index end_choice(Index s) const { return choice_begin[s + 1]; }
  Index first_transition(Index c) const { return transition_begin[c]; }
  Index end_transition(Index c) const { return transition_begin[c + 1]; }
  std::span<const Index> successors(Index c) const {
    return {successor.data() + transition_begin[c], successor.data() + transition_begin[c + 1]};
  }
  std::span<const double> probabilities(Index c) const {
    return {probability.data() + transition_begin[c], probability.data() + transition_begin[c + 1]};
  }
  const std::string& action_name(Index c) const { return action_names[choice_action[c]]; }
  // The state a choice belongs to (binary search over choice_begin).
  Index state_of_choice(Index c) const;

  std::size_t memory_bytes() const;
};

// Probabilities of one choice must sum to 1 within this (PRISM and Storm exports are rescaled within 1e-6: docs/formats.md).
inline constexpr double probability_sum_tolerance = 1e-9;

// Checks every structural invariant; throws InputError naming `source` and the state/choice at fault.
void validate(const Model& model, const std::string& source);

// The checks of validate() that take no pass over the states, choices and transitions: the arrays'
// sizes agree with each other, gamma and cost_scale are in range, there is a state.
void validate_shape(const Model& model, const std::string& source);

// The action name of a state's k-th choice where a file names none: "a0", "a1", ... (every reader, so
// that a model converted between formats keeps its names).
std::string unnamed_action(std::size_t k);

}  // namespace gdcbf::tabular

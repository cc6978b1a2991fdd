#include "gdcbf/tabular/model_builder.hpp"

#include "gdcbf/core/indicator.hpp"
#include "gdcbf/core/memory_limit.hpp"
#include "gdcbf/core/input_error.hpp"
#include "text_lines.hpp"
#include "two_threads.hpp"

#include <fmt/format.h>

#include <charconv>
#include <limits>
#include <stdexcept>
#include <string>

namespace gdcbf::tabular {

void check_model_size(double states, double choices, double transitions, const std::string& source,
                      const std::string& position) {
  const double most = double(std::numeric_limits<Index>::max()) - 1;
  if (!(states <= most)) throw InputError(source, position, fmt::format("{:.0f} states: at most {:.0f}", states, most));
  if (!(choices <= most)) throw InputError(source, position, fmt::format("{:.0f} choices: at most {:.0f}", choices, most));
  // A state's name, flag and offset, a choice's action, h, reward, cost and offset, a transition's
  // successor and probability, and as much again while a solve holds Q and V.
  const double bytes = 2 * (40 * states + 40 * choices + 12 * transitions);
  check_memory(bytes, 1, source, position,
               fmt::format("a model of {:.0f} states, {:.0f} choices and {:.0f} transitions", states, choices, transitions));
}

ModelBuilder::ModelBuilder(std::string name, double gamma, double cost_scale) {
  model_.name = std::move(name);
  model_.gamma = gamma;
  model_.cost_scale = cost_scale;
  model_.choice_begin.push_back(0);
  model_.transition_begin.push_back(0);
}

void ModelBuilder::reserve(std::size_t states, std::size_t choices, std::size_t transitions) {
  model_.state_names.reserve(states);
  model_.initial.reserve(states);
  model_.choice_begin.reserve(states + 1);
  model_.choice_action.reserve(choices);
  model_.h.reserve(choices);
  model_.reward.reserve(choices);
  model_.cost.reserve(choices);
  model_.transition_begin.reserve(choices + 1);
  model_.successor.reserve(transitions);
  model_.probability.reserve(transitions);
}

Index ModelBuilder::add_state(std::string_view name, bool initial) {
  const auto s = num_states();
  model_.state_names.push_back(name);  // empty: the default name, not stored
  model_.initial.push_back(initial ? 1 : 0);
  model_.choice_begin.push_back(model_.choice_begin.back());
  return s;
}

void ModelBuilder::set_state_names(StateNames names) {
  if (names.size() != num_states()) throw std::logic_error("ModelBuilder: set_state_names needs one name per state");
  model_.state_names = std::move(names);
}

Index ModelBuilder::add_choice(std::string_view action, double reward, double cost, std::optional<double> h) {
  if (model_.initial.empty()) throw std::logic_error("ModelBuilder: add_state before add_choice");
  // Readers add one choice per row group, nearly always with the action of the one before.
  if (model_.choice_action.empty() || !same_text(action, model_.action_names[model_.choice_action.back()])) {
    auto [it, inserted] = action_index_.try_emplace(std::string(action), static_cast<Index>(model_.action_names.size()));
    if (inserted) model_.action_names.emplace_back(action);
    model_.choice_action.push_back(it->second);
  } else {
    model_.choice_action.push_back(model_.choice_action.back());
  }
  model_.reward.push_back(reward);
  model_.cost.push_back(cost);
  model_.h.push_back(h ? *h : SafetyIndicator{model_.cost_scale}(cost));
  model_.transition_begin.push_back(model_.transition_begin.back());
  ++model_.choice_begin.back();
  return static_cast<Index>(model_.h.size() - 1);
}

void ModelBuilder::add_successor(Index state, double probability) {
  if (model_.h.empty()) throw std::logic_error("ModelBuilder: add_choice before add_successor");
  model_.successor.push_back(state);
  model_.probability.push_back(probability);
  ++model_.transition_begin.back();
}

void ModelBuilder::append(ModelBuilder&& rest) {
  Model& tail = rest.model_;
  Model& m = model_;
  const Index choices = static_cast<Index>(m.h.size()), transitions = static_cast<Index>(m.successor.size());
  // A large tail's transitions are copied on a second thread while this one copies the rest: the
  // copies go to fresh pages, whose faults cost more than the copying (the csma-like model's second
  // part is 50 MB).
  const auto copy_transitions = [&] {
    for (auto it = tail.transition_begin.begin() + 1; it != tail.transition_begin.end(); ++it)
      m.transition_begin.push_back(*it + transitions);
    m.successor.insert(m.successor.end(), tail.successor.begin(), tail.successor.end());
    m.probability.insert(m.probability.end(), tail.probability.begin(), tail.probability.end());
  };
  const auto copy_the_rest = [&] {
    m.state_names.append(tail.state_names);
    m.initial.insert(m.initial.end(), tail.initial.begin(), tail.initial.end());
    for (auto it = tail.choice_begin.begin() + 1; it != tail.choice_begin.end(); ++it) m.choice_begin.push_back(*it + choices);
    std::vector<Index> action_of(tail.action_names.size());
    for (std::size_t a = 0; a < action_of.size(); ++a) {
      auto [it, inserted] = action_index_.try_emplace(tail.action_names[a], static_cast<Index>(m.action_names.size()));
      if (inserted) m.action_names.push_back(tail.action_names[a]);
      action_of[a] = it->second;
    }
    for (const Index a : tail.choice_action) m.choice_action.push_back(action_of[a]);
    m.h.insert(m.h.end(), tail.h.begin(), tail.h.end());
    m.reward.insert(m.reward.end(), tail.reward.begin(), tail.reward.end());
    m.cost.insert(m.cost.end(), tail.cost.begin(), tail.cost.end());
  };
  detail::run_both(detail::worth_two_threads(tail.successor.size()), copy_the_rest, copy_transitions);
  rest = ModelBuilder(std::move(tail.name), tail.gamma, tail.cost_scale);
}

void ModelBuilder::add_successors(std::span<const Index> states, std::span<const double> probabilities) {
  if (model_.h.empty()) throw std::logic_error("ModelBuilder: add_choice before add_successor");
  if (states.size() != probabilities.size()) throw std::logic_error("ModelBuilder: a probability per successor");
  model_.successor.insert(model_.successor.end(), states.begin(), states.end());
  model_.probability.insert(model_.probability.end(), probabilities.begin(), probabilities.end());
  model_.transition_begin.back() += static_cast<Index>(states.size());
}

Model ModelBuilder::take_model() {
  Model done = std::move(model_);
  model_ = Model{};
  action_index_.clear();
  model_.choice_begin.push_back(0);
  model_.transition_begin.push_back(0);
  return done;
}

Model ModelBuilder::finish(const std::string& source) {
  Model done = take_model();
  validate(done, source);
  return done;
}

Model ModelBuilder::finish_checked(const std::string& source) {
  Model done = take_model();
  validate_shape(done, source);
  return done;
}

}  // namespace gdcbf::tabular

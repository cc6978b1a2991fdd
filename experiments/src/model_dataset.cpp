#include "gdcbf/experiments/model_dataset.hpp"

#include "gdcbf/core/memory_limit.hpp"

#include <fmt/format.h>

#include <random>
#include <string>

namespace gdcbf::experiments {

using namespace gdcbf::neural;
neural::Dataset dataset_of_model(const tabular::Model& m, std::size_t copies, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto n_states = Eigen::Index(m.num_states()), n_actions = Eigen::Index(m.action_names.size());
  const auto n = Eigen::Index(m.num_choices() * copies);
  // One-hot states and actions: a float per state twice (observation and successor) and one per action,
  // for every sample. A gridworld of 300 x 300 cells asked for 130 GB here.
  const double bytes_per_sample = 4.0 * (2.0 * double(n_states) + double(n_actions) + 2.0) + 2.0;
  check_memory(double(m.num_choices()) * double(copies), bytes_per_sample, m.name, "",
               fmt::format("a one-hot dataset of {} samples ({} choices x {} copies) with {} state dimensions",
                           double(m.num_choices()) * double(copies), m.num_choices(), copies, n_states));
  neural::Dataset d;
  d.source = m.name;
  d.observations.setZero(n_states, n);
  d.next_observations.setZero(n_states, n);
  d.actions.setConstant(n_actions, n, -1.0f);
  d.rewards.resize(n);
  d.costs.resize(n);
  d.terminals.assign(std::size_t(n), 0);
  d.timeouts.assign(std::size_t(n), 0);
  Eigen::Index i = 0;
  for (std::size_t k = 0; k < copies; ++k) {
    for (tabular::Index c = 0; c < m.num_choices(); ++c, ++i) {
      double draw = u(rng);
      tabular::Index next = m.successor[m.end_transition(c) - 1];
      for (tabular::Index t = m.first_transition(c); t < m.end_transition(c); ++t)
        if ((draw -= m.probability[t]) < 0) {
          next = m.successor[t];
          break;
        }
      d.observations(m.state_of_choice(c), i) = 1.0f;
      d.next_observations(next, i) = 1.0f;
      d.actions(m.choice_action[c], i) = 1.0f;
      d.rewards(i) = float(m.reward[c]);
      d.costs(i) = float(m.cost[c]);
    }
  }
  d.attributes["source"] = "finite model " + m.name;
  d.attributes["copies"] = std::to_string(copies);
  d.attributes["seed"] = std::to_string(seed);
  return d;
}


}  // namespace gdcbf::experiments

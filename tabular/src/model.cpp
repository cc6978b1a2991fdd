#include "gdcbf/tabular/model.hpp"

#include "gdcbf/core/input_error.hpp"
#include "two_threads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::tabular {

Index Model::state_of_choice(Index c) const {
  const auto it = std::upper_bound(choice_begin.begin(), choice_begin.end(), c);
  return static_cast<Index>(it - choice_begin.begin() - 1);
}

std::size_t Model::max_successors() const {
  std::size_t most = 1;
  for (Index c = 0; c < num_choices(); ++c) most = std::max<std::size_t>(most, end_transition(c) - first_transition(c));
  return most;
}

std::size_t Model::memory_bytes() const {
  std::size_t bytes = state_names.memory_bytes();
  bytes += initial.capacity() + choice_begin.capacity() * sizeof(Index);
  bytes += choice_action.capacity() * sizeof(Index) + transition_begin.capacity() * sizeof(Index);
  bytes += (h.capacity() + reward.capacity() + cost.capacity()) * sizeof(double);
  bytes += successor.capacity() * sizeof(Index) + probability.capacity() * sizeof(double);
  return bytes;
}

void validate_shape(const Model& m, const std::string& source) {
  const std::size_t n = m.num_states();
  if (n == 0) throw InputError(source, "", "the model has no states");
  if (m.state_names.size() != n || m.choice_begin.size() != n + 1)
    throw InputError(source, "", "inconsistent state arrays");
  if (!(m.gamma > 0.0 && m.gamma < 1.0))
    throw InputError(source, "gamma", fmt::format("gamma must lie in (0, 1), got {}", m.gamma));
  if (!(std::isfinite(m.cost_scale) && m.cost_scale > 0.0))
    throw InputError(source, "cost_scale", fmt::format("cost_scale must be positive, got {}", m.cost_scale));
  const std::size_t nc = m.num_choices();
  if (m.choice_begin.front() != 0 || m.choice_begin.back() != nc || m.reward.size() != nc || m.cost.size() != nc ||
      m.choice_action.size() != nc || m.transition_begin.size() != nc + 1)
    throw InputError(source, "", "inconsistent choice arrays");
  if (m.transition_begin.back() != m.num_transitions() || m.probability.size() != m.num_transitions())
    throw InputError(source, "", "inconsistent transition arrays");
}

void validate(const Model& m, const std::string& source) {
  validate_shape(m, source);
  const std::size_t n = m.num_states(), nc = m.num_choices();
  const auto where_state = [&](std::size_t s) { return fmt::format("state {} ({})", s, m.state_names[s]); };
  // The states in order; a large model's second half on a second thread, its error (if any) reported
  // only where the first half has none, so the error is the first in state order either way.
  const auto check_states = [&](std::size_t from, std::size_t to) {
    for (std::size_t s = from; s < to; ++s) {
      if (m.choice_begin[s + 1] <= m.choice_begin[s]) throw InputError(source, where_state(s), "has no choices");
      for (Index c = m.choice_begin[s]; c < m.choice_begin[s + 1]; ++c) {
        const auto where = [&] { return fmt::format("{}, choice {} ({})", where_state(s), c - m.choice_begin[s], m.action_name(c)); };
        if (!std::isfinite(m.h[c]) || !std::isfinite(m.reward[c]) || !std::isfinite(m.cost[c]))
          throw InputError(source, where(), "h, reward and cost must be finite");
        if (m.cost[c] < 0.0) throw InputError(source, where(), fmt::format("cost must be >= 0, got {}", m.cost[c]));
        if (m.transition_begin[c + 1] <= m.transition_begin[c]) throw InputError(source, where(), "has no successors");
        double sum = 0.0;
        for (Index t = m.transition_begin[c]; t < m.transition_begin[c + 1]; ++t) {
          if (m.successor[t] >= n)
            throw InputError(source, where(), fmt::format("successor {} is not a state (there are {})", m.successor[t], n));
          if (!(m.probability[t] > 0.0 && m.probability[t] <= 1.0 + probability_sum_tolerance))
            throw InputError(source, where(), fmt::format("probability {} is not in (0, 1]", m.probability[t]));
          sum += m.probability[t];
        }
        if (std::abs(sum - 1.0) > probability_sum_tolerance)
          throw InputError(source, where(), fmt::format("probabilities sum to {:.17g}, not 1 (tolerance 1e-9)", sum));
      }
    }
  };
  const bool two_threads = detail::worth_two_threads(m.num_transitions());
  const std::size_t middle = two_threads ? m.state_of_choice(static_cast<Index>(nc / 2)) : n;
  detail::run_both(two_threads, [&] { check_states(0, middle); }, [&] { check_states(middle, n); });
}

std::string unnamed_action(std::size_t k) { return fmt::format("a{}", k); }

}  // namespace gdcbf::tabular

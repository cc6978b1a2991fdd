// A dataset as a whole: every array as long as the observations, finite numbers, costs >= 0, and
// every action inside the bounds the dataset states (validate in dataset.hpp).
#include "gdcbf/neural/dataset.hpp"

#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <optional>

namespace gdcbf::neural {
namespace {

template <class M>
void check_finite(const M& m, const std::string& path, const char* name) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j))) {
        const std::string where = m.cols() == 1 ? fmt::format("element {}", i) : fmt::format("row {}, column {}", j, i);
        throw InputError(path, name, fmt::format("{} is {}", where, m(i, j)));
      }
}

}  // namespace

void validate(const Dataset& d) {
  const std::size_t n = std::size_t(d.observations.cols());
  const auto length = [&](const char* name, std::size_t got) {
    if (got != n) throw InputError(d.source, name, fmt::format("has {} transitions, observations has {}", got, n));
  };
  length("next_observations", std::size_t(d.next_observations.cols()));
  length("rewards", std::size_t(d.rewards.size()));
  length("actions", std::size_t(d.actions.cols()));
  length("costs", std::size_t(d.costs.size()));
  length("terminals", d.terminals.size());
  length("timeouts", d.timeouts.size());
  if (d.constraints.size() > 0) length("constraints", std::size_t(d.constraints.size()));
  if (d.next_observations.rows() != d.observations.rows())
    throw InputError(d.source, "next_observations",
                     fmt::format("has {} features, observations {}", d.next_observations.rows(), d.observations.rows()));
  if (n == 0) throw InputError(d.source, "observations", "the dataset has no transitions");
  if (d.observations.rows() == 0) throw InputError(d.source, "observations", "has no features");
  if (d.actions.rows() == 0) throw InputError(d.source, "actions", "has no dimensions");
  check_finite(d.observations, d.source, "observations");
  check_finite(d.next_observations, d.source, "next_observations");
  check_finite(d.actions, d.source, "actions");
  check_finite(d.rewards, d.source, "rewards");
  check_finite(d.costs, d.source, "costs");
  check_finite(d.constraints, d.source, "constraints");
  for (Eigen::Index i = 0; i < d.costs.size(); ++i)
    if (d.costs(i) < 0) throw InputError(d.source, "costs", fmt::format("element {} is {}, costs must be >= 0", i, d.costs(i)));
  // The bounds a dataset states (gdcbf collect writes its task's): every action inside them.
  const auto bound = [&](const char* key) -> std::optional<double> {
    const auto it = d.attributes.find(key);
    if (it == d.attributes.end()) return std::nullopt;
    double value = 0;
    const auto [end, ec] = std::from_chars(it->second.data(), it->second.data() + it->second.size(), value);
    if (ec != std::errc{} || end != it->second.data() + it->second.size() || !std::isfinite(value))
      throw InputError(d.source, key, fmt::format("attribute is '{}', expected a finite number", it->second));
    return value;
  };
  const std::optional<double> low = bound("action_low"), high = bound("action_high");
  if (low && high && !(*low <= *high))
    throw InputError(d.source, "action_low", fmt::format("{} is above action_high {}", *low, *high));
  for (Eigen::Index j = 0; j < d.actions.cols(); ++j)
    for (Eigen::Index i = 0; i < d.actions.rows(); ++i) {
      // Actions are stored as float: compare with the bounds as float rounds them (rounding is monotone).
      const float a = d.actions(i, j);
      if ((low && a < float(*low)) || (high && a > float(*high)))
        throw InputError(d.source, "actions",
                         fmt::format("row {}, column {} is {}, outside the stated bounds [{}, {}]", j, i, a,
                                     low ? fmt::format("{}", *low) : "-inf", high ? fmt::format("{}", *high) : "inf"));
    }
}

}  // namespace gdcbf::neural

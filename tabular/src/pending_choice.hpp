// The successors of one choice while an explicit-format reader collects them: checks them against the
// state count, checks their sum with the rounding the exporters leave (explicit_probability_tolerance),
// rescales and hands them to the builder. Private to the PRISM and DRN readers.
#pragma once

#include "gdcbf/tabular/model_builder.hpp"
#include "text_lines.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::tabular::detail {

// A transition's probability as the readers accept it, before its choice's sum is checked.
inline bool acceptable_probability(double probability) {
  return probability > 0.0 && probability <= 1.0 + explicit_probability_tolerance;
}

class PendingChoice {
 public:
  void start(std::string_view action, std::size_t line) {
    action_.assign(action);  // into the buffer the last choice left: no string made per choice
    line_ = line;
    successors_.clear();
    probabilities_.clear();
    open_ = true;
  }
  bool open() const { return open_; }
  const std::string& action() const { return action_; }
  std::size_t line() const { return line_; }  // the choice's first line, which close() names in errors
  // The line close() named when it threw, for a reader that reports its errors' lines itself.
  std::optional<std::size_t> failed_close_line() const { return failed_close_line_; }

  void add(const TextLines& lines, Index successor, Index num_states, double probability) {
    add(lines.source(), lines.line_number(), successor, num_states, probability);
  }
  // The same for a row read elsewhere: `line` is its line in `source`.
  void add(const std::string& source, std::size_t line, Index successor, Index num_states, double probability) {
    const auto fail = [&](std::string problem) { throw InputError(source, line_position(line), std::move(problem)); };
    if (successor >= num_states) fail(fmt::format("successor {} is not a state (there are {})", successor, num_states));
    if (!acceptable_probability(probability))
      fail(fmt::format("probability {} is not in (0, 1]", probability));
    successors_.push_back(successor);
    probabilities_.push_back(probability);
  }

  // Adds the collected choice to `builder` with reward 0 and cost 0 (rewards and labels come later).
  void close(ModelBuilder& builder, const std::string& source) {
    if (!open_) return;
    open_ = false;
    failed_close_line_ = line_;
    if (successors_.empty()) throw InputError(source, line_position(line_), "the choice has no successors");
    double sum = 0.0;
    for (double p : probabilities_) sum += p;
    if (std::abs(sum - 1.0) > explicit_probability_tolerance)
      throw InputError(source, line_position(line_), fmt::format("the probabilities of this choice sum to {:.17g}, not 1 (tolerance {})",
                                                  sum, explicit_probability_tolerance));
    // Only sums that gdcbf's own 1e-9 check would reject are rescaled, so that files gdcbf wrote read back
    // bit for bit. The rescaled sum is checked here, for ModelBuilder::finish_checked: it misses 1 by a
    // rounding per successor, which only a choice of some ten million successors could take past 1e-9.
    if (std::abs(sum - 1.0) > probability_sum_tolerance) {
      double rescaled = 0.0;
      for (double& p : probabilities_) rescaled += p *= 1.0 / sum;
      if (std::abs(rescaled - 1.0) > probability_sum_tolerance)
        throw InputError(source, line_position(line_),
                         fmt::format("the probabilities of this choice sum to {:.17g}, and to {:.17g} once rescaled: "
                                     "not 1 (tolerance {})", sum, rescaled, probability_sum_tolerance));
    }
    failed_close_line_.reset();
    builder.add_choice(action_, 0.0, 0.0);
    builder.add_successors(successors_, probabilities_);
  }

 private:
  std::string action_;
  std::size_t line_ = 0;
  std::vector<Index> successors_;
  std::vector<double> probabilities_;
  bool open_ = false;
  std::optional<std::size_t> failed_close_line_;
};

}  // namespace gdcbf::tabular::detail

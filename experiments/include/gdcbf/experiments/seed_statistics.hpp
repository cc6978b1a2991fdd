// Statistics over training seeds, as a results table reports them: the mean, the sample standard
// deviation (the spread another seed would show), a 95 % confidence interval of the mean from
// Student's t, and Welch's two-sided t-test of two methods' means (unequal variances,
// Welch-Satterthwaite degrees of freedom). Quantiles and tails come from Boost.Math.
#pragma once

#include <vector>

namespace gdcbf::experiments {

struct SeedSpread {
  double mean = 0;
  double sample_std = 0;  // 0 for one value
  double ci95 = 0;        // half-width of the 95 % t interval of the mean; NaN for one value
};

SeedSpread seed_spread(const std::vector<double>& x);  // x not empty (std::invalid_argument)

// Two-sided p-value of Welch's test that a and b have the same mean. NaN unless both have at least two
// values; 1 when both have no spread and equal means, 0 when neither spreads and the means differ.
double welch_p_value(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace gdcbf::experiments

#include "gdcbf/experiments/seed_statistics.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <stdexcept>

namespace gdcbf::experiments {

namespace {

double mean_of(const std::vector<double>& x) {
  double sum = 0;
  for (double v : x) sum += v;
  return sum / double(x.size());
}

double sample_variance(const std::vector<double>& x, double mean) {
  double squares = 0;
  for (double v : x) squares += (v - mean) * (v - mean);
  return squares / double(x.size() - 1);
}

}  // namespace

SeedSpread seed_spread(const std::vector<double>& x) {
  if (x.empty()) throw std::invalid_argument("seed_spread: no value");
  SeedSpread s;
  s.mean = mean_of(x);
  if (x.size() < 2) {
    s.ci95 = NAN;
    return s;
  }
  s.sample_std = std::sqrt(sample_variance(x, s.mean));
  const boost::math::students_t t(double(x.size() - 1));
  s.ci95 = boost::math::quantile(t, 0.975) * s.sample_std / std::sqrt(double(x.size()));
  return s;
}

double welch_p_value(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return NAN;
  const double ma = mean_of(a), mb = mean_of(b);
  const double va = sample_variance(a, ma) / double(a.size()), vb = sample_variance(b, mb) / double(b.size());
  if (va + vb == 0) return ma == mb ? 1.0 : 0.0;
  const double t = (ma - mb) / std::sqrt(va + vb);
  const double df = (va + vb) * (va + vb) / (va * va / double(a.size() - 1) + vb * vb / double(b.size() - 1));
  return 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::abs(t)));
}

}  // namespace gdcbf::experiments

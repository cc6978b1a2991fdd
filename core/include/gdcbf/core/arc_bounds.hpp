// Bounds of sin over an arc of angles, for interval images of headings and phases: the arc's ends, and
// +-1 where a crest lies inside, widened by `slack` for libm's rounding (a few ulps; 1e-12 covers them
// many times over). cos x = sin(x + pi / 2) gives the cosine's.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gdcbf {

// The arc [a, b], b - a <= 2 pi.
inline void arc_sin_bounds(double a, double b, double& lo, double& hi, double slack = 1e-12) {
  lo = std::min(std::sin(a), std::sin(b));
  hi = std::max(std::sin(a), std::sin(b));
  const double two_pi = 2 * std::numbers::pi;
  const auto contains = [&](double x) {  // some x + 2 pi k in [a, b]
    const double k = std::ceil((a - x) / two_pi);
    return x + k * two_pi <= b;
  };
  if (contains(std::numbers::pi / 2)) hi = 1;
  if (contains(-std::numbers::pi / 2)) lo = -1;
  lo -= slack;
  hi += slack;
}

}  // namespace gdcbf

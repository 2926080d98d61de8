#include "rotamag/stepout/ratio_inverse.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rotamag/stepout/arguments.h"
#include "rotamag/stepout/rotation_ratio.h"

namespace rotamag::stepout {

namespace {

// s = omega_2 / omega_1 > 1, ratio in the achievable range (already checked): rates in units of omega_1.
std::vector<double> scaledRates(double ratio, double s, double r_max) {
  if (ratio <= 1.0) return {1.0};
  if (ratio >= r_max * (1.0 - 1e-12)) return {s};  // the peak: both branches meet at body 2's step-out
  std::vector<double> x{std::min(s, ratio / std::sqrt(2.0 * ratio - 1.0))};  // rising branch
  if (ratio > s * s) {                                                         // falling branch
    const double q = std::sqrt((ratio - s * s) / (ratio * (ratio - 1.0)));
    x.push_back(std::max(s, 0.5 * (q + 1.0 / q)));
  }
  return x;
}

}  // namespace

RatioFieldRates fieldRatesForRatio(double ratio, double stepout_1, double stepout_2) {
  requirePositive("ratio", ratio);
  requirePositive("stepout_1", stepout_1);
  requirePositive("stepout_2", stepout_2);
  RatioFieldRates out;
  // Put the faster-stepping body second: R' = R for omega_2 >= omega_1, 1 / R otherwise.
  const bool swapped = stepout_2 < stepout_1;
  const double lo = swapped ? stepout_2 : stepout_1, hi = swapped ? stepout_1 : stepout_2;
  const double r = swapped ? 1.0 / ratio : ratio;
  const double s = hi / lo;
  const double r_max = maxRotationRatio(s);
  out.min_ratio = swapped ? 1.0 / r_max : 1.0;
  out.max_ratio = swapped ? 1.0 : r_max;
  // Round-off of a round trip may land a hair outside the range.
  const double tol = 1e-12;
  if (r < 1.0 - tol || r > r_max * (1.0 + tol)) {
    out.nearest_feasible_ratio = std::clamp(ratio, out.min_ratio, out.max_ratio);
    std::ostringstream why;
    why << "requested ratio " << ratio << " is outside the achievable range [" << out.min_ratio << ", "
        << out.max_ratio << "] for step-outs " << stepout_1 << " and " << stepout_2 << " rad/s";
    if (s == 1.0)
      why << " (equal step-outs: the bodies always turn alike)";
    else if (r < 1.0)
      why << " (a body never turns faster than one with a higher step-out)";
    else
      why << " (the ratio peaks at the faster body's step-out, ch.3 eq 6)";
    out.reason = why.str();
    return out;
  }
  out.feasible = true;
  out.nearest_feasible_ratio = ratio;
  for (double x : scaledRates(r, s, r_max)) out.field_rates.push_back(x * lo);
  return out;
}

RatioFieldRates fieldRatesForVelocityRatio(double velocity_ratio, double stepout_1, double stepout_2,
                                           double distance_per_revolution_1, double distance_per_revolution_2) {
  requirePositive("velocity_ratio", velocity_ratio);
  requirePositive("distance_per_revolution_1", distance_per_revolution_1);
  requirePositive("distance_per_revolution_2", distance_per_revolution_2);
  const double k = distance_per_revolution_2 / distance_per_revolution_1;
  RatioFieldRates out = fieldRatesForRatio(velocity_ratio / k, stepout_1, stepout_2);
  out.min_ratio *= k;
  out.max_ratio *= k;
  out.nearest_feasible_ratio = out.feasible ? velocity_ratio : std::clamp(velocity_ratio, out.min_ratio, out.max_ratio);
  if (!out.feasible) {
    std::ostringstream why;
    why << "requested velocity ratio " << velocity_ratio << " is outside the achievable range [" << out.min_ratio
        << ", " << out.max_ratio << "] (rotation ratio x k_2/k_1 = " << k << "): " << out.reason;
    out.reason = why.str();
  }
  return out;
}

}  // namespace rotamag::stepout

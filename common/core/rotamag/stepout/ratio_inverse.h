#pragma once
// The inverse of the rotation ratio (seed ch.3 eqs 5-7): which field rates give a requested ratio
// R = mean rate of body 2 / mean rate of body 1, or why none does. With s = omega_2 / omega_1 > 1 (the other
// order is the same problem for 1 / R) and x = omega_h / omega_1:
//   R in [1, R_max(s)] on the rising branch (1 < x <= s):  x^2 + x sqrt(x^2 - 1) = R  =>  x = R / sqrt(2R - 1);
//   R in (s^2, R_max(s)) also on the falling branch (x > s): with q = x - sqrt(x^2 - 1) (body 1's scaled mean)
//     and R q = x - sqrt(x^2 - s^2), eliminating x = (q + 1/q)/2 gives  q^2 = (R - s^2) / (R (R - 1)).
//   R = 1 holds for every omega_h <= omega_1; the largest such rate, omega_1, is returned.
//   R < 1 or R > R_max: none (a body never turns faster than one with a higher step-out, nor more than R_max
//   times faster); the nearest feasible ratio is reported. Equal step-outs allow only R = 1 (at any rate).
#include <string>
#include <vector>

namespace rotamag::stepout {

struct RatioFieldRates {
  bool feasible = false;
  std::vector<double> field_rates;       // [rad/s], ascending: 1 or 2 rates when feasible
  double min_ratio = 1.0, max_ratio = 1.0;  // the achievable range of R
  double nearest_feasible_ratio = 1.0;   // the requested ratio clamped to the range
  std::string reason;                    // why none does (empty when feasible)
};

// ratio > 0 finite; step-outs > 0 [rad/s].
RatioFieldRates fieldRatesForRatio(double ratio, double stepout_1, double stepout_2);

// The same for a forward-velocity ratio (k_2 mean_2) / (k_1 mean_1) with each device's distance per
// revolution k (distance_per_revolution.h): the rotation ratio asked for is velocity_ratio k_1 / k_2; the
// range and nearest ratio are reported as velocity ratios.
RatioFieldRates fieldRatesForVelocityRatio(double velocity_ratio, double stepout_1, double stepout_2,
                                           double distance_per_revolution_1, double distance_per_revolution_2);

}  // namespace rotamag::stepout

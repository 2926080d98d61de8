#pragma once
// Ratio of the mean rotation rates of two bodies in the same rotating field (seed ch.3 eqs 6-7). Body 1 has
// step-out omega_1, body 2 has omega_2 = s omega_1; with x = omega_h / omega_1 and eq 5:
//   R = 1                                            x <= min(1, s)
//   R = x / (x - sqrt(x^2 - 1)) = x^2 + x sqrt(x^2 - 1)           1 < x <= s   (rising: body 1 slips)
//   R = (x - sqrt(x^2 - s^2)) / (x - sqrt(x^2 - 1))               x > s        (ch.3 eq 7, falling)
//     = s^2 (x + sqrt(x^2 - 1)) / (x + sqrt(x^2 - s^2))  -> s^2 as x -> infinity (the asymptote of eq 7).
// For s > 1 the maximum is at x = s (body 2's step-out):
//   R_max = 1 / (1 - sqrt(1 - 1/s^2)) = s^2 + s sqrt(s^2 - 1)   (ch.3 eq 6; the printed "= 2 s^2" is only its
//   large-s approximation, R_max = 2 s^2 - 1/2 - O(1/s^2)), and inverting it exactly: s = R_max / sqrt(2 R_max - 1)
//   (the seed's s ≈ sqrt(R_max / 2) is the same approximation).
// For s < 1 the roles swap: R dips to 1 / R_max(1/s) at omega_h = omega_1 and rises back to s^2.

namespace rotamag::stepout {

// Mean rate of body 2 / mean rate of body 1 at field_rate omega_h > 0 (all rates rad/s, step-outs > 0).
double rotationRatio(double field_rate, double stepout_1, double stepout_2);

struct RotationRatioRange {
  double peak_ratio = 1.0;        // R_max for omega_2 >= omega_1, the minimum 1 / R_max(1/s) otherwise
  double field_rate_at_peak = 0;  // max(omega_1, omega_2) [rad/s]
  double asymptotic_ratio = 1.0;  // s^2 = (omega_2 / omega_1)^2
};
RotationRatioRange rotationRatioRange(double stepout_1, double stepout_2);

// ch.3 eq 6 (exact form), stepout_ratio s >= 1.
double maxRotationRatio(double stepout_ratio);

// The inverse of eq 6: the step-out ratio s >= 1 whose maximum rotation ratio is max_ratio >= 1.
double stepOutRatioForMaxRatio(double max_ratio);

}  // namespace rotamag::stepout

#pragma once
// Mean rotation rate of a body under the lag dynamics of ch.3 eq 2 (seed ch.3 eq 5). Above step-out the lag
// slips one torque period P every slip period P / sqrt(omega_h^2 - omega_so^2) (lag_dynamics.h), so the body
// turns on average omega_h - P / T_slip:
//   mean = omega_h                                   for omega_h <= omega_so
//        = omega_h - sqrt(omega_h^2 - omega_so^2)    for omega_h >  omega_so   (ch.3 eq 5, same for both kinds)
// computed as omega_so^2 / (omega_h + sqrt(omega_h^2 - omega_so^2)) (no cancellation at omega_h >> omega_so).
// Above step-out the mean falls like omega_so^2 / (2 omega_h).

namespace rotamag::stepout {

// field_rate omega_h >= 0, stepout_rate omega_so > 0 [rad/s] -> mean body rate [rad/s].
double meanRotationRate(double field_rate, double stepout_rate);

}  // namespace rotamag::stepout

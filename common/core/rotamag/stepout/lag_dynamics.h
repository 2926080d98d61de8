#pragma once
// 1-DOF lag dynamics of a rotating magnetic body in a uniformly rotating field (seed ch.3 eq 2). With field
// angle omega_h t, body angle theta and lag alpha = omega_h t - theta, inertia neglected (low Reynolds number):
//   theta' = tau(alpha) / c = omega_so sin(alpha)      (permanent magnet)
//                           = omega_so sin(2 alpha)    (soft magnet, exact below saturation; at saturation the
//                                                       profile is sin 2phi of the magnetisation angle phi)
//   alpha' = omega_h - theta'.
// Below step-out (omega_h <= omega_so) the lag settles at the stable root of alpha' = 0; above, alpha slips
// through one torque period P (2 pi permanent, pi soft) every slip period.

namespace rotamag::stepout {

enum class BodyKind { permanent, soft };

// Torque period in the lag angle: 2 pi (permanent), pi (soft).
double torquePeriod(BodyKind kind);

// theta' = omega_so sin(alpha) or omega_so sin(2 alpha) [rad/s]   (ch.3 eq 2).
double bodyRotationRate(BodyKind kind, double stepout_rate, double alpha);

// alpha' = omega_h - theta' [rad/s].
double lagRate(BodyKind kind, double field_rate, double stepout_rate, double alpha);

// Stable synchronous lag for omega_h <= omega_so: asin(omega_h / omega_so) (permanent),
// asin(omega_h / omega_so) / 2 (soft) [rad]. Throws std::invalid_argument if omega_h > omega_so (no steady lag).
double synchronousLag(BodyKind kind, double field_rate, double stepout_rate);

// Time for alpha to slip one torque period P above step-out: P / sqrt(omega_h^2 - omega_so^2) [s]
// (from ∫_0^{2pi} dx / (a - b sin x) = 2 pi / sqrt(a^2 - b^2) with x = 2 pi alpha / P).
// Throws std::invalid_argument if omega_h <= omega_so (the body does not slip).
double slipPeriod(BodyKind kind, double field_rate, double stepout_rate);

}  // namespace rotamag::stepout

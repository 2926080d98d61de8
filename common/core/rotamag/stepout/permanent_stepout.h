#pragma once
// Step-out rate of a permanent-magnet body (seed ch.3 eq 3): the field rate at which the largest magnetic
// torque mu0 |m| |h| (lag alpha = pi/2) just balances the rotational drag c * omega.

namespace rotamag::stepout {

// omega_so = mu0 |m| |h| / c  [rad/s]   (ch.3 eq 3).
// moment |m| [A m^2] > 0, field |h| [A/m] > 0 (|B| = mu0 |h|), rotational_drag c [N m s] > 0.
double permanentStepOutRate(double moment, double field, double rotational_drag);

}  // namespace rotamag::stepout

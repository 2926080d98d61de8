#pragma once
// Step-out rate of a soft-magnetic ellipsoid (seed ch.3 eq 4): the largest magnetic torque over the lag angle
// (soft_magnetization.h), divided by the rotational drag c. Closed forms in the two regimes:
//   below saturation (|h| <= M_s (1/chi + n_a), eq 1 holds at every angle): tau = mu0 v |h|^2 (X_a - X_r)/2 sin 2a,
//     omega_so = mu0 v |h|^2 (X_a - X_r) / (2 c),  X_a - X_r = chi^2 (n_r - n_a) / ((1 + n_a chi)(1 + n_r chi))
//     -> mu0 v |h|^2 (n_r - n_a) / (2 n_a n_r c) for chi >> 1/n_a.  The printed eq 4, mu0 |n_a - n_r| v |h|^2 / c,
//     lacks this factor chi^2 / (2 (1 + n_a chi)(1 + n_r chi)) (-> 1 / (2 n_a n_r)).
//   at saturation (|h| >= M_s sqrt(((1/chi + n_a)^2 + (1/chi + n_r)^2) / 2), where M can point at 45°):
//     omega_so = mu0 v (n_r - n_a) M_s^2 / (2 c), exactly — eq 4 with m_sat read as the magnetisation M_s [A/m].
// In between, the step-out is the numerical maximum of the torque and lies below both closed forms.

#include "rotamag/stepout/soft_body.h"

namespace rotamag::stepout {

// Largest torque over the lag angle [N m] and the lag angle where it occurs [rad, in (0, pi/2)].
struct SoftTorqueMaximum {
  double torque = 0.0;
  double alpha = 0.0;
};
SoftTorqueMaximum softMaximumTorque(const SoftBody& body, double field);

// omega_so = max_alpha tau(alpha) / c [rad/s]. field |h| [A/m] > 0, rotational_drag c [N m s] > 0.
double softStepOutRate(const SoftBody& body, double field, double rotational_drag);

// The closed forms above (each valid only in its regime).
double softStepOutRateBelowSaturation(const SoftBody& body, double field, double rotational_drag);
double softStepOutRateSaturated(const SoftBody& body, double rotational_drag);

// Field below which eq 1 holds at every lag angle, M_s (1/chi + n_a) [A/m], and the field from which the
// saturated closed form is exact, M_s sqrt(((1/chi + n_a)^2 + (1/chi + n_r)^2) / 2) [A/m].
double softLinearFieldLimit(const SoftBody& body);
double softSaturatedFieldLimit(const SoftBody& body);

}  // namespace rotamag::stepout

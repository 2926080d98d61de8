#pragma once
// Magnetisation and torque of a soft-magnetic ellipsoid in a uniform field, below and at saturation
// (seed ch.3 eq 1 and the text after it), in the plane of the major axis (x) and one minor axis (y).
//
// Saturation model (ours; the seed only names the two limits): the material law M = chi h_in (internal field
// h_in = h - N M), capped at |M| = M_s with M along h_in. The magnetisation is then the unique minimiser of the
// convex energy  |M|^2 / (2 chi) + M.N M / 2 - M.h  over the ball |M| <= M_s:
//   - |X h| <= M_s:  M = X h (eq 1, X the apparent susceptibility);
//   - otherwise  M_i = h_i / (1/chi + n_i + lambda), lambda > 0 the root of |M(lambda)| = M_s
//     (at saturation this is the Stoner-Wohlfarth shape-anisotropy equilibrium, its global minimum: no hysteresis).
// Torque on the body: tau = mu0 v (M x h)_z = mu0 v (n_r - n_a) M_x M_y, in both regimes.

#include "rotamag/stepout/soft_body.h"

namespace rotamag::stepout {

struct SoftMagnetization {
  double axial = 0.0;       // M_x [A/m], along the major axis
  double radial = 0.0;      // M_y [A/m]
  bool saturated = false;   // |M| = M_s
};

// field: |h| [A/m] >= 0; alpha: angle from the major axis to the field [rad], finite.
SoftMagnetization softMagnetization(const SoftBody& body, double field, double alpha);

// Magnetic torque about the rotation axis [N m], positive when it turns the major axis toward the field.
double softMagneticTorque(const SoftBody& body, double field, double alpha);

}  // namespace rotamag::stepout

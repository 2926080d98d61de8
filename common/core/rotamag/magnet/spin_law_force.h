#pragma once
// Force on the device under the ch.5 spin law (seed ch.5 eq 4 and the cycle averages of its text).
// Frame as in spin_law.h: device at p = d ẑ, actuator spinning about +x (Omega x p̂ = -y).
#include "rotamag/util/types.h"

namespace rotamag::magnet {

// Lateral force magnitude [N] at 90° lag (ch.5 eq 4): 3 mu0 |m||M| / (4 pi d^4) (1 + cos^2) / sqrt(1 + 3 cos^2),
// directed along Omega x p̂ (-y for positive actuator rotation). No attractive (z) component.
double spinLawLateralForce(double m_d_norm, double m_a_norm, double distance, double theta);

struct SpinLawMeanForce {
  double lateral = 0.0;     // time average of F · (Omega x p̂) = -F_y [N]
  double attractive = 0.0;  // time average of -F · p̂ = -F_z [N] (> 0: toward the actuator)
};

// Time average over one actuator cycle of the dipole force (ch.4 eq 21) with the device at its steady lag
// asin(K_hat/K) (requires 0 <= k_ratio = K_hat/K <= 1), by periodic trapezoid quadrature in theta with
// weight 1/theta_dot (eq 3) on n nodes.
SpinLawMeanForce spinLawCycleAveragedForce(double m_d_norm, double m_a_norm, double distance, double k_ratio,
                                           int n = 256);

}  // namespace rotamag::magnet

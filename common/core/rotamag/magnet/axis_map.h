#pragma once
// Forward and inverse maps between the actuator-magnet rotation axis and the field rotation axis at a
// device position (seed ch.4 eqs 5, 6, 23, 24). Spin senses are right-handed: a magnet spinning
// right-handed about w_a (with m_a ⟂ w_a) makes h(p) spin right-handed about w_h (h x dh/dt ∥ +w_h).
#include "rotamag/util/types.h"

namespace rotamag::magnet {

// Forward map, ch.4 eq 6 with eq 24: w_h = unit(H^{-1} w_a), H^{-1} = (H - I)/2.
// p: device position relative to the magnet (any length != 0); w_a need not be unit.
Vec3 fieldAxisFromActuatorAxis(const Vec3& w_a, const Vec3& p);

// Inverse map, ch.4 eq 5: w_a = unit(H w_h).
Vec3 actuatorAxisFromFieldAxis(const Vec3& w_h, const Vec3& p);

// H^{-1} = (H - I)/2 (ch.4 eq 24).
Mat3 dipoleMatrixInverse(const Vec3& p);

}  // namespace rotamag::magnet

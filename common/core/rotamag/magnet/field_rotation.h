#pragma once
// Magnitude and angular speed of the rotating dipole field at a device position, and the fastest constant
// actuator spin that keeps a friction-dominated device synchronous (seed ch.4 eqs 14-20).
#include "rotamag/util/types.h"

namespace rotamag::magnet {

// |h| [A/m] for the instantaneous actuator moment m_a (ch.4 eq 14).
double fieldMagnitude(const Vec3& m_a, const Vec3& p);

struct FieldRange {
  double h_min = 0.0;  // [A/m], m_a ⟂ p̃ (eq 15)
  double h_max = 0.0;  // [A/m], m_a ∥ p̃ (eq 16, with p̃ — see docs/physics.md)
};

// Min / max |h| over one revolution of a magnet of moment magnitude m_a_norm spinning about w_a with
// m_a ⟂ w_a; p̃ = (I - w_a w_a^T) p̂ (ch.4 eqs 15, 16).
FieldRange fieldRange(double m_a_norm, const Vec3& w_a, const Vec3& p);

// Instantaneous angular speed |w_h| [rad/s] of h about w_h when the magnet (moment m_a ⟂ w_a) spins at
// actuator_speed [rad/s] about w_a: |w_h| = h_min h_max / |h|^2 * |w_a|   (ch.4 eq 17).
double fieldAngularSpeed(const Vec3& m_a, const Vec3& w_a, const Vec3& p, double actuator_speed);

// Step-out speed |w_so| = mu0 |m_d| |h| / c [rad/s] for a field magnitude h [A/m] (ch.4 eq 18).
// c: rotational drag coefficient [N m s].
double stepOutSpeed(double m_d_norm, double h, double c);

// Fastest constant actuator spin [rad/s] with |w_h(t)| <= |w_so(t)| at every instant:
// |w_a| = mu0 |m_d| h_min^2 / (c h_max)   (ch.4 eq 20). A sufficient condition for synchrony: with it the
// lag never exceeds 90°. It is the exact step-out threshold only where h_min = h_max (axial positions);
// elsewhere the device steps out only at a higher spin (see device_phase.h, docs/physics.md).
double maxSyncActuatorSpeed(double m_d_norm, double c, double m_a_norm, const Vec3& w_a, const Vec3& p);

}  // namespace rotamag::magnet

#pragma once
// Point-dipole field of the actuator magnet, its gradient, and the force/torque on a device dipole
// (seed ch.4 eqs 1-3, 21; ch.5 eq 1). SI units throughout: H [A/m], B [T], m [A m^2], p [m].
#include "rotamag/util/types.h"

namespace rotamag::magnet {

// H(p̂) = 3 p̂ p̂^T - I, the dipole field matrix of ch.4 eq 3 (p need not be unit; p != 0).
Mat3 dipoleMatrix(const Vec3& p);

// Field H [A/m] at relative position p (device relative to the magnet centre) of moment m:
// h = H(p̂) m / (4 pi |p|^3)   (ch.4 eq 3).
Vec3 dipoleFieldH(const Vec3& m, const Vec3& p);

// Flux density B = mu0 H [T]   (ch.5 eq 1).
Vec3 dipoleFieldB(const Vec3& m, const Vec3& p);

// Spatial gradient of H: grad(i, j) = dH_i / dp_j [A/m^2]. Derived from eq 3:
// grad = 3 / (4 pi |p|^4) (p̂ m^T + m p̂^T + (m·p̂) Z),  Z = I - 5 p̂ p̂^T (the Z of ch.4 eq 21).
// Symmetric (curl-free) and traceless (divergence-free).
Mat3 dipoleFieldGradientH(const Vec3& m, const Vec3& p);

// Gradient of B = mu0 * dipoleFieldGradientH [T/m].
Mat3 dipoleFieldGradientB(const Vec3& m, const Vec3& p);

// Force [N] on a device dipole m_d at p in the field of the actuator moment m_a:
// f = mu0 (m_d·∇) h = F m_a,  F = 3 mu0 / (4 pi |p|^4) (p̂ m_d^T + m_d p̂^T + (m_d·p̂) Z)   (ch.4 eqs 2, 21).
Vec3 dipoleForce(const Vec3& m_a, const Vec3& m_d, const Vec3& p);

// The matrix F of ch.4 eq 21 (f = F m_a) [N/(A m^2)].
Mat3 dipoleForceMatrix(const Vec3& m_d, const Vec3& p);

// Torque [N m] on m_d: tau = m_d x B = mu0 m_d x h   (ch.4 eq 1).
Vec3 dipoleTorque(const Vec3& m_a, const Vec3& m_d, const Vec3& p);

}  // namespace rotamag::magnet

#include "rotamag/magnet/dipole_field.h"

#include <cmath>

namespace rotamag::magnet {

// ch.4 eq 3.
Mat3 dipoleMatrix(const Vec3& p) {
  const Vec3 u = p.normalized();
  return 3.0 * u * u.transpose() - Mat3::Identity();
}

// ch.4 eq 3.
Vec3 dipoleFieldH(const Vec3& m, const Vec3& p) {
  const double r = p.norm();
  const Vec3 u = p / r;
  return (3.0 * u.dot(m) * u - m) / (4.0 * kPi * r * r * r);
}

// ch.5 eq 1.
Vec3 dipoleFieldB(const Vec3& m, const Vec3& p) { return kMu0 * dipoleFieldH(m, p); }

// Derivative of ch.4 eq 3 (same matrix as eq 21 with m_d -> m).
Mat3 dipoleFieldGradientH(const Vec3& m, const Vec3& p) {
  const double r = p.norm();
  const Vec3 u = p / r;
  const double mu = m.dot(u);
  const Mat3 z = Mat3::Identity() - 5.0 * u * u.transpose();
  return 3.0 / (4.0 * kPi * r * r * r * r) * (u * m.transpose() + m * u.transpose() + mu * z);
}

Mat3 dipoleFieldGradientB(const Vec3& m, const Vec3& p) { return kMu0 * dipoleFieldGradientH(m, p); }

// ch.4 eq 21.
Mat3 dipoleForceMatrix(const Vec3& m_d, const Vec3& p) {
  return kMu0 * dipoleFieldGradientH(m_d, p);  // the bracket of eq 21 is symmetric in (m_a, m_d)
}

// ch.4 eqs 2, 21: f = mu0 (grad h) m_d.
Vec3 dipoleForce(const Vec3& m_a, const Vec3& m_d, const Vec3& p) {
  return kMu0 * (dipoleFieldGradientH(m_a, p) * m_d);
}

// ch.4 eq 1.
Vec3 dipoleTorque(const Vec3& m_a, const Vec3& m_d, const Vec3& p) { return m_d.cross(dipoleFieldB(m_a, p)); }

}  // namespace rotamag::magnet

#include "rotamag/magnet/field_rotation.h"

#include <cmath>

namespace rotamag::magnet {

// ch.4 eq 14.
double fieldMagnitude(const Vec3& m_a, const Vec3& p) {
  const double r = p.norm();
  const double mn = m_a.norm();
  if (mn == 0.0) return 0.0;
  const double c = m_a.dot(p) / (mn * r);
  return mn / (4.0 * kPi * r * r * r) * std::sqrt(1.0 + 3.0 * c * c);
}

// ch.4 eqs 15, 16.
FieldRange fieldRange(double m_a_norm, const Vec3& w_a, const Vec3& p) {
  const double r = p.norm();
  const Vec3 u = p / r;
  const Vec3 a = w_a.normalized();
  const Vec3 pt = u - a.dot(u) * a;  // p̃
  const double h0 = m_a_norm / (4.0 * kPi * r * r * r);
  return {h0, h0 * std::sqrt(1.0 + 3.0 * pt.squaredNorm())};
}

// ch.4 eq 17.
double fieldAngularSpeed(const Vec3& m_a, const Vec3& w_a, const Vec3& p, double actuator_speed) {
  const FieldRange fr = fieldRange(m_a.norm(), w_a, p);
  const double h = fieldMagnitude(m_a, p);
  return fr.h_min * fr.h_max / (h * h) * actuator_speed;
}

// ch.4 eq 18.
double stepOutSpeed(double m_d_norm, double h, double c) { return kMu0 * m_d_norm * h / c; }

// ch.4 eq 20.
double maxSyncActuatorSpeed(double m_d_norm, double c, double m_a_norm, const Vec3& w_a, const Vec3& p) {
  const FieldRange fr = fieldRange(m_a_norm, w_a, p);
  return kMu0 * m_d_norm * fr.h_min * fr.h_min / (c * fr.h_max);
}

}  // namespace rotamag::magnet

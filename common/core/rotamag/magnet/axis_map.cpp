#include "rotamag/magnet/axis_map.h"

#include "rotamag/magnet/dipole_field.h"

namespace rotamag::magnet {

// ch.4 eq 24.
Mat3 dipoleMatrixInverse(const Vec3& p) {
  const Vec3 u = p.normalized();
  return 1.5 * u * u.transpose() - Mat3::Identity();
}

// ch.4 eq 6 (expanded as eq 23: H^{-1} w_a = 3/2 (p̂·w_a) p̂ - w_a).
Vec3 fieldAxisFromActuatorAxis(const Vec3& w_a, const Vec3& p) {
  const Vec3 u = p.normalized();
  const Vec3 a = w_a.normalized();
  return (1.5 * u.dot(a) * u - a).normalized();
}

// ch.4 eq 5.
Vec3 actuatorAxisFromFieldAxis(const Vec3& w_h, const Vec3& p) {
  const Vec3 u = p.normalized();
  const Vec3 h = w_h.normalized();
  return (3.0 * u.dot(h) * u - h).normalized();
}

}  // namespace rotamag::magnet

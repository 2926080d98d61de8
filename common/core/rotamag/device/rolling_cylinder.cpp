// type: rolling_cylinder (seed ch.3 fig.4-5): rolling with slip against friction on a support plane.
#include "rotamag/device/rolling_cylinder.h"

#include <cmath>

#include "rotamag/util/config_error.h"

namespace rotamag::device {

RollingCylinderModel RollingCylinderModel::make(const DeviceDescription& spec, const FluidConfig& fluid,
                                                const Vec3& gravity) {
  validate(spec);
  RollingCylinderModel d;
  d.spec = spec;
  const double a = spec.cylinder_radius, eta_f = fluid.viscosity;
  d.radius = a;
  d.length = spec.cylinder_length;
  d.rolling_drag = spec.rotational_drag;
  d.slip_ratio = spec.distance_per_revolution / (2.0 * kPi * a);
  const double r_eq = std::cbrt(0.75 * a * a * spec.cylinder_length);  // sphere of equal volume
  d.c_translation = 6.0 * kPi * eta_f * r_eq * spec.translation_drag_factor;
  d.c_turn = 8.0 * kPi * eta_f * r_eq * r_eq * r_eq * spec.rotation_drag_factor;
  d.c_axis = d.rolling_drag - a * a * d.c_translation * d.slip_ratio;
  if (!(d.c_axis > 0.0))
    throw ConfigError((spec.source_file.empty() ? std::string("device") : spec.source_file) +
                      ": drag.rotational_drag: must exceed a^2 c_t eta = " +
                      std::to_string(a * a * d.c_translation * d.slip_ratio) +
                      " N m s (the translational drag's share at this distance per revolution)");
  d.k_slip = d.slip_ratio * d.c_translation / (1.0 - d.slip_ratio);
  d.resistance6.setZero();
  d.mobility6.setZero();
  for (int i = 0; i < 3; ++i) {
    d.resistance6(i, i) = d.c_translation;
    d.resistance6(i + 3, i + 3) = d.c_turn;
    d.mobility6(i, i) = 1.0 / d.c_translation;
    d.mobility6(i + 3, i + 3) = 1.0 / d.c_turn;
  }
  d.magnet_offset = Vec3::Zero();
  d.dipole = spec.moment * spec.dipole_direction.normalized();
  d.com_offset = Vec3::Zero();
  d.net_weight = (spec.mass - fluid.density * spec.volume) * gravity;
  return d;
}

double RollingCylinderModel::stepOutRate(double field_magnitude) const {
  return dipole.norm() * field_magnitude / rolling_drag;
}

FieldRotation RollingCylinderModel::fieldRotationFor(const Vec3& velocity) const {
  const Vec3 n = Vec3::UnitZ();
  const Vec3 vt = velocity - velocity.dot(n) * n;
  FieldRotation f;
  const double s = vt.norm();
  if (!(s > 0.0)) {
    f.axis_arbitrary = true;
    return f;
  }
  f.axis = n.cross(vt) / s;  // v_d = eta a omega_e with d = e x n
  f.omega = s / (slip_ratio * radius);
  return f;
}

CameraAppearance RollingCylinderModel::appearance() const {
  CameraAppearance c;
  c.body_radius = radius;
  c.body_length = length;
  return c;
}

bool RollingCylinderModel::onSupport(const BodyLoads& l, const SupportPlane& s) const {
  if (!s.present) return false;
  const double gap = s.normal.dot(l.position - s.point) - radius;
  return gap <= kContactBand && s.normal.dot(l.force) < 0.0;
}

void RollingCylinderModel::worldTwist(const BodyLoads& l, const SupportPlane& s, Vec3& v, Vec3& omega) const {
  if (!onSupport(l, s)) {
    v = l.force / c_translation;
    omega = l.torque / c_turn;
    return;
  }
  const Vec3& n = s.normal;
  const Vec3 x = l.R.col(0);
  const double tilt = x.dot(n);
  Vec3 e = x - tilt * n;
  e = e.norm() > 1e-9 ? Vec3(e.normalized()) : Vec3(n.unitOrthogonal());  // standing on an end: any axis
  const Vec3 d = e.cross(n);
  // The 2x2 roll-and-slip balance (header), by Cramer's rule.
  const double f_d = l.force.dot(d), tau_e = l.torque.dot(e), a = radius;
  const double m11 = c_translation + k_slip, m12 = -a * k_slip, m22 = c_axis + a * a * k_slip;
  const double det = m11 * m22 - m12 * m12;
  const double v_d = (m22 * f_d - m12 * tau_e) / det;
  const double w_e = (m11 * tau_e - m12 * f_d) / det;
  const double gap = n.dot(l.position - s.point) - radius;
  v = v_d * d + (l.force.dot(e) / c_translation) * e - (kPenetrationRelaxation * gap) * n;
  omega = w_e * e + (l.torque.dot(n) / c_turn) * n - (kPenetrationRelaxation * tilt) * x.cross(n);
}

Vec6 RollingCylinderModel::bodyTwist(const BodyLoads& l, const SupportPlane& s) const {
  Vec3 v, w;
  worldTwist(l, s, v, w);
  Vec6 t;
  t.head<3>().noalias() = l.R.transpose() * v;
  t.tail<3>().noalias() = l.R.transpose() * w;
  return t;
}

}  // namespace rotamag::device

// type: rolling_sphere (seed ch.4 fig.4(c)): Stokes drag, rolling without slip on a support plane, step-out.
#include "rotamag/device/rolling_sphere.h"

#include <cmath>

namespace rotamag::device {

RollingSphereModel RollingSphereModel::make(const DeviceDescription& spec, const FluidConfig& fluid,
                                            const Vec3& gravity) {
  validate(spec);
  RollingSphereModel d;
  d.spec = spec;
  const double r = spec.sphere_radius, eta = fluid.viscosity;
  d.radius = r;
  d.c_translation = 6.0 * kPi * eta * r * spec.translation_drag_factor;       // Stokes
  d.c_rotation = 8.0 * kPi * eta * r * r * r * spec.rotation_drag_factor;     // Stokes rotlet
  d.c_rolling = d.c_rotation + d.c_translation * r * r;
  d.resistance6.setZero();
  d.mobility6.setZero();
  for (int i = 0; i < 3; ++i) {
    d.resistance6(i, i) = d.c_translation;
    d.resistance6(i + 3, i + 3) = d.c_rotation;
    d.mobility6(i, i) = 1.0 / d.c_translation;
    d.mobility6(i + 3, i + 3) = 1.0 / d.c_rotation;
  }
  d.magnet_offset = Vec3::Zero();
  d.dipole = spec.moment * spec.dipole_direction.normalized();
  d.com_offset = Vec3::Zero();
  d.mass = spec.mass;
  d.volume = spec.volume;
  d.net_weight = (spec.mass - fluid.density * spec.volume) * gravity;
  return d;
}

double RollingSphereModel::stepOutRate(double field_magnitude) const {
  return dipole.norm() * field_magnitude / c_rolling;
}

FieldRotation RollingSphereModel::fieldRotationFor(const Vec3& velocity) const {
  const Vec3 n = Vec3::UnitZ();
  const Vec3 vt = velocity - velocity.dot(n) * n;
  FieldRotation f;
  const double s = vt.norm();
  if (!(s > 0.0)) {
    f.axis_arbitrary = true;
    return f;
  }
  f.axis = n.cross(vt) / s;  // v = r omega x n  <=>  omega_t = n x v / r
  f.omega = s / radius;
  return f;
}

CameraAppearance RollingSphereModel::appearance() const {
  CameraAppearance a;
  a.head_radius = radius;
  return a;
}

bool RollingSphereModel::onSupport(const BodyLoads& l, const SupportPlane& s) const {
  if (!s.present) return false;
  const double gap = s.normal.dot(l.position - s.point) - radius;
  return gap <= kContactBand && s.normal.dot(l.force) < 0.0;
}

void RollingSphereModel::worldTwist(const BodyLoads& l, const SupportPlane& s, Vec3& v, Vec3& omega) const {
  if (!onSupport(l, s)) {
    v = l.force / c_translation;   // free sphere: translation and rotation decouple
    omega = l.torque / c_rotation;
    return;
  }
  const Vec3& n = s.normal;
  const double gap = n.dot(l.position - s.point) - radius;
  const double tau_n = n.dot(l.torque);
  const Vec3 tau_t = l.torque - tau_n * n;
  const Vec3 f_t = l.force - n.dot(l.force) * n;
  // Torque balance about the centre with the contact force at -r n eliminated by the no-slip condition.
  const Vec3 omega_t = (tau_t + radius * n.cross(f_t)) / c_rolling;
  omega = omega_t + (tau_n / c_rotation) * n;
  v = radius * omega_t.cross(n) - (kPenetrationRelaxation * gap) * n;
}

Vec6 RollingSphereModel::bodyTwist(const BodyLoads& l, const SupportPlane& s) const {
  Vec3 v, w;
  worldTwist(l, s, v, w);
  Vec6 t;
  t.head<3>().noalias() = l.R.transpose() * v;
  t.tail<3>().noalias() = l.R.transpose() * w;
  return t;
}

SupportPlane RollingSphereModel::lumenWallPlane(const BodyLoads& l, const Lumen& lumen) const {
  const LumenPoint lp = lumen.closest(l.position);
  Vec3 e = Vec3::Zero();
  if (lp.distance > 1e-12) {
    e = lp.offset / lp.distance;
  } else {
    const Vec3 f_perp = l.force - l.force.dot(lp.tangent) * lp.tangent;
    e = f_perp.norm() > 0.0 ? Vec3(f_perp.normalized()) : Vec3(lp.tangent.unitOrthogonal());
  }
  SupportPlane s;
  s.present = true;
  s.point = lp.centre + lumen.boreRadius() * e;
  s.normal = -e;
  return s;
}

Vec6 RollingSphereModel::bodyTwistInLumen(const BodyLoads& l, const Lumen& lumen) const {
  return bodyTwist(l, lumenWallPlane(l, lumen));
}

bool RollingSphereModel::onLumenWall(const BodyLoads& l, const Lumen& lumen) const {
  return onSupport(l, lumenWallPlane(l, lumen));
}

}  // namespace rotamag::device

// type: threaded_capsule (seed ch.4 fig.4(d)): screw-thread wall friction in a lumen, slip, step-out.
#include "rotamag/device/threaded_capsule.h"

#include <cmath>

namespace rotamag::device {

ThreadedCapsuleModel ThreadedCapsuleModel::make(const DeviceDescription& spec, const Vec3& gravity) {
  validate(spec);
  ThreadedCapsuleModel d;
  d.spec = spec;
  const double R = 0.5 * spec.capsule_diameter;
  d.crest_radius = R;
  d.lead_angle = std::atan(spec.thread_pitch / (2.0 * kPi * R));
  const double s = std::sin(d.lead_angle), c = std::cos(d.lead_angle);
  const double rho = spec.thread_anisotropy, ab = spec.axial_drag, cd = spec.rotational_drag;
  const double g1 = rho * c * c + s * s;  // C / (R^2 k_perp)
  const double g2 = rho * s * s + c * c;  // A_thread / k_perp
  const double g3 = s * c * (1.0 - rho);  // |B| / (R k_perp)
  // c = C - B^2 / (A_thread + a_b) for k_perp: R^2 rho k^2 + (R^2 g1 a_b - c g2) k - c a_b = 0 (g1 g2 - g3^2 = rho),
  // whose positive root is the one (the Schur complement grows monotonically with k).
  const double qa = R * R * rho, qb = R * R * g1 * ab - cd * g2, qc = -cd * ab;
  d.k_perp = (-qb + std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
  const double h = spec.thread_handedness;
  d.a_axial = d.k_perp * g2 + ab;
  d.b_coupling = -h * R * d.k_perp * g3;
  d.c_spin = R * R * d.k_perp * g1;
  d.c_drag = d.c_spin - d.b_coupling * d.b_coupling / d.a_axial;
  // Free 6-DOF coefficients (not used in a lumen): the axial block, isotropic across.
  d.resistance6.setZero();
  for (int i = 0; i < 3; ++i) {
    d.resistance6(i, i) = d.a_axial;
    d.resistance6(i + 3, i + 3) = d.c_spin;
  }
  d.resistance6(0, 3) = d.resistance6(3, 0) = d.b_coupling;
  d.mobility6 = d.resistance6.inverse();
  d.magnet_offset = Vec3::Zero();
  d.dipole = spec.moment * spec.dipole_direction.normalized();
  d.com_offset = Vec3::Zero();  // the magnet sits at the centre of gravity (seed ch.4 sec.III)
  d.mass = spec.mass;
  // The seed's lumen is dry ("lightly lubricated"): the weight acts without buoyancy, the fluid's drag is not the
  // capsule's (its friction is the wall's).
  d.net_weight = spec.mass * gravity;
  d.reference_load = spec.mass * gravity.norm();
  return d;
}

double ThreadedCapsuleModel::stepOutRate(double field_magnitude) const {
  return dipole.norm() * field_magnitude / c_drag;
}

FieldRotation ThreadedCapsuleModel::fieldRotationFor(const Vec3& velocity) const {
  FieldRotation f;
  const double speed = velocity.norm();
  if (!(speed > 0.0)) {
    f.axis_arbitrary = true;
    return f;
  }
  const double per_rad = advancePerRadian();  // signed by the handedness
  f.axis = (per_rad > 0 ? 1.0 : -1.0) * velocity / speed;
  f.omega = speed / std::abs(per_rad);
  return f;
}

CameraAppearance ThreadedCapsuleModel::appearance() const {
  CameraAppearance a;
  const double root = crest_radius - spec.thread_depth;
  a.body_radius = root;
  a.body_length = spec.capsule_length;
  // The thread along the cylindrical part (between the hemispherical ends of the root radius).
  a.pitch = spec.thread_pitch;
  a.turns = (spec.capsule_length - 2.0 * root) / spec.thread_pitch;
  a.helix_radius = crest_radius - 0.5 * spec.thread_depth;
  a.filament_radius = 0.5 * spec.thread_depth;
  return a;
}

double ThreadedCapsuleModel::loadFactor(double normal_force) const {
  const double phi = spec.friction_load_fraction;
  if (!(reference_load > 0.0)) return 1.0;  // no gravity: the reference is the film alone
  return (1.0 - phi) + phi * normal_force / reference_load;
}

void ThreadedCapsuleModel::worldTwist(const BodyLoads& l, const Lumen& lumen, Vec3& v, Vec3& omega,
                                      double* normal_force) const {
  const Vec3 axis = l.R.col(0);  // x_b in the world
  const LumenPoint lp = lumen.closest(l.position);
  const Vec3 target = (axis.dot(lp.tangent) < 0.0 ? -1.0 : 1.0) * lp.tangent;  // the tangent the axis follows
  const Vec3 f_perp = l.force - l.force.dot(target) * target;
  // Outward direction of the wall the centre is nearest to (at the centreline: where the load pushes).
  Vec3 e = Vec3::Zero();
  if (lp.distance > 1e-12)
    e = lp.offset / lp.distance;
  else if (f_perp.norm() > 0.0)
    e = f_perp.normalized();
  const double gap = allowedOffset(lumen.boreRadius()) - lp.distance;  // >= 0 inside the allowed tube
  const double pressing = f_perp.dot(e);
  const bool on_wall = gap <= kContactBand && pressing > 0.0;
  const double n = on_wall ? pressing : 0.0;
  if (normal_force) *normal_force = n;
  const double f = loadFactor(n);

  // Axial force and torque against the thread's friction: [A B; B C] f [v; w] = [F_a; tau_a].
  const double fa = l.force.dot(axis), ta = l.torque.dot(axis);
  const double A = f * a_axial, B = f * b_coupling, C = f * c_spin;
  const double det = A * C - B * B;  // = f^2 rho ... > 0
  const double v_ax = (C * fa - B * ta) / det;
  const double w_ax = (A * ta - B * fa) / det;

  // Across the axis: on the wall the load's part along the wall slides the capsule round the bore against the same
  // friction A (the spin-induced climb neglected), the load into the wall is taken by it; penetration relaxed.
  Vec3 v_perp;
  if (on_wall)
    v_perp = (f_perp - pressing * e) / A + (kPenetrationRelaxation * gap) * e;
  else
    v_perp = f_perp / A + (gap < 0.0 ? kPenetrationRelaxation * gap : 0.0) * e;
  v = v_ax * axis + v_perp - v_perp.dot(axis) * axis;
  // The wall holds the axis on the tangent: the torque across the axis is its; misalignment relaxed.
  omega = w_ax * axis + kAlignmentRelaxation * axis.cross(target);
}

Vec6 ThreadedCapsuleModel::bodyTwistInLumen(const BodyLoads& l, const Lumen& lumen) const {
  Vec3 v, w;
  worldTwist(l, lumen, v, w);
  Vec6 t;
  t.head<3>().noalias() = l.R.transpose() * v;
  t.tail<3>().noalias() = l.R.transpose() * w;
  return t;
}

bool ThreadedCapsuleModel::onLumenWall(const BodyLoads& l, const Lumen& lumen) const {
  double n = 0.0;
  Vec3 v, w;
  worldTwist(l, lumen, v, w, &n);
  return n > 0.0;
}

}  // namespace rotamag::device

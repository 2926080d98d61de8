#pragma once
// type: rolling_sphere. The spherical rolling device of seed ch.4 (fig.4(c)): a sphere of radius r with a magnet
// (dipole m) at its centre, at low Reynolds number in the plant's fluid, rolling without slip on a support plane
// (the plant's floor) or moving freely when off it. Body frame: origin at the centre, dipole fixed in it.
//
// Drag (Stokes, unbounded fluid, times the configured wall factors k_t, k_r):
//   c_t = 6 pi eta r k_t          f_drag = -c_t v
//   c_r = 8 pi eta r^3 k_r        tau_drag = -c_r omega
// On the support (normal n, contact point c - r n, pressed: n . F < 0), no slip v = r omega x n, no penetration,
// contact force f_c = N n + f_t unknown. Force and torque balance about the centre give (docs/physics.md):
//   omega_n = (n . tau) / c_r                                  spin about n (no contact couple)
//   omega_t = (tau_t + r n x F_t) / (c_r + c_t r^2)            rolling; tau_t, F_t = parts tangential to the plane
//   v       = r omega_t x n                                     (+ a penetration correction -lambda gap n)
// so the rolling drag is c_roll = c_r + c_t r^2 (14 pi eta r^3 with k = 1) and the step-out rate of the seed's
// 1-DOF model (ch.3 eq 3, ch.4 eq 18) is m |B| / c_roll. Off the support (or pulled off it): v = F / c_t,
// omega = tau / c_r. Inertia is neglected (seed ch.5: "provided inertia has a negligible contribution").
#include "rotamag/device/device_model.h"

namespace rotamag::device {

class RollingSphereModel final : public DeviceModel, public BodyDynamics {
 public:
  // Penetration of the support is relaxed at this rate [1/s]; a centre within kContactBand of r above the plane
  // counts as touching (so rounding cannot make it chatter between contact and free fall).
  static constexpr double kPenetrationRelaxation = 100.0;
  static constexpr double kContactBand = 1e-9;  // [m]

  // Throws ConfigError if the description is invalid.
  static RollingSphereModel make(const DeviceDescription& spec, const FluidConfig& fluid, const Vec3& gravity);

  DeviceType type() const override { return DeviceType::kRollingSphere; }
  const DeviceDescription& description() const override { return spec; }
  const BodyDynamics& dynamics() const override { return *this; }
  // Rolling on the support: m |B| / c_roll [rad/s] (the 1-DOF step-out, seed ch.4 eq 18 with c = c_roll).
  double stepOutRate(double field_magnitude) const override;
  // Rolling without slip: axis n x v^ (n = +z), omega = |v_t| / r; the vertical part of v is ignored, the magnetic
  // force's contribution too (it is the field planner's to add, seed ch.5).
  FieldRotation fieldRotationFor(const Vec3& velocity) const override;
  // A sphere: zero turns, a "head" of radius r at the centre.
  CameraAppearance appearance() const override;
  Vec6 bodyTwist(const BodyLoads& loads, const SupportPlane& support) const override;
  bool onSupport(const BodyLoads& loads, const SupportPlane& support) const override;
  // In a lumen (seed ch.4 fig.7, 8): the same rolling without slip on the wall's tangent plane at the contact (the
  // no-slip condition v = r omega x n holds at the contact point whatever the wall's curvature; the penetration
  // correction keeps the centre on the tube of radius R_bore - r).
  Vec6 bodyTwistInLumen(const BodyLoads& loads, const Lumen& lumen) const override;
  bool onLumenWall(const BodyLoads& loads, const Lumen& lumen) const override;
  // The wall's tangent plane the sphere rests on in the lumen: at the bore's wall point nearest to the centre (where
  // the load pushes, at the centreline), normal pointing inward.
  SupportPlane lumenWallPlane(const BodyLoads& loads, const Lumen& lumen) const;

  // World twist (v of the centre, omega) under the loads; what bodyTwist returns in the body frame.
  void worldTwist(const BodyLoads& loads, const SupportPlane& support, Vec3& v, Vec3& omega) const;
  // Free rotation (no support): m |B| / c_r.
  double freeStepOutRate(double field_magnitude) const { return dipole.norm() * field_magnitude / c_rotation; }

  DeviceDescription spec;
  double radius = 0.0;        // r [m]
  double c_translation = 0.0; // c_t [N s/m]
  double c_rotation = 0.0;    // c_r [N m s]
  double c_rolling = 0.0;     // c_r + c_t r^2 [N m s]
  double mass = 0.0;          // [kg]
  double volume = 0.0;        // [m^3]
};

}  // namespace rotamag::device

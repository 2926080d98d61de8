#pragma once
// type: rolling_cylinder. The rolling "microrobot" devices of seed ch.3 (fig.4, fig.5): a cylinder of radius a and
// length L (x_b along its axis, origin at its centre) with a magnet at the centre polarised perpendicular to the
// axis, lying on a support plane (the plant's floor) and rolled about its axis by a rotating field.
//
// On the support (normal n, axis e = x_b made horizontal, rolling direction d = e x n), quasi-static (no inertia):
//   - roll about e with slip against friction: the contact point slips at s = v_d - a omega_e and the floor's
//     lubricated contact pulls back with -k_s s (along d); the fluid resists with c_t v_d and c_r omega_e:
//       [c_t + k_s    -a k_s      ] [v_d    ]   [F . d]
//       [-a k_s       c_r + a^2 k_s] [omega_e] = [tau . e]
//     With F . d = 0: v_d = eta a omega_e, eta = k_s / (c_t + k_s) (the distance per revolution is 2 pi a eta), and
//     omega_e = tau_e / c with c = c_r + a^2 c_t eta: the c of ch.3 eq 3, so the step-out m |B| / c *emerges* from
//     the lag torque m x B against this drag (eqs 2, 5). The file gives c and the distance per revolution; c_t is
//     Stokes' for the sphere of equal volume (times drag.translation_factor); k_s and c_r follow.
//   - slide along e against the fluid: v_e = F . e / c_t; turn about n: omega_n = tau . n / c_y (c_y: Stokes'
//     rotation of the equal-volume sphere times drag.rotation_factor);
//   - the line contact holds the axis horizontal and the centre at height a (both relaxed at
//     kPenetrationRelaxation).
// Off the support (or pulled off it): the free equal-volume sphere, v = F / c_t, omega = tau / c_y.
#include "rotamag/device/device_model.h"

namespace rotamag::device {

class RollingCylinderModel final : public DeviceModel, public BodyDynamics {
 public:
  static constexpr double kPenetrationRelaxation = 100.0;  // [1/s]
  static constexpr double kContactBand = 1e-9;             // [m]

  // Throws ConfigError if the description is invalid or its drag cannot be met (c <= a^2 c_t eta).
  static RollingCylinderModel make(const DeviceDescription& spec, const FluidConfig& fluid, const Vec3& gravity);

  DeviceType type() const override { return DeviceType::kRollingCylinder; }
  const DeviceDescription& description() const override { return spec; }
  const BodyDynamics& dynamics() const override { return *this; }
  // Rolling on the support: m |B| / c (ch.3 eq 3).
  double stepOutRate(double field_magnitude) const override;
  // Roll axis n x v^ (n = +z), omega = |v_t| / (distance per revolution / 2 pi).
  FieldRotation fieldRotationFor(const Vec3& velocity) const override;
  // A cylinder of radius a, end-to-end length L about x_b (body_radius, body_length).
  CameraAppearance appearance() const override;
  Vec6 bodyTwist(const BodyLoads& loads, const SupportPlane& support) const override;
  bool onSupport(const BodyLoads& loads, const SupportPlane& support) const override;
  void worldTwist(const BodyLoads& loads, const SupportPlane& support, Vec3& v, Vec3& omega) const;

  DeviceDescription spec;
  double radius = 0.0;          // a [m]
  double length = 0.0;          // L [m]
  double rolling_drag = 0.0;    // c [N m s] (eq 3)
  double slip_ratio = 0.0;      // eta = distance per revolution / (2 pi a)
  double c_translation = 0.0;   // c_t [N s/m]
  double c_turn = 0.0;          // c_y [N m s]
  double c_axis = 0.0;          // c_r [N m s] = c - a^2 c_t eta
  double k_slip = 0.0;          // k_s [N s/m] = eta c_t / (1 - eta)
};

}  // namespace rotamag::device

#pragma once
// type: threaded_capsule. The threaded capsule-mockup of seed ch.4 (fig.4(d), sec.III): a capsule with a 6.35 mm cube
// N52 magnet at its centre, dipole perpendicular to its axis, and an external screw thread (pitch 7 mm, depth 1.5 mm)
// that "converts rotation about the UMD's principal axis to propulsion parallel to its principal axis", driven through
// a lubricated PVC lumen of 22.2 mm bore. Body frame: origin at the centre (= the magnet's), x_b = the capsule axis.
//
// In the lumen (docs/physics.md "Threaded capsule in a lumen"): the axis follows the lumen tangent and the centre
// stays in the tube of radius R_bore - R (R = crest radius); weight and magnetic force press the capsule on the wall
// with the normal force N. The thread's crests slide on the wall with a lubricated (linear) friction, anisotropic:
// k_par along the thread, k_perp = k_par / rho across it (resistive-force theory of a screw, as for the swimmer's
// helix, seed ch.2 eq 35). With the lead angle tan(alpha) = pitch / (2 pi R), s = sin, c = cos, and the axial body
// friction a_b, the axial force F_a and axial torque tau_a balance (no inertia, seed ch.4 sec.II-B):
//   [F_a  ]       [ k_perp (rho s^2 + c^2) + a_b      -h R s c k_perp (1 - rho) ] [v    ]
//   [tau_a] = f_N [ -h R s c k_perp (1 - rho)          R^2 k_perp (rho c^2 + s^2) ] [omega]
// (h = +1 right-handed), f_N = (1 - phi) + phi N / N_ref the load dependence of the friction (phi of it boundary
// friction, proportional to N; N_ref = the capsule's weight). The file gives the seed's rotational drag c (ch.4 eq
// 18) = the Schur complement C - B^2 / A at f_N = 1 (the drag of a capsule advancing freely), rho and a_b; k_perp
// follows. A thread without slip (rho -> 0, a_b = 0) advances pitch/(2 pi) per radian; with slip the free advance is
// v/omega = -B/A. Step-out emerges: the axial torque (m x B) . x_b is at most m |B|, so above m |B| / c the spin
// cannot follow the field (ch.4 eq 18).
#include "rotamag/device/device_model.h"

namespace rotamag::device {

class ThreadedCapsuleModel final : public DeviceModel, public BodyDynamics {
 public:
  // Misalignment of the axis with the lumen tangent and penetration of the wall are relaxed at these rates [1/s]; a
  // centre within kContactBand of the tube's surface counts as touching (as rolling_sphere).
  static constexpr double kAlignmentRelaxation = 100.0;
  static constexpr double kPenetrationRelaxation = 100.0;
  static constexpr double kContactBand = 1e-9;  // [m]

  // Throws ConfigError if the description is invalid.
  static ThreadedCapsuleModel make(const DeviceDescription& spec, const Vec3& gravity);

  DeviceType type() const override { return DeviceType::kThreadedCapsule; }
  const DeviceDescription& description() const override { return spec; }
  const BodyDynamics& dynamics() const override { return *this; }
  // m |B| / c (seed ch.4 eq 18 with the rotational drag at the reference load).
  double stepOutRate(double field_magnitude) const override;
  // Spin about +-v^ (by the thread's handedness) at |v| / (free advance per radian); the lumen fixes the axis.
  FieldRotation fieldRotationFor(const Vec3& velocity) const override;
  // The capsule body and its thread as a helix (turns = length / pitch).
  CameraAppearance appearance() const override;
  // In the lumen: the constrained motion above. (Outside a lumen the plant refuses a capsule; the free 6-DOF mobility
  // of dynamics() is the axial block on an isotropic body, for reports.)
  Vec6 bodyTwistInLumen(const BodyLoads& loads, const Lumen& lumen) const override;
  bool onLumenWall(const BodyLoads& loads, const Lumen& lumen) const override;

  // World twist (v of the centre, omega) in the lumen; what bodyTwistInLumen returns in the body frame. `normal_force`
  // (optional) receives N (0 off the wall).
  void worldTwist(const BodyLoads& loads, const Lumen& lumen, Vec3& v, Vec3& omega,
                  double* normal_force = nullptr) const;
  // Free advance per radian of spin (F_a = 0): -B/A [m/rad]; its no-slip value is pitch / (2 pi).
  double advancePerRadian() const { return -b_coupling / a_axial; }
  // The friction factor f_N at normal force N.
  double loadFactor(double normal_force) const;
  // Radius of the tube the centre may occupy in a lumen of this bore radius.
  double allowedOffset(double bore_radius) const { return bore_radius - crest_radius; }

  DeviceDescription spec;
  double crest_radius = 0.0;    // R [m]
  double lead_angle = 0.0;      // alpha [rad]
  double k_perp = 0.0;          // wall friction across the thread at f_N = 1 [N s/m]
  double a_axial = 0.0;         // A [N s/m] at f_N = 1
  double b_coupling = 0.0;      // B [N s]
  double c_spin = 0.0;          // C [N m s]
  double c_drag = 0.0;          // c = C - B^2/A [N m s] (the file's rotational_drag)
  double mass = 0.0;            // [kg]
  double reference_load = 0.0;  // N_ref = m |g| [N]
};

}  // namespace rotamag::device

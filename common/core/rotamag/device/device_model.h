#pragma once
// A device type's model: what the plant integrates, what the planner inverts, what the cameras see. One interface
// for every device a file may name (rotamag/device/device_types.h picks the implementation by `type:`).
//   - dynamics():      the inputs of the low-Reynolds-number 6-DOF motion (seed ch.2 eq 35 about the body origin):
//                      resistance and mobility, where the magnet and the net weight sit, the dipole.
//   - stepOutRate():   the largest synchronous rotation rate for a field magnitude (seed ch.3 eq 3).
//   - fieldRotationFor(): the planner-side inverse, desired velocity -> field rotation axis and rate.
//   - appearance():    the silhouette parameters the cameras need (taken from the description).
// A const model: built once from a description and the fluid, no mutable state.
#include <string>

#include "rotamag/device/device_description.h"
#include "rotamag/device/lumen.h"
#include "rotamag/util/types.h"

namespace rotamag {

// Seed ch.2 sec.4.2: the experiments ran in corn syrup, eta ~ 2500 cP, rho ~ 1.36 g/ml.
struct FluidConfig {
  double viscosity = 2.5;   // eta [Pa s]
  double density = 1360.0;  // rho [kg/m^3]
};

// What a device model depends on besides its own file: the fluid and gravity (plant.yaml).
struct DeviceEnvironment {
  FluidConfig fluid;
  Vec3 gravity = Vec3(0.0, 0.0, -kStandardGravity);  // [m/s^2]
};

}  // namespace rotamag

namespace rotamag::device {

// Inputs of the 6-DOF low-Reynolds motion, body frame b (origin at the body's reference point, for the swimmer
// O_h with x_b = x_h): [v; omega]_b = mobility6 [f; tau]_b (seed ch.2 eq 35 inverted).
struct BodyDynamics {
  Mat6 resistance6 = Mat6::Identity();  // [A B; B^T C] about the body origin
  Mat6 mobility6 = Mat6::Identity();    // its inverse
  Vec3 magnet_offset = Vec3::Zero();    // body origin -> magnet centre, body frame [m]
  Vec3 dipole = Vec3::Zero();           // m in the body frame [A m^2]
  Vec3 com_offset = Vec3::Zero();       // where the net weight acts, body frame [m]
  Vec3 net_weight = Vec3::Zero();       // (mass - rho V) g, world [N]
};

// The planner-side inverse: the field rotation that produces a desired device velocity.
struct FieldRotation {
  Vec3 axis = Vec3::UnitZ();     // unit rotation axis of the field (world)
  double omega = 0.0;            // >= 0 [rad/s]
  bool axis_arbitrary = false;   // any axis works (e.g. the swimmer at v = d22 f): omega is what matters
};

// A plane the device may rest on (the plant's optional floor): free space is n . (x - point) >= 0.
struct SupportPlane {
  bool present = false;
  Vec3 point = Vec3::Zero();      // a point of the plane, world [m]
  Vec3 normal = Vec3::UnitZ();    // unit, pointing into the free space
};

// The non-fluidic loads on a device at its present pose, world frame: the plant sums magnetic force, magnetic
// couple and net weight; the torque is about the body origin.
struct BodyLoads {
  Mat3 R = Mat3::Identity();      // world_R_body
  Vec3 position = Vec3::Zero();   // body origin, world [m]
  Vec3 force = Vec3::Zero();      // [N]
  Vec3 torque = Vec3::Zero();     // about the body origin [N m]
};

// How the cameras see the device: the silhouette of a helix (possibly of zero turns) with a spherical head, and
// (threaded_capsule) a capsule body around x_b, in the body frame. Today's consumer (the localization's device
// geometry) reads the same numbers from the description.
struct CameraAppearance {
  double turns = 0.0;
  double helix_radius = 0.0;     // [m]
  double pitch = 0.0;            // [m]
  double filament_radius = 0.0;  // [m]
  double head_radius = 0.0;      // [m]
  double head_offset = 0.0;      // along x_b [m]
  // A capsule body (cylinder with hemispherical ends) centred on the origin along x_b; 0 = none. The capsule's
  // screw thread is the helix above (turns, pitch, helix_radius at mid-depth, filament_radius = half the depth).
  double body_radius = 0.0;      // [m]
  double body_length = 0.0;      // overall, end to end [m]
};

class DeviceModel {
 public:
  virtual ~DeviceModel() = default;

  virtual DeviceType type() const = 0;
  virtual const DeviceDescription& description() const = 0;
  const std::string& deviceId() const { return description().device_id; }

  virtual const BodyDynamics& dynamics() const = 0;
  // Largest synchronous rotation rate [rad/s] in a field of this magnitude [T].
  virtual double stepOutRate(double field_magnitude) const = 0;
  // Field rotation giving `velocity` [m/s] (world) at steady state, under this model's own net weight.
  virtual FieldRotation fieldRotationFor(const Vec3& velocity) const = 0;
  virtual CameraAppearance appearance() const = 0;

  // [v; omega] of the body origin in the BODY frame under `loads` (low Reynolds number: no inertia). Default: the
  // free 6-DOF mobility of dynamics() (seed ch.2 eq 35 inverted), which ignores `support`; a type with a contact
  // model (rolling_sphere) overrides it. No allocation.
  virtual Vec6 bodyTwist(const BodyLoads& loads, const SupportPlane& support) const {
    (void)support;
    Vec6 wrench_b;
    wrench_b.head<3>().noalias() = loads.R.transpose() * loads.force;
    wrench_b.tail<3>().noalias() = loads.R.transpose() * loads.torque;
    Vec6 twist_b;
    twist_b.noalias() = dynamics().mobility6 * wrench_b;
    return twist_b;
  }
  // True when `support` holds the device (the contact branch of bodyTwist); false for types without contact.
  virtual bool onSupport(const BodyLoads& loads, const SupportPlane& support) const {
    (void)loads;
    (void)support;
    return false;
  }
  // The same inside the plant's lumen (seed ch.4 sec.III), whose wall is the support. Default: the free motion
  // (bodyTwist without a support), as the floor is ignored by types without contact; rolling_sphere rolls on the
  // wall, threaded_capsule screws along it. No allocation.
  virtual Vec6 bodyTwistInLumen(const BodyLoads& loads, const Lumen& lumen) const {
    (void)lumen;
    return bodyTwist(loads, SupportPlane{});
  }
  // True when the lumen's wall holds the device (the contact branch of bodyTwistInLumen).
  virtual bool onLumenWall(const BodyLoads& loads, const Lumen& lumen) const {
    (void)loads;
    (void)lumen;
    return false;
  }
};

}  // namespace rotamag::device

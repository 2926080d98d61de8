#pragma once
// A device's contact hull: a capsule (a segment along the body's x_b with a radius) enclosing what the cameras
// see of it (rotamag/device/device_model.h CameraAppearance): the helix and its head, the sphere, the capsule body,
// the rolling cylinder (its flat ends rounded). One shape for every type keeps wall and device-device contact one
// closest-point computation.
#include "rotamag/device/device_model.h"
#include "rotamag/util/types.h"

namespace rotamag::contact {

struct CapsuleHull {
  double x_min = 0.0;   // segment end along x_b [m] (body frame)
  double x_max = 0.0;   // segment end along x_b [m]
  double radius = 0.0;  // [m]
};

// The hull of a device type from its appearance (rolling_cylinder: radius r, segment +-(L/2 - r) when L > 2r).
CapsuleHull deviceHull(const device::DeviceModel& model);

// The hull's segment in the world for body origin p and world_R_body R.
struct WorldCapsule {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  double radius = 0.0;
};
WorldCapsule placeHull(const CapsuleHull& hull, const Vec3& p, const Mat3& R);

}  // namespace rotamag::contact

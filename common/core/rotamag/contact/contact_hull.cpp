// Contact hulls from the device appearance.
#include "rotamag/contact/contact_hull.h"

#include <algorithm>

namespace rotamag::contact {

CapsuleHull deviceHull(const device::DeviceModel& model) {
  const device::CameraAppearance a = model.appearance();
  CapsuleHull h;
  if (a.body_radius > 0.0) {  // capsule body (threaded_capsule) or rolling cylinder: along x_b, centred
    h.radius = a.body_radius;
    const double half = std::max(0.0, 0.5 * a.body_length - a.body_radius);
    h.x_min = -half;
    h.x_max = half;
  }
  if (a.turns > 0.0) {  // helix of turns * pitch along x_b, centred on the origin (seed ch.2 fig.2)
    const double half = 0.5 * a.turns * a.pitch;
    h.x_min = std::min(h.x_min, -half);
    h.x_max = std::max(h.x_max, half);
    h.radius = std::max(h.radius, a.helix_radius + a.filament_radius);
  }
  if (a.head_radius > 0.0) {  // the head (swimmer) or the whole sphere (rolling_sphere), on x_b
    h.x_min = std::min(h.x_min, a.head_offset);
    h.x_max = std::max(h.x_max, a.head_offset);
    h.radius = std::max(h.radius, a.head_radius);
  }
  return h;
}

WorldCapsule placeHull(const CapsuleHull& hull, const Vec3& p, const Mat3& R) {
  WorldCapsule c;
  const Vec3 x = R.col(0);
  c.a = p + hull.x_min * x;
  c.b = p + hull.x_max * x;
  c.radius = hull.radius;
  return c;
}

}  // namespace rotamag::contact

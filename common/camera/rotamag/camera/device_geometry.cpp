#include "rotamag/camera/device_geometry.h"

#include <algorithm>
#include <cmath>

#include "rotamag/config/coil_config.h"  // ConfigError

namespace rotamag::camera {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void DeviceGeometry::validate() const {
  auto bad = [](const std::string& why) { throw ConfigError("device geometry: " + why); };
  if (shape != BodyShape::kHelix) {
    if (!(body_radius > 0 && body_radius < 0.1)) bad("body radius must be in (0, 100 mm)");
    if (shape == BodyShape::kCapsule && !(body_length >= 0 && body_length < 0.5))
      bad("capsule length must be in [0, 500 mm)");
    return;
  }
  if (!(turns > 0 && turns <= 50)) bad("turns must be in (0, 50]");
  if (!(helix_radius > 0 && helix_radius < 0.05)) bad("helix radius must be in (0, 50 mm)");
  if (!(pitch > 0 && pitch < 0.05)) bad("pitch must be in (0, 50 mm)");
  if (!(filament_radius > 0 && filament_radius < helix_radius * 2)) bad("filament radius must be in (0, 2 r_h)");
  if (!(head_radius >= 0 && head_radius < 0.05)) bad("head radius must be in [0, 50 mm)");
  if (!std::isfinite(head_offset) || std::abs(head_offset) > 0.1) bad("head offset must be within 100 mm");
}

Eigen::Vector3d DeviceGeometry::centreLine(double phi) const {
  // seed ch.2 eq 4 with r phi / tan(theta) = pitch phi / (2 pi)
  return {pitch * phi / (2 * kPi), helix_radius * std::cos(phi), helix_radius * std::sin(phi)};
}

std::vector<Eigen::Vector3d> DeviceGeometry::sampleCentreLine(double spacing) const {
  const double half = turns * kPi;
  const double ds_dphi = std::hypot(helix_radius, pitch / (2 * kPi));  // arc length per radian
  const int n = std::max(2, static_cast<int>(std::ceil(2 * half * ds_dphi / spacing)) + 1);
  std::vector<Eigen::Vector3d> pts(n);
  for (int i = 0; i < n; ++i) pts[i] = centreLine(-half + 2 * half * i / (n - 1));
  return pts;
}

double DeviceGeometry::boundingRadius() const {
  if (shape == BodyShape::kSphere) return body_radius;
  if (shape == BodyShape::kCapsule)
    return ends == CapsuleEnds::kHemispherical ? body_length / 2 + body_radius : std::hypot(body_length / 2, body_radius);
  const double helix = std::hypot(helixLength() / 2, helix_radius) + filament_radius;
  return std::max(helix, std::abs(head_offset) + head_radius);
}

DeviceGeometry sphereGeometry(double radius) {
  DeviceGeometry g;
  g.shape = BodyShape::kSphere;
  g.body_radius = radius;
  return g;
}

DeviceGeometry capsuleGeometry(double radius, double length, CapsuleEnds ends) {
  DeviceGeometry g;
  g.shape = BodyShape::kCapsule;
  g.body_radius = radius;
  g.body_length = length;
  g.ends = ends;
  return g;
}

DeviceGeometry deviceGeometry(const rotamag::DeviceDescription& d) {
  DeviceGeometry g;
  switch (d.type) {
    case rotamag::DeviceType::kHelicalSwimmer:
      g.turns = d.turns;
      g.helix_radius = d.helix_radius;
      g.pitch = d.pitch;
      g.filament_radius = d.filament_radius;
      g.head_radius = d.head_radius;
      g.head_offset = d.head_offset;
      return g;
    case rotamag::DeviceType::kRollingSphere:
      // The description's own radius (its CameraAppearance carries it as a head of zero offset).
      return sphereGeometry(d.sphere_radius);
    case rotamag::DeviceType::kRollingCylinder:  // seed ch.3: a flat-ended cylinder about x_b
      return capsuleGeometry(d.cylinder_radius, d.cylinder_length, CapsuleEnds::kFlat);
    case rotamag::DeviceType::kThreadedCapsule: {
      // Seen from outside, the thread's crests make the outline: a cylinder of the crest radius with rounded ends
      // over the file's end-to-end length (the thread itself is not drawn).
      const double r = 0.5 * d.capsule_diameter;
      return capsuleGeometry(r, std::max(0.0, d.capsule_length - 2.0 * r),
                             d.capsule_length > 2.0 * r ? CapsuleEnds::kHemispherical : CapsuleEnds::kFlat);
    }
  }
  throw ConfigError((d.source_file.empty() ? std::string("device") : d.source_file) + ": type: '" +
                    rotamag::deviceTypeName(d.type) + "' has no camera-side geometry");
}

DeviceGeometry loadDeviceGeometry(const std::string& path) {
  const DeviceGeometry g = deviceGeometry(rotamag::loadDeviceFile(path));
  try {
    g.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(path + (g.convex() ? ": body: " : ": helix/head: ") + e.what());
  }
  return g;
}

}  // namespace rotamag::camera

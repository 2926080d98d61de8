#pragma once
// What a camera sees of a device, in its body frame (origin O, x along the long axis):
//  - kHelix: the helical swimmer (seed ch.2 fig.2, sec.4.2): a right-handed helix of n turns, radius r_h and
//    pitch about x_h, centred at O_h, drawn as a tube of the filament radius; and a spherical head of radius r_m
//    centred at `head_offset` along x_h. The centre line is sampled once.
//  - kSphere: the rolling sphere of seed ch.4 fig.4(c): a ball of body_radius about O (its centre). Round from
//    every side, so it has no observable axis.
//  - kCapsule: a cylinder of body_radius r about x, body_length L between its end centres (hemispherical ends,
//    total length L + 2r) or between its end faces (flat ends), centred at O: the threaded capsule of ch.4
//    fig.4(d) without its thread (1.5 mm deep on a ~ 20 mm body: drawn as the smooth envelope). Symmetric end
//    to end: its axis is observable as a line, not its sign.
// Sphere and capsule are convex, so their silhouettes are computed exactly in perspective (convex_outline.h).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rotamag/config/device_file.h"

namespace rotamag::camera {

enum class BodyShape { kHelix, kSphere, kCapsule };
enum class CapsuleEnds { kHemispherical, kFlat };

struct DeviceGeometry {
  BodyShape shape = BodyShape::kHelix;
  // kHelix
  double turns = 3.5;               // n
  double helix_radius = 420e-6;     // r_h [m]
  double pitch = 1e-3;              // axial advance per turn [m]
  double filament_radius = 0.1e-3;  // [m]
  double head_radius = 0.45e-3;     // r_m [m]
  double head_offset = -2.25e-3;    // head centre along x_h from O_h [m]
  // kSphere, kCapsule
  double body_radius = 0.0;         // r [m]
  double body_length = 0.0;         // L [m] (kCapsule): between the end centres (hemispherical) or faces (flat)
  CapsuleEnds ends = CapsuleEnds::kHemispherical;

  bool convex() const { return shape != BodyShape::kHelix; }
  // Whether the silhouettes tell the body's axis (a sphere's do not).
  bool axisObservable() const { return shape != BodyShape::kSphere; }
  void validate() const;            // throws ConfigError
  double helixLength() const { return turns * pitch; }
  // Filament centre line in the helix frame, seed ch.2 eq 4 (tan(theta) = 2 pi r_h / pitch):
  // p(phi) = [pitch phi / (2 pi), r_h cos(phi), r_h sin(phi)], phi in [-n pi, n pi] so O_h is the centre.
  Eigen::Vector3d centreLine(double phi) const;
  // Samples of the centre line spaced at most `spacing` [m] along the filament.
  std::vector<Eigen::Vector3d> sampleCentreLine(double spacing) const;
  // Largest distance of any silhouette point from O_h [m] (for regions of interest).
  double boundingRadius() const;
};

// A ball of radius r; a capsule of radius r and cylinder length L (explicit parameters, so any device type whose
// body is a capsule maps onto it).
DeviceGeometry sphereGeometry(double radius);
DeviceGeometry capsuleGeometry(double radius, double length, CapsuleEnds ends = CapsuleEnds::kHemispherical);

// The camera-side geometry of a device description: a helical swimmer's helix {turns, radius, pitch,
// filament_radius} and head {radius, offset} (no head: radius 0); a rolling sphere's ball of sphere_radius.
// Throws ConfigError for a device type this model cannot draw.
DeviceGeometry deviceGeometry(const rotamag::DeviceDescription& device);

// A device file such as deploy/config/devices/swimmer.yaml read by the one device-file reader
// (rotamag::loadDeviceFile, common/config): the whole file is validated, so a misspelt key is the same error
// "file:line: key: ..." here as in the plant; then deviceGeometry() and validate().
DeviceGeometry loadDeviceGeometry(const std::string& path);

// A device as placed in the world (ground truth: rotamag/device/ground_truth).
struct DevicePlacement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // O_h (sphere, capsule: the centre) [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_R_body; x_h (capsule axis) = first column
  const DeviceGeometry* geometry = nullptr;                    // null = the renderer's default geometry
};

}  // namespace rotamag::camera

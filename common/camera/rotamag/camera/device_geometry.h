#pragma once
// What a camera sees of a helical swimmer (seed ch.2 fig.2, sec.4.2): a right-handed helix of n turns, radius
// r_h and pitch about x_h, centred at O_h, drawn as a tube of the filament radius; and a spherical head of radius
// r_m centred at `head_offset` along x_h. A const model with the centre line sampled once.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rotamag/config/device_file.h"

namespace rotamag::camera {

struct DeviceGeometry {
  double turns = 3.5;               // n
  double helix_radius = 420e-6;     // r_h [m]
  double pitch = 1e-3;              // axial advance per turn [m]
  double filament_radius = 0.1e-3;  // [m]
  double head_radius = 0.45e-3;     // r_m [m]
  double head_offset = -2.25e-3;    // head centre along x_h from O_h [m]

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

// The camera-side geometry of a device description: its helix {turns, radius, pitch, filament_radius} and head
// {radius, offset} (no head: radius 0). Throws ConfigError for a device type this model cannot draw.
DeviceGeometry deviceGeometry(const rotamag::DeviceDescription& device);

// A device file such as deploy/config/devices/swimmer.yaml read by the one device-file reader
// (rotamag::loadDeviceFile, common/config): the whole file is validated, so a misspelt key is the same error
// "file:line: key: ..." here as in the plant; then deviceGeometry() and validate().
DeviceGeometry loadDeviceGeometry(const std::string& path);

// A device as placed in the world (ground truth: rotamag/device/ground_truth).
struct DevicePlacement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          // O_h [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world_R_helix; x_h = first column
  const DeviceGeometry* geometry = nullptr;                    // null = the renderer's default geometry
};

}  // namespace rotamag::camera

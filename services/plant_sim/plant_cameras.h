#pragma once
// The simulated cameras of a plant: the camera rig named by plant.yaml's `cameras:` key (cameras.yaml, read by
// rotamag::camera::loadCameraRig) and, per plant device, the geometry the renderer draws, taken from that
// device's DeviceSpec so that what the cameras see is the swimmer that is simulated.
#include <string>
#include <vector>

#include "rotamag/plant/plant_config.h"
#include "rotamag/camera/camera_rig.h"
#include "rotamag/camera/device_geometry.h"

namespace rotamag::plant {

// CameraFrame.data is a sequence<octet, 1228800> (idl/camera.idl): up to 1280 x 960 mono8.
inline constexpr long kMaxFramePixels = 1228800;

struct PlantCameras {
  std::string rig_file;                          // resolved cameras.yaml ("" = no cameras)
  camera::CameraRig rig;                         // empty camera list when there are no cameras
  std::vector<camera::DeviceGeometry> geometry;  // one per plant device, in PlantConfig order

  bool enabled() const { return !rig.cameras.empty(); }
};

// The renderer's geometry of a device spec (camera::deviceGeometry): a swimmer's helix (turns, radius, pitch,
// filament radius; centre line of seed ch.2 eq 4, phi in [-n pi, n pi] about O_h) and head; a sphere's ball.
camera::DeviceGeometry renderGeometry(const DeviceSpec& spec);

// Loads config.cameras_file (none: no cameras) and checks it against the plant. Throws ConfigError naming the
// plant file and the rig file: frame_rate above 1 / integration.step (frames are taken at integration steps),
// an image larger than the CameraFrame bound, a camera_id longer than 31 characters, or a device geometry
// the renderer cannot draw.
PlantCameras loadPlantCameras(const PlantConfig& config);
void validate(const PlantCameras& cameras, const PlantConfig& config);

}  // namespace rotamag::plant

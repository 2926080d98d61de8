#include "plant_cameras.h"

#include <sstream>

namespace rotamag::plant {

// The camera-side model of the one device description (common/config device_file.h), the same the localization
// uses: a swimmer's helix and head, a rolling sphere's ball (drawn as its exact perspective outline).
camera::DeviceGeometry renderGeometry(const DeviceSpec& spec) { return camera::deviceGeometry(spec); }

void validate(const PlantCameras& cams, const PlantConfig& config) {
  const std::string where = (config.source_file.empty() ? std::string("plant config") : config.source_file) +
                            ": cameras (" + (cams.rig_file.empty() ? std::string("rig") : cams.rig_file) + "): ";
  auto bad = [&](const std::string& what) { throw ConfigError(where + what); };
  if (cams.geometry.size() != config.devices.size()) bad("one render geometry per plant device is required");
  for (std::size_t k = 0; k < cams.geometry.size(); ++k) {
    try {
      cams.geometry[k].validate();
    } catch (const ConfigError& e) {
      bad("device '" + config.devices[k].spec.device_id + "' cannot be rendered: " + e.what());
    }
  }
  if (!cams.enabled()) return;
  const double step = config.integration.step;
  if (!(cams.rig.frame_rate > 0) || cams.rig.frame_rate * step > 1.0 + 1e-12) {
    std::ostringstream os;
    os << "frame_rate " << cams.rig.frame_rate << " frames/s must be in (0, 1/integration.step = " << 1.0 / step
       << "]: frames are taken at integration steps";
    bad(os.str());
  }
  for (const camera::RigCamera& c : cams.rig.cameras) {
    const std::string& id = c.model.camera_id;
    if (id.empty() || id.size() > 31) bad("camera_id '" + id + "' must be 1..31 characters (IDL string<32>)");
    const long pixels = static_cast<long>(c.model.width) * c.model.height;
    if (pixels > kMaxFramePixels)
      bad("camera '" + id + "': " + std::to_string(c.model.width) + " x " + std::to_string(c.model.height) +
          " px exceeds the CameraFrame bound of " + std::to_string(kMaxFramePixels) + " pixels (1280 x 960)");
    try {
      c.model.validate();
    } catch (const ConfigError& e) {
      bad("camera '" + id + "': " + e.what());
    }
  }
}

PlantCameras loadPlantCameras(const PlantConfig& config) {
  PlantCameras cams;
  cams.geometry.reserve(config.devices.size());
  for (const DevicePlacement& d : config.devices) cams.geometry.push_back(renderGeometry(d.spec));
  cams.rig_file = config.cameras_file;
  if (!cams.rig_file.empty()) {
    try {
      cams.rig = camera::loadCameraRig(cams.rig_file);  // its errors name the rig file, line and key
    } catch (const ConfigError& e) {
      throw ConfigError((config.source_file.empty() ? std::string("plant config") : config.source_file) +
                        ": cameras: " + e.what());
    }
  }
  validate(cams, config);
  return cams;
}

}  // namespace rotamag::plant

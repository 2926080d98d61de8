// Fuzz target: the camera rig and camera calibration readers (common/camera loadCameraRig, loadCameraCalibration;
// deploy/config/cameras*.yaml and cameras*/*.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/camera/camera_rig.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "cameras.yaml", [](const std::string& p) { camera::loadCameraRig(p); });
  fuzz::fuzzFileReader<ConfigError>(data, size, "camera.yaml", [](const std::string& p) { camera::loadCameraCalibration(p); });
  return 0;
}

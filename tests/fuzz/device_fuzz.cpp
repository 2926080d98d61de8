// Fuzz target: the device-file reader (common/config loadDeviceFile, deploy/config/devices/*.yaml), the device model
// built from it (the plant's and the planner's makeDeviceModel) and the cameras' reading of the same file
// (common/camera loadDeviceGeometry).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/camera/device_geometry.h"
#include "rotamag/config/device_file.h"
#include "rotamag/device/device_types.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "device.yaml", [](const std::string& p) {
    const DeviceDescription d = loadDeviceFile(p);
    device::makeDeviceModel(d, DeviceEnvironment{});
  });
  fuzz::fuzzFileReader<ConfigError>(data, size, "device.yaml", [](const std::string& p) { camera::loadDeviceGeometry(p); });
  return 0;
}

// Fuzz target: the per-device calibration reader (common/config loadDeviceCalibration,
// deploy/config/calibration/*.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/config/device_calibration.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "calibration.yaml", [](const std::string& p) { loadDeviceCalibration(p); });
  return 0;
}

// Fuzz target: the coil drive configuration reader (services/coil_drive loadDriveConfig, deploy/config/drive.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/drive/drive_config.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "drive.yaml", [](const std::string& p) { drive::loadDriveConfig(p); });
  return 0;
}

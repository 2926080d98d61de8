// Fuzz target: the motor drive configuration reader (services/motor_drive loadMotorDriveConfig,
// deploy/config/motor_drive.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/motor_drive/motor_config.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "motor_drive.yaml", [](const std::string& p) { motor::loadMotorDriveConfig(p); });
  return 0;
}

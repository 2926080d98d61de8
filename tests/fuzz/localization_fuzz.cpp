// Fuzz target: the localization configuration reader (services/localization loadLocalizationConfig,
// deploy/config/localization*.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/vision/localization_config.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "localization.yaml", [](const std::string& p) { vision::loadLocalizationConfig(p); });
  return 0;
}

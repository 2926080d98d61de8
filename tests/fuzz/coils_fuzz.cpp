// Fuzz target: the coil configuration reader (common/config loadCoilConfig, deploy/config/coils.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/config/coil_config.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "coils.yaml", [](const std::string& p) { loadCoilConfig(p); });
  return 0;
}

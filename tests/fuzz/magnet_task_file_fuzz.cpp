// Fuzz target: the CLI magnet task file reader (services/cli loadMagnetTask, rotamag magnet task FILE).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "magnet_task_file.h"
#include "rotamag/util/config_error.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError>(data, size, "task.yaml", [](const std::string& p) { loadMagnetTask(p); });
  return 0;
}

// Fuzz target: the CLI waypoints file reader (services/cli loadWaypoints, rotamag goto --waypoints FILE).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include <stdexcept>
#include "waypoints_file.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  // Documented: std::runtime_error with the file and the reason.
  fuzz::fuzzFileReader<std::runtime_error>(data, size, "waypoints.yaml", [](const std::string& p) { loadWaypoints(p); });
  return 0;
}

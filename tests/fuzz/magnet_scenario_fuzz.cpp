// Fuzz target: the magnet scenario reader (services/bench parseMagnetScenario, deploy/scenarios/ch4.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/bench/magnet_scenario.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzTextReader<bench::MagnetScenarioError>(data, size, "fuzz_magnet_scenario.yaml", [](const std::string& text, const std::string& origin) {
    bench::parseMagnetScenario(text, origin);
  });
  return 0;
}

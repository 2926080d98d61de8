// Fuzz target: the ch.2 scenario reader (services/bench parseScenario, deploy/scenarios/ch2.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/bench/scenario.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzTextReader<bench::ScenarioError>(data, size, "fuzz_scenario.yaml", [](const std::string& text, const std::string& origin) {
    const bench::Scenario s = bench::parseScenario(text, origin);
    (void)s;
  });
  return 0;
}

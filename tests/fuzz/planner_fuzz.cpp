// Fuzz target: the field planner configuration reader (services/field_planner loadPlannerConfig, deploy/config/planner.yaml;
// its calibration paths resolve against deploy/config) and the planner built from it.
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/planner/field_planner.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError, std::invalid_argument>(data, size, "planner.yaml", [](const std::string& p) {
    const PlannerConfig c = loadPlannerConfig(p);
    try {
      FieldPlanner planner(c, 0);
    } catch (const std::exception& e) {
      fuzz::fuzzFinding(std::string("a loaded planner config failed in FieldPlanner: ") + e.what());
    }
  });
  return 0;
}

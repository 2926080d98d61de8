// Fuzz target: the magnet planner configuration reader (services/field_planner loadMagnetPlannerConfig and
// plannerRig, deploy/config/planner_magnet*.yaml) and the planner built from it.
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/planner/magnet_planner_config.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError, std::invalid_argument>(data, size, "planner_magnet.yaml", [](const std::string& p) {
    plannerRig(p);
    const MagnetPlannerConfig c = loadMagnetPlannerConfig(p);
    try {
      MagnetPlanner planner(c, 0);
    } catch (const std::exception& e) {
      fuzz::fuzzFinding(std::string("a loaded magnet planner config failed in MagnetPlanner: ") + e.what());
    }
  });
  return 0;
}

// Fuzz target: the plant configuration readers (services/plant_sim loadPlantConfig + validate, common/config
// loadPlantEnvironment, the bench's readMagnetPlantInfo; deploy/config/plant*.yaml, device paths resolving
// against deploy/config).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/bench/magnet_plant_info.h"
#include "rotamag/config/environment_file.h"
#include "rotamag/plant/plant_config.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzFileReader<ConfigError, std::invalid_argument>(data, size, "plant.yaml", [](const std::string& p) {
    const plant::PlantConfig c = plant::loadPlantConfig(p);
    plant::validate(c);
  });
  fuzz::fuzzFileReader<ConfigError>(data, size, "plant.yaml", [](const std::string& p) { loadPlantEnvironment(p); });
  // Documented: std::runtime_error naming the file.
  fuzz::fuzzFileReader<std::runtime_error>(data, size, "plant.yaml", [](const std::string& p) { bench::readMagnetPlantInfo(p); });
  return 0;
}

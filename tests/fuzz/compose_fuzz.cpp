// Fuzz target: the bench compose reader (services/bench parseCompose + startOrder, deploy/*.compose.yaml).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include "rotamag/bench/compose.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzTextReader<bench::ComposeError>(data, size, "fuzz.compose.yaml", [](const std::string& text, const std::string& origin) {
    const bench::ComposeFile f = bench::parseCompose(text, {{"ROTAMAG_BIN", "/bin"}, {"ROTAMAG_CONFIG", "/config"}, {"ROTAMAG_PLANT_CONFIG", "/config/plant.yaml"}, {"ROTAMAG_SOURCE", "/src"}, {"ROTAMAG_OUT", "/out"}, {"ROTAMAG_DOMAIN_ID", "80"}}, origin);
    bench::startOrder(f);
  });
  return 0;
}

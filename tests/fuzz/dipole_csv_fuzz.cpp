// Fuzz target: the CLI dipole calibration samples reader (services/cli parseDipoleSamplesCsv, rotamag magnet
// calibrate-dipole FILE.csv).
// Invariant (fuzz_reader.h): a clean load, or the documented error naming the file; nothing else.
#include "fuzz_reader.h"
#include <sstream>
#include <stdexcept>
#include "dipole_calibration.h"

using namespace rotamag;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  fuzz::fuzzTextReader<std::invalid_argument>(data, size, "fuzz_samples.csv", [](const std::string& text, const std::string& origin) {
    std::istringstream in(text);
    const DipoleSamples samples = parseDipoleSamplesCsv(in, origin);
    // The fit of parsed samples: a moment > 0 and finite, or std::invalid_argument (singular, no positive moment).
    try {
      const DipoleCalibration c = calibrateDipole(samples);
      fuzz::fuzzCheck(std::isfinite(c.magnitude) && c.magnitude > 0 && c.moment.allFinite(),
                      "dipole fit of parsed samples gave a non-finite or non-positive moment");
    } catch (const std::invalid_argument&) {
    }
  });
  return 0;
}

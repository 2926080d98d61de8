#include "rotamag/drive/analog_input.h"

#include <algorithm>
#include <limits>

namespace rotamag::drive {
namespace {

double voltsOf(double code, const AnalogInputScale& s) {
  return s.min_volts + (s.max_volts - s.min_volts) * code / s.maxdata;
}

}  // namespace

CurrentReading rawToAmps(uint32_t raw, const AnalogInputScale& s) {
  CurrentReading r;
  if (s.maxdata == 0) {
    r.amps = std::numeric_limits<double>::quiet_NaN();
    r.out_of_range = true;
    return r;
  }
  const uint32_t code = std::min(raw, s.maxdata);
  r.out_of_range = code == 0 || code == s.maxdata || raw > s.maxdata;
  r.amps = s.amps_per_volt * (voltsOf(code, s) - s.offset_volts);
  return r;
}

std::array<double, 2> measurableAmps(const AnalogInputScale& s) {
  if (s.maxdata == 0) return {0.0, 0.0};
  const double a = s.amps_per_volt * (s.min_volts - s.offset_volts);
  const double b = s.amps_per_volt * (s.max_volts - s.offset_volts);
  return {std::min(a, b), std::max(a, b)};
}

}  // namespace rotamag::drive

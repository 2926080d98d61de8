#pragma once
// Raw analog-input code -> amperes, for the current-monitor inputs of ComediCoilPort. Pure (no libcomedi), so
// the conversion the port runs is the one the unit tests check without hardware. The volts follow
// comedi_to_phys for a linear range, V = min + (max - min) * raw / maxdata; the amperes the monitor's gain,
// i = amps_per_volt * (V - offset_volts).
#include <array>
#include <cstdint>

namespace rotamag::drive {

struct AnalogInputScale {
  double min_volts = -10;   // the range's [min, max] (comedi_range)
  double max_volts = 10;
  uint32_t maxdata = 0;     // comedi_get_maxdata: the largest code
  double amps_per_volt = 1;
  double offset_volts = 0;
};

struct CurrentReading {
  double amps = 0;
  bool out_of_range = false;  // the code is at an end of the range (or past maxdata): the true value may be beyond
};

// A code at 0 or maxdata is a saturated converter, not a measurement: flagged (the value is the range end).
// maxdata = 0 (no range) gives NaN.
CurrentReading rawToAmps(uint32_t raw, const AnalogInputScale& s);

// The currents [lo, hi] at the ends of the input range (a reading there is flagged out_of_range).
std::array<double, 2> measurableAmps(const AnalogInputScale& s);

}  // namespace rotamag::drive

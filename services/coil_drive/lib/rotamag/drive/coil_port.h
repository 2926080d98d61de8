#pragma once
// Hardware port of the coil-current drive: a drive-core Port (rotamag/drive_core/port.h) whose three outputs
// are the channel currents [A] (x, y, z pair) and their rates [A/s]. The drive logic never asks which port it
// has (ARCHITECTURE: the swap between real and simulated hardware). Ports:
//   ComediCoilPort    comedilib analog output to the amplifiers, analog input of their current monitors
//                     (comedi_coil_port.h)
//   RecordingCoilPort records what was written (tests, benchmarks); can play back a measurement
//   SimCoilPort       rotamag/coil/command to the plant simulator (the executable's DDS adapter); does not
//                     measure: the plant publishes rotamag/coil/state itself
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "rotamag/drive_core/port.h"
#include "rotamag/util/types.h"

namespace rotamag::drive {

inline constexpr int kCoilChannels = 3;

class CoilPort : public Port {
 public:
  // Current commands [A] per channel and their rates [A/s]; enabled = amplifier output on. Called once per
  // loop tick; must not block for long. Throws std::runtime_error on a device error.
  virtual void writeCurrents(const Vec3& currents, const Vec3& rates, bool enabled) = 0;
  // Measured currents [A] per channel when canMeasure(): true with a new reading; bit c of `out_of_range` set
  // when channel c read at the end of its input range. Throws std::runtime_error on a device error.
  virtual bool readCurrents(Vec3& /*currents*/, uint32_t& /*out_of_range*/) { return false; }

  void write(const OutputFrame& out, bool enabled) final {
    writeCurrents(Vec3(out.value[0], out.value[1], out.value[2]), Vec3(out.rate[0], out.rate[1], out.rate[2]),
                  enabled);
  }
  bool read(Measurement& m) final {
    Vec3 i;
    uint32_t oor = 0;
    if (!readCurrents(i, oor)) return false;
    m.count = kCoilChannels;
    for (int c = 0; c < kCoilChannels; ++c) {
      m.value[c] = i[c];
      m.rate[c] = std::numeric_limits<double>::quiet_NaN();  // the current monitors give no rate
    }
    m.out_of_range = oor;
    return true;
  }
};

}  // namespace rotamag::drive

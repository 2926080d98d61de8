#pragma once
// What flows between a drive's allocator, the drive core and a hardware port: a fixed-capacity frame of
// actuator outputs (value and rate per output, in the actuator's SI unit), the hard per-output limits, and
// what a port measured. Fixed capacity so the loop never allocates.
//
//   coil drive:  3 outputs, channel currents [A] and their rates [A/s]
//   motor drive: e.g. spin angle [rad] and spin rate [rad/s] (+ pose axes of the arm, if the port takes them)
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace rotamag::drive {

inline constexpr int kMaxOutputs = 8;
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

struct OutputFrame {
  int count = 0;                           // outputs in use (the allocator's outputCount())
  std::array<double, kMaxOutputs> value{};  // commanded value per output
  std::array<double, kMaxOutputs> rate{};   // its time derivative, so a receiver may interpolate
  void setZero() {
    value.fill(0.0);
    rate.fill(0.0);
  }
  bool allFinite() const {
    for (int i = 0; i < count; ++i)
      if (!std::isfinite(value[i]) || !std::isfinite(rate[i])) return false;
    return true;
  }
};

// The hard limits of one output, enforced by the core on every frame as the last line of defence (the
// allocator is expected to stay inside them; a clamp is counted and reported as an error). As ETH's
// mag_manip exposes per-coil limits, every allocator states its own per output.
struct OutputLimits {
  double max_abs = kUnbounded;        // |value| (a current); kUnbounded for a wrapping angle
  double max_abs_rate = kUnbounded;   // |rate| (a motor speed); kUnbounded where the allocator bounds it
  const char* quantity = "output";    // for messages: "current", "spin rate"
};

// What a port measured (Port::read). `value`/`rate` as in OutputFrame; a rate the hardware does not measure
// is NaN.
struct Measurement {
  bool valid = false;         // false: nothing measured yet, or the last read failed
  int count = 0;
  std::array<double, kMaxOutputs> value{};
  std::array<double, kMaxOutputs> rate{};
  uint32_t out_of_range = 0;  // bit i: output i read at the end of the input range (true value may be beyond)
  double time = 0;            // the drive's time of the read [s] (set by the core)
};

// Streamed output (docs/drive.md "Streamed output"): the samples of the next `count` periods of `period` seconds
// starting at `start` (samples[0] is the present output), computed from the present state without advancing it.
// A port that plays them ahead of time (the simulated amplifiers, a buffered analog-output command, a motor
// controller's trajectory queue) keeps the output going when the loop is not scheduled; past the last sample it
// goes to the safe motion of each output (schedule_playback.h). See Allocator::lookahead, Port::acceptsSchedule.
inline constexpr int kMaxScheduleSamples = 256;
struct OutputSchedule {
  double start = 0;   // [s] drive time of samples[0]
  double period = 0;  // [s]
  int count = 0;
  std::array<OutputFrame, kMaxScheduleSamples> samples{};
  double end() const { return start + (count - 1) * period; }  // time of the last sample (the horizon)
};

}  // namespace rotamag::drive

#pragma once
// Playback of a streamed output schedule (outputs.h OutputSchedule), the output side's half of streamed output
// (docs/drive.md "Streamed output"): what an amplifier or a motor controller plays from the schedule the drive
// sent last, at any time t, so the output does not depend on the drive being scheduled every period.
//   within [start, end]: cubic Hermite interpolation of the samples' values and rates, so the played value and its
//                        rate are continuous (C1) and equal the drive's own samples at the sample instants;
//   past end:            each output goes to its configured safe motion (SafeMotion), flagged as expired;
//   before start:        samples[0] held (only a clock rounding can get here).
// Pure, allocation-free: the plant's right-hand side and the drive core (which predicts what its port is playing)
// call the same code.
#include "rotamag/drive_core/outputs.h"

namespace rotamag::drive {

// What one output does once the schedule has run out (the drive is not being scheduled).
struct SafeMotion {
  enum class Kind {
    kRampToZero,    // linear ramp from the last sample to 0 over `time` seconds, then 0 (a coil current)
    kContinueRate,  // keeps moving at the last sample's rate (a spin angle: the magnet keeps spinning)
    kApproach,      // moves towards `target` at |rate| <= `speed`, then holds it (an arm axis to its retract point)
    kHold,          // holds the last sample's value, rate 0 (an orientation)
  };
  Kind kind = Kind::kRampToZero;
  double time = 0.02;   // kRampToZero [s] (> 0)
  double target = 0;    // kApproach
  double speed = 0;     // kApproach [unit/s] (> 0)
};

struct SafeOutputs {
  std::array<SafeMotion, kMaxOutputs> motion{};
};

enum class PlaybackPhase {
  kPlaying,   // within the schedule
  kExpired,   // past its last sample, on the way to the safe output
  kSafe,      // past it and at the safe output (ramps done, approaches arrived; a moving kContinueRate output never is)
};

// The output at time t [s, the schedule's time axis] into `out` (count = s.count's frame count). `s` must have
// count >= 1 and period > 0 when count > 1.
PlaybackPhase playSchedule(const OutputSchedule& s, const SafeOutputs& safe, double t, OutputFrame& out);

}  // namespace rotamag::drive

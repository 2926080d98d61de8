#pragma once
// The drive's first seam: what turns a validated setpoint into actuator outputs over time. The drive core
// owns when (modes, watchdog, shutdown, faults); the allocator owns how (its reference generator, its
// actuator model and limits). One allocator per drive:
//   coil drive:  CoilAllocator  (rotating-field synthesiser + field -> current allocation, services/coil_drive)
//   motor drive: a motor allocator (magnet setpoint -> spin angle/rate within the motor's speed and
//                acceleration limits, + arm pose), later work
//
// Const model / mutable data: an allocator holds its calibration by const reference (or value) and keeps only
// the reference generator's state as mutable data. Every call below runs in the loop: no allocation.
#include <algorithm>
#include <string>

#include "rotamag/drive_core/outputs.h"

namespace rotamag::drive {

// What the allocator granted for an applied setpoint. An allocator that scales an infeasible request down
// says by how much and what binds; the core reports a change of `limiting` once.
struct Grant {
  double scale = 1;      // granted / requested (1 = feasible)
  std::string limiting;  // what binds ("voltage ch2"; a short literal, no allocation), empty when feasible
};

class Allocator {
 public:
  virtual ~Allocator() = default;

  // Number of outputs, 1..kMaxOutputs, fixed for the allocator's life, and the hard limit of each (the core
  // queries these once, at construction).
  virtual int outputCount() const = 0;
  virtual OutputLimits outputLimits(int i) const = 0;

  // Advances the reference by dt [s] (0 on the first tick: no advance) and writes the outputs for now.
  // Must not throw; a non-finite output faults the drive.
  virtual void step(double dt, OutputFrame& out) = 0;

  // Ramps the output to zero and holds it there: at the allocator's configured ramp rate, and if `within` is
  // finite, fast enough to be at zero within `within` seconds (the shutdown ramp).
  virtual void rampToZero(double within) = 0;
  // Forgets the request (an explicit stop: disable, setpoint enable = false, shutdown). The watchdog ramps
  // without forgetting, so the status still shows what was asked for.
  virtual void clearRequest() = 0;
  // Output to zero at once (a fault: the output can no longer be trusted).
  virtual void halt() = 0;
  // True when the present output is exactly zero (the core then writes Port::zero() while deactivated).
  virtual bool atZero() const = 0;

  // The message for the last grant, asked only when its `limiting` changed to non-empty (so the setpoint
  // path formats no text in the steady state).
  virtual std::string grantDetail() const { return {}; }

  // Streamed output (docs/drive.md "Streamed output"): fill `out` with the next `count` samples, `period` apart,
  // from the present state *without* advancing it (step a copy of the reference generator; samples[0] is the
  // present output). Returns the number of samples filled; 0 = this allocator does not stream.
  virtual int lookahead(double /*period*/, int /*count*/, OutputSchedule& /*out*/) const { return 0; }
  // A streamed schedule ran out while the drive was not scheduled: the port went to its safe output (`played`,
  // what it is playing now) behind the allocator's back. Continue from there towards the present target, so
  // the next output follows on from what the actuator does (no step back to the stale reference).
  virtual void resumeFrom(const OutputFrame& /*played*/) { halt(); }
};

// Allocator::lookahead for an allocator whose mutable state is its own (copyable) members: steps a copy.
template <class A>
int lookaheadByCopy(const A& self, double period, int count, OutputSchedule& out) {
  A copy(self);
  count = std::clamp(count, 1, kMaxScheduleSamples);
  copy.step(0.0, out.samples[0]);
  for (int j = 1; j < count; ++j) copy.step(period, out.samples[j]);
  out.period = period;
  out.count = count;
  return count;
}

// The typed half: validation and application of the drive's setpoint type (FieldSetpoint, a magnet setpoint).
template <class Setpoint>
class SetpointAllocator : public Allocator {
 public:
  // Empty string if valid, else the reason naming the field and the offending value. A rejected setpoint
  // changes nothing downstream.
  virtual std::string validate(const Setpoint& sp) const = 0;
  // False if the setpoint asks for zero output (its enable flag): the core ramps to zero and idles.
  virtual bool enables(const Setpoint& sp) const = 0;
  // Makes a valid, enabling setpoint the target. May throw std::exception if the request cannot be granted
  // at all; the setpoint then counts as rejected with what() as the reason, and the target is unchanged.
  virtual Grant apply(const Setpoint& sp) = 0;
};

}  // namespace rotamag::drive

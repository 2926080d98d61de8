#pragma once
// One clock for every service (docs/decisions.md "Simulated clock"). Paced rigs run on WallClock; a simulated
// bench runs on a SimClock (rotamag/dds/sim_clock.h) that follows the plant simulator's model time in lock-step.
// Loop timing, timers, watchdogs, timeouts, controllers and sample time stamps all read the process clock
// (processClock()); nothing else reads the system clock for them.
//
// Time is ns on one axis for both kinds: CLOCK_REALTIME ns since the Unix epoch (wall) or the plant's model time
// placed on that axis (sim: the epoch is the wall time when the plant started), so stamps look alike on the wire.
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace rotamag {

class Clock {
 public:
  virtual ~Clock() = default;
  // This process's present time [ns since the Unix epoch].
  virtual int64_t nowNs() = 0;
  double now() { return static_cast<double>(nowNs()) * 1e-9; }
  // Blocks until nowNs() >= deadline_ns (true) or until wake() (false, possibly early; a shutdown request wakes).
  // In lock-step, the calling thread is this process's activity: returning means it owns the present tick until
  // it calls sleepUntil again (the plant does not advance while an activity is busy).
  virtual bool sleepUntil(int64_t deadline_ns) = 0;
  // Any thread: an input arrived; the sleeping activity returns (in lock-step: at the next tick, with the input).
  virtual void wake() = 0;
  virtual bool simulated() const = 0;
};

// CLOCK_REALTIME stamps, CLOCK_MONOTONIC sleeps (a wall-clock step by NTP does not stretch a sleep).
class WallClock final : public Clock {
 public:
  int64_t nowNs() override;
  bool sleepUntil(int64_t deadline_ns) override;
  void wake() override;
  bool simulated() const override { return false; }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool woken_ = false;
};

// The clock of this process: a WallClock unless a simulated clock was installed (by the DDS layer's Node when
// ROTAMAG_CLOCK=sim). The installed clock must outlive every use; setProcessClock(nullptr) restores the wall clock.
Clock& processClock();
void setProcessClock(Clock* clock);

// Raw readings for the few places that measure the machine, not the model (loop jitter statistics, benchmarks,
// process supervision): never for model time, stamps or timeouts of the control loop.
int64_t wallNs();       // CLOCK_REALTIME
int64_t monotonicNs();  // CLOCK_MONOTONIC

inline int64_t secondsToNs(double s) { return static_cast<int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }

}  // namespace rotamag

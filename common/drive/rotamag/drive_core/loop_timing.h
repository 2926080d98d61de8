#pragma once
// Fixed-rate loop timing: absolute-deadline sleeps on CLOCK_MONOTONIC (clock_nanosleep TIMER_ABSTIME, so
// the period does not drift with the work done per tick), overrun counting, and period-error statistics
// (allocation-free histogram). Used by the drive executable and its benchmark.
#include <array>
#include <cstdint>
#include <string>
#include <time.h>

#include "rotamag/clock/clock.h"
#include "rotamag/util/realtime.h"

namespace rotamag::drive {

// Histogram of non-negative durations with 1 us bins up to 50 ms (larger values land in the last bin; the
// exact maximum is kept separately).
class DurationStats {
 public:
  void record(double seconds);
  void clear();
  uint64_t count() const { return count_; }
  double max() const { return max_; }                 // [s]
  double mean() const { return count_ ? sum_ / count_ : 0.0; }
  double quantile(double q) const;                     // [s], upper edge of the bin holding the q-quantile

 private:
  static constexpr int kBins = 50000;
  static constexpr double kBinWidth = 1e-6;
  std::array<uint32_t, kBins> bins_{};
  uint64_t count_ = 0;
  double max_ = 0;
  double sum_ = 0;
};

class PeriodicLoop {
 public:
  // On a simulated clock (clock->simulated()) the loop follows model time: every deadline is met exactly (a
  // 1 kHz loop ticks 1000 times per simulated second), there are no overruns and no jitter to record.
  // Otherwise it sleeps on CLOCK_MONOTONIC with absolute deadlines.
  explicit PeriodicLoop(double rate_hz, Clock* clock = nullptr);

  // Sleeps until the next deadline and returns it [s]: CLOCK_MONOTONIC, or model seconds since the loop's first
  // call plus one. A wake-up more than one period late counts an overrun and moves the schedule to now (missed
  // ticks are skipped, not bunched).
  double waitNext();

  double period() const { return period_ns_ * 1e-9; }
  uint64_t ticks() const { return ticks_; }
  uint64_t overruns() const { return overruns_; }
  const DurationStats& periodError() const { return period_error_; }  // | interval between wake-ups - period |
  const DurationStats& wakeLatency() const { return wake_latency_; }  // wake-up - deadline
  std::string summary() const;  // one line: rate, p50/p99/max period error, overruns
  void clearStats();

 private:
  int64_t period_ns_;
  Clock* clock_ = nullptr;  // simulated only
  int64_t origin_ns_ = 0;
  int64_t next_ns_ = 0;
  int64_t last_wake_ns_ = 0;
  uint64_t ticks_ = 0;
  uint64_t overruns_ = 0;
  DurationStats period_error_;
  DurationStats wake_latency_;
};

using rotamag::monotonicNs;  // CLOCK_MONOTONIC now [ns]

using rotamag::tryRealtime;  // rotamag/util/realtime.h

}  // namespace rotamag::drive

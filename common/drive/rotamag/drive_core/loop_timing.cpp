#include "rotamag/drive_core/loop_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rotamag::drive {
namespace {

timespec toTimespec(int64_t ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

}  // namespace

void DurationStats::record(double seconds) {
  if (!(seconds >= 0)) seconds = 0;
  const int bin = std::min(kBins - 1, static_cast<int>(seconds / kBinWidth));
  ++bins_[bin];
  ++count_;
  sum_ += seconds;
  max_ = std::max(max_, seconds);
}

void DurationStats::clear() {
  bins_.fill(0);
  count_ = 0;
  max_ = 0;
  sum_ = 0;
}

double DurationStats::quantile(double q) const {
  if (count_ == 0) return 0;
  const uint64_t rank = static_cast<uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * count_));
  uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= std::max<uint64_t>(rank, 1)) return std::min(max_, (b + 1) * kBinWidth);
  }
  return max_;
}

PeriodicLoop::PeriodicLoop(double rate_hz, Clock* clock)
    : period_ns_(static_cast<int64_t>(std::llround(1e9 / rate_hz))),
      clock_(clock != nullptr && clock->simulated() ? clock : nullptr) {}

double PeriodicLoop::waitNext() {
  if (clock_ != nullptr) {
    if (next_ns_ == 0) next_ns_ = origin_ns_ = clock_->nowNs();
    next_ns_ += period_ns_;
    // An early return (a wake-up, or a plant that is gone while stopping) still moves on by one period: the loop's
    // time is its deadlines, and a shutdown ramp must be able to finish without the plant.
    clock_->sleepUntil(next_ns_);
    ++ticks_;
    return (next_ns_ - origin_ns_) * 1e-9 + 1.0;
  }
  if (next_ns_ == 0) {
    next_ns_ = monotonicNs();
    last_wake_ns_ = 0;
  }
  next_ns_ += period_ns_;
  const timespec deadline = toTimespec(next_ns_);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    // A signal (e.g. SIGINT) interrupted the sleep: keep the deadline; the caller polls for shutdown.
  }
  const int64_t now = monotonicNs();
  ++ticks_;
  wake_latency_.record(std::max<int64_t>(0, now - next_ns_) * 1e-9);
  if (last_wake_ns_ != 0) period_error_.record(std::abs((now - last_wake_ns_) - period_ns_) * 1e-9);
  last_wake_ns_ = now;
  if (now - next_ns_ > period_ns_) {
    ++overruns_;
    next_ns_ = now;  // re-synchronise: the next deadline is one period from now
  }
  return next_ns_ * 1e-9;
}

void PeriodicLoop::clearStats() {
  period_error_.clear();
  wake_latency_.clear();
  overruns_ = 0;
  ticks_ = 0;
}

std::string PeriodicLoop::summary() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%.0f Hz, %llu ticks, period error p50 %.1f us p99 %.1f us max %.1f us, wake latency p99 %.1f us, "
                "%llu overruns",
                1.0 / period(), static_cast<unsigned long long>(ticks_), period_error_.quantile(0.5) * 1e6,
                period_error_.quantile(0.99) * 1e6, period_error_.max() * 1e6, wake_latency_.quantile(0.99) * 1e6,
                static_cast<unsigned long long>(overruns_));
  return buf;
}

}  // namespace rotamag::drive

#include "rotamag/clock/clock.h"

#include <time.h>

#include <atomic>
#include <chrono>

namespace rotamag {
namespace {
WallClock g_wall;
std::atomic<Clock*> g_clock{nullptr};
}  // namespace

int64_t wallNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int64_t WallClock::nowNs() { return wallNs(); }

bool WallClock::sleepUntil(int64_t deadline_ns) {
  // The deadline is on the CLOCK_REALTIME axis; the wait runs on steady_clock (CLOCK_MONOTONIC on Linux).
  const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(deadline_ns - wallNs());
  std::unique_lock<std::mutex> lock(mutex_);
  const bool early = cv_.wait_until(lock, until, [this] { return woken_; });
  woken_ = false;
  return !early;
}

void WallClock::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  cv_.notify_all();
}

Clock& processClock() {
  Clock* c = g_clock.load();
  return c != nullptr ? *c : g_wall;
}

void setProcessClock(Clock* clock) { g_clock.store(clock); }

}  // namespace rotamag

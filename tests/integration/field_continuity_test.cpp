// Field continuity (issue 12, docs/drive.md "Streamed output"): the coil drive streams its next 120 ms of currents
// with every command and the plant's amplifiers play them, so the field does not depend on the drive being
// scheduled every millisecond. On the WALL clock (the simulated clock stalls the whole model when the drive stops,
// by design), each test paced and alone on the machine (RUN_SERIAL):
//   - SIGSTOP of the coil drive for 80 ms every 1.5 s during a 30 s open-loop hover: altitude drift within 10 um
//     of an undisturbed run in the same test; with plain commands (stream.horizon 0) the same stalls sink it;
//   - a 2 s stall: the amplifiers (rotamag/coil/state) go to 0 A and flag it, the drive reports it on health and
//     in its status, and after SIGCONT it resumes cleanly: no current step (no voltage saturation or current limit
//     at the amplifiers), never above the pre-stall amplitude, back to it within the synthesiser's soft start.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "support/bench_stack.h"

using namespace rotamag;
using namespace rotamag::testing;
using namespace std::chrono_literals;

namespace {

constexpr uint32_t kVoltageSaturation = 1u << 1;  // CoilState.fault_flags (idl/coil.idl)
constexpr uint32_t kCurrentLimit = 1u << 0;
constexpr uint32_t kCommandExpired = 1u << 3;

struct HoverFigures {
  double drift = 0;  // [m] z end - start over the record
  double trend = 0;  // [m] fitted z velocity x span
  double span = 0;   // [s]
  int stalls = 0;
  uint64_t expired = 0;  // the drive's stream_expired counter
  uint64_t resyncs = 0;  // the plant fell > 100 ms behind the wall clock and dropped the lag (during the record)
};

// A paced plant that cannot keep real time (the machine is overloaded: other work on the two cores) drops lag, and
// a paced hover then drifts by itself (measured: 60-900 um in 30 s undisturbed, with and without streaming, at load
// average 7-10): the comparison would judge the machine, not the drive. Such runs are reported and not judged.
bool judged(const HoverFigures& a, const HoverFigures& b) { return a.resyncs == 0 && b.resyncs == 0; }

// 30 s open-loop hover on a paced stack; with `stall`, the coil drive is stopped for 80 ms every 1.5 s.
HoverFigures hover(const std::string& name, bool stall, double stream_horizon = -1) {
  StackOptions o{name};
  o.sim_clock = false;
  o.drive_stream_horizon = stream_horizon;
  BenchStack s(o);
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(6);
  const uint64_t resyncs_before = s.healthCounter("plant-sim", "resyncs");
  std::atomic<bool> done{false};
  std::atomic<int> stalls{0};
  std::thread stopper;
  if (stall) {
    stopper = std::thread([&] {
      const pid_t pid = s.drive()->pid();
      while (!done) {
        std::this_thread::sleep_for(1420ms);
        if (done) break;
        ::kill(pid, SIGSTOP);
        std::this_thread::sleep_for(80ms);
        ::kill(pid, SIGCONT);
        ++stalls;
      }
    });
  }
  const auto rec = s.record(30.0);
  done = true;
  if (stopper.joinable()) stopper.join();
  EXPECT_GT(rec.size(), 1000u) << s.logs();
  HoverFigures f;
  if (rec.size() < 2) return f;
  f.span = rec.back().t - rec.front().t;
  f.drift = rec.back().p.z() - rec.front().p.z();
  f.trend = fitVelocity(rec).z() * f.span;
  f.stalls = stalls;
  s.advance(0.5);  // the last health report
  f.expired = s.healthCounter("coil-drive", "stream_expired");
  f.resyncs = s.healthCounter("plant-sim", "resyncs") - resyncs_before;
  std::printf("%s: z drift %.2f um, trend %.2f um over %.1f s, %d stalls of 80 ms, stream ran out %llu times, plant "
              "dropped lag %llu times\n",
              name.c_str(), f.drift * 1e6, f.trend * 1e6, f.span, f.stalls, static_cast<unsigned long long>(f.expired),
              static_cast<unsigned long long>(f.resyncs));
  return f;
}

}  // namespace

TEST(FieldContinuity, ShortDriveStallsDoNotMoveTheHover) {
  const HoverFigures quiet = hover("continuity_quiet", false);
  const HoverFigures stalled = hover("continuity_stalled", true);
  EXPECT_GE(stalled.stalls, 15) << "the stalls did not happen";
  if (!judged(quiet, stalled)) GTEST_SKIP() << "the paced plant could not keep real time (machine overloaded)";
  EXPECT_EQ(stalled.expired, 0u) << "an 80 ms stall ran past the 120 ms horizon";
  EXPECT_LT(std::abs(stalled.drift - quiet.drift), 10e-6);
  EXPECT_LT(std::abs(stalled.trend - quiet.trend), 10e-6);
  EXPECT_GT(stalled.span, 25.0) << "plant fell far behind real time";
}

// The same stalls with plain commands (the amplifiers hold the last one): the test's stalls do reach the field.
TEST(FieldContinuity, PlainCommandsSinkDuringTheSameStalls) {
  const HoverFigures quiet = hover("continuity_plain_quiet", false, 0.0);
  const HoverFigures stalled = hover("continuity_plain_stalled", true, 0.0);
  EXPECT_GE(stalled.stalls, 15);
  if (!judged(quiet, stalled)) GTEST_SKIP() << "the paced plant could not keep real time (machine overloaded)";
  EXPECT_GT(std::abs(stalled.drift - quiet.drift), 30e-6) << "without streaming the stalls should sink the swimmer";
}

TEST(FieldContinuity, LongDriveStallGoesToZeroAndResumesCleanly) {
  StackOptions o{"continuity_long_stall"};
  o.sim_clock = false;
  o.drive_watchdog_timeout = 0.5;
  BenchStack s(o);
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(5);
  // The rotating field's envelope before the stall.
  double before = 0;
  for (const double end = s.now() + 1.0; s.now() < end; std::this_thread::sleep_for(2ms))
    if (auto c = s.latestCoils()) before = std::max(before, maxAbsCurrent(*c));
  ASSERT_GT(before, 1.0) << "coils never ran\n" << s.logs();

  const pid_t pid = s.drive()->pid();
  ::kill(pid, SIGSTOP);
  const double stopped = s.now();
  double to_zero = -1;
  uint32_t flags_stalled = 0;
  while (s.now() - stopped < 2.0) {
    if (auto c = s.latestCoils()) {
      if (s.now() - stopped > 0.05) flags_stalled |= c->fault_flags();
      if (to_zero < 0 && maxAbsCurrent(*c) < 1e-3) to_zero = s.now() - stopped;
      if (to_zero >= 0 && maxAbsCurrent(*c) >= 1e-3) to_zero = -2;  // not held at zero
    }
    std::this_thread::sleep_for(2ms);
  }
  ::kill(pid, SIGCONT);
  const double resumed = s.now();
  std::printf("2 s stall: coils below 1 mA %.3f s after SIGSTOP (horizon 0.12 s + 0.02 s ramp + coil decay)\n",
              to_zero);
  EXPECT_GT(to_zero, 0.10) << "the field went before the horizon";
  EXPECT_LT(to_zero, 0.6) << "coils not at zero (or not held there) during the stall\n" << s.logs();
  EXPECT_TRUE(flags_stalled & kCommandExpired) << "the amplifiers did not flag the expired stream";

  // Resumes cleanly: no step (the amplifiers neither saturate nor limit), never above the envelope, back to it.
  uint32_t flags_after = 0;
  double peak_after = 0, envelope_late = 0;
  while (s.now() - resumed < 2.5) {
    if (auto c = s.latestCoils()) {
      flags_after |= c->fault_flags();
      peak_after = std::max(peak_after, maxAbsCurrent(*c));
      if (s.now() - resumed > 1.5) envelope_late = std::max(envelope_late, maxAbsCurrent(*c));
    }
    std::this_thread::sleep_for(2ms);
  }
  std::printf("after SIGCONT: envelope %.3f A (before %.3f A), peak %.3f A, amplifier flags 0x%x\n", envelope_late,
              before, peak_after, flags_after);
  EXPECT_FALSE(flags_after & (kVoltageSaturation | kCurrentLimit)) << "a current step at the resume";
  EXPECT_LT(peak_after, 1.05 * before);
  EXPECT_NEAR(envelope_late, before, 0.05 * before) << "the drive did not return to the setpoint";
  auto d = s.latestDrive();
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->mode(), msg::DRIVE_RUNNING);
  EXPECT_GE(s.healthCounter("coil-drive", "stream_expired"), 1u) << "the stall is not reported on health";
  bool reported = d->last_error().to_string().find("stream ran out") != std::string::npos;
  for (const auto& h : s.healthOf("coil-drive"))
    reported |= h.last_error().to_string().find("stream ran out") != std::string::npos;
  EXPECT_TRUE(reported) << "no health error names the stall";
}

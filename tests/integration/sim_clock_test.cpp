// The simulated clock end to end (docs/decisions.md "Simulated clock"): the whole stack in lock-step on the
// plant's model time. Same physics as paced, identical results run after run, and a drive that stops
// answering stops model time instead of letting the plant run on without it.
#include <signal.h>

#include <algorithm>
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

// Open loop: hover 2 s, then 0.35 mm/s along +x (the acceleration cap ramps it in 3.5 s); ground truth of the
// ramp and 3 s of steady flight.
std::vector<TimedPosition> openLoopRun(const std::string& name) {
  StackOptions o{name};
  o.sim_clock = true;
  BenchStack s(o);
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(2.0);
  s.sendVelocity(Vec3(0.35e-3, 0, 0));
  return s.record(7.0);
}

struct ClosedLoopFigures {
  double hold_rms = 0;        // [m] |p - goal| over the settled hold
  double cross_track_rms = 0; // [m] over the middle of the square's sides
  double speed_error = 0;     // relative, mean over the sides
  double localization_rms = 0;
  size_t poses = 0;
};

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

// Closed loop on the cameras at the planner's own viscosity: hold 8 s (after 6 s of settling), then a 3 mm
// square at 0.2 mm/s. Judged on ground truth; localization error on the poses of the hold.
ClosedLoopFigures closedLoopRun(const std::string& name, bool simulated) {
  StackOptions o{name};
  o.sim_clock = simulated;
  o.start_localization = true;
  BenchStack s(o);
  s.waitReady(30.0);
  const Vec3 p0 = holdWhereItIs(s, 2.0);
  s.advance(6.0);
  ClosedLoopFigures f;
  auto [hold, poses] = s.recordWithPoses(8.0);
  if (hold.size() < 500) throw std::runtime_error("hold not recorded\n" + s.logs());
  double sum2 = 0;
  for (const auto& h : hold) sum2 += (h.p - p0).squaredNorm();
  f.hold_rms = std::sqrt(sum2 / hold.size());
  double l2 = 0;
  size_t n = 0;
  for (const auto& p : poses)
    for (size_t i = 1; i < hold.size(); ++i)
      if (hold[i - 1].stamp_ns <= p.stamp_ns && p.stamp_ns <= hold[i].stamp_ns) {
        const double w = double(p.stamp_ns - hold[i - 1].stamp_ns) /
                         double(std::max<int64_t>(1, hold[i].stamp_ns - hold[i - 1].stamp_ns));
        l2 += (p.p - (hold[i - 1].p + w * (hold[i].p - hold[i - 1].p))).squaredNorm();
        ++n;
        break;
      }
  f.poses = n;
  f.localization_rms = n > 0 ? std::sqrt(l2 / n) : 1.0;

  const double side = 3e-3, speed = 0.2e-3;
  const Vec3 c[5] = {p0, p0 + Vec3(side, 0, 0), p0 + Vec3(side, side, 0), p0 + Vec3(0, side, 0), p0};
  s.sendPath({{c[1], speed}, {c[2], speed}, {c[3], speed}, {c[4], speed}});
  const auto square = s.record(4 * side / speed + 4.0);
  double ct2 = 0, speed_err = 0;
  size_t m = 0;
  for (int k = 0; k < 4; ++k) {
    const Vec3 d = (c[k + 1] - c[k]).normalized();
    std::vector<TimedPosition> leg;
    for (const auto& r : square) {
      const double along = (r.p - c[k]).dot(d);
      if (along < 0.3 * side || along > 0.9 * side || distanceToSegment(r.p, c[k], c[k + 1]) > 0.5e-3) continue;
      leg.push_back(r);
      ct2 += std::pow(distanceToSegment(r.p, c[k], c[k + 1]), 2);
      ++m;
    }
    if (leg.size() < 100) throw std::runtime_error("square side not flown\n" + s.logs());
    speed_err += std::abs(fitVelocity(leg).norm() / speed - 1) / 4;
  }
  f.cross_track_rms = std::sqrt(ct2 / m);
  f.speed_error = speed_err;
  return f;
}

// |a - b| within 10 % of the larger, or within an absolute floor for figures at the noise level.
void expectClose(const char* what, double paced, double sim, double floor) {
  const double tol = std::max(0.10 * std::max(std::abs(paced), std::abs(sim)), floor);
  std::printf("  %-22s paced %10.3f  simulated %10.3f  (|diff| %.3f, allowed %.3f)\n", what, paced * 1e6, sim * 1e6,
              std::abs(paced - sim) * 1e6, tol * 1e6);
  EXPECT_NEAR(paced, sim, tol) << what;
}

}  // namespace

// Lock-step makes runs deterministic: the same commands at the same model instants give the same trajectory, to
// the last bit (paced, the same run differs by the scheduling of five processes).
TEST(SimulatedClock, RepeatedRunsAreIdentical) {
  const auto a = openLoopRun("sim_repeat_a");
  const auto b = openLoopRun("sim_repeat_b");
  ASSERT_GT(a.size(), 1000u);
  ASSERT_EQ(a.size(), b.size()) << "the same model interval should hold the same samples";
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_NEAR(a[i].t, b[i].t, 1e-9);
    worst = std::max(worst, (a[i].p - b[i].p).norm());
  }
  const std::vector<TimedPosition> steady(a.end() - 600, a.end());  // the last 3 s (200 Hz)
  const Vec3 v = fitVelocity(steady);
  std::printf("two simulated runs: %zu samples each, largest position difference %.3g m, velocity %.4f mm/s\n",
              a.size(), worst, v.norm() * 1e3);
  EXPECT_LT(worst, 1e-15) << "lock-step runs differ";
  EXPECT_NEAR(v.x(), 0.35e-3, 0.02 * 0.35e-3) << "and the physics is the bench's";
}

// The same closed-loop scenario paced and simulated: hold, cross-track, speed and localization agree.
TEST(SimulatedClock, PacedAndSimulatedGiveTheSamePhysics) {
  const ClosedLoopFigures sim = closedLoopRun("sim_vs_paced_sim", true);
  const ClosedLoopFigures paced = closedLoopRun("sim_vs_paced_paced", false);
  std::printf("closed loop, paced vs simulated [um, speed error x 1e6]:\n");
  expectClose("hold RMS", paced.hold_rms, sim.hold_rms, 3e-6);
  expectClose("square cross-track RMS", paced.cross_track_rms, sim.cross_track_rms, 3e-6);
  expectClose("square speed error", paced.speed_error, sim.speed_error, 0.01);
  expectClose("localization RMS", paced.localization_rms, sim.localization_rms, 3e-6);
  EXPECT_GT(sim.poses, 150u);
  EXPECT_GT(paced.poses, 150u);
}

// A drive that stops answering (SIGSTOP) stops model time: the plant does not simulate a field the drive never
// commanded. Once it resumes, the clock and the hover go on as if nothing happened.
TEST(SimulatedClock, StalledDriveStallsTheClock) {
  StackOptions o{"sim_drive_stalled"};
  o.sim_clock = true;
  BenchStack s(o);
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  s.advance(3.0);
  const double z0 = s.latestTruth()->position().z();
  std::atomic<double> t_before{0}, t_after{0};
  std::thread stopper([&] {
    std::this_thread::sleep_for(300ms);  // wall: the main thread is inside advance(), not holding the model
    ::kill(s.drive()->pid(), SIGSTOP);
    std::this_thread::sleep_for(1500ms);
    t_before = s.latestTruth()->sim_time();
    std::this_thread::sleep_for(2000ms);
    t_after = s.latestTruth()->sim_time();
    ::kill(s.drive()->pid(), SIGCONT);
  });
  s.advance(5.0);
  stopper.join();
  const double z1 = s.latestTruth()->position().z();
  std::printf("drive stopped for 3.5 s of wall time: model time moved %.4f s over the last 2 s of it; hover moved "
              "%.2f um in the 5 s\n", t_after - t_before, (z1 - z0) * 1e6);
  EXPECT_GT(t_before.load(), 3.0);
  EXPECT_LT(t_after - t_before, 0.006) << "model time ran on without the drive";
  EXPECT_LT(std::abs(z1 - z0), 10e-6) << "the stall changed the physics";
  uint64_t stalls = 0;
  for (const auto& h : s.healthOf("plant-sim"))
    for (const auto& c : h.counters())
      if (c.name().to_string() == "lockstep_stalls") stalls = std::max<uint64_t>(stalls, c.value());
  EXPECT_GE(stalls, 1u) << "the stall is not reported on rotamag/health";
}

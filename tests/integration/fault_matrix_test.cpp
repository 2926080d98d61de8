// Issue 12's fault matrix: SIGKILL one service of the closed loop (paced: real time, as on a rig) during a
// hover or a path, measure the time from the kill until the actuators are safe, restart the service and check
// the system comes back to a defined state:
//   - safe = coils at 0 A as the simulated amplifiers report them (rotamag/coil/state); where the plant itself is
//     killed, as the drive's commands show (rotamag/coil/command);
//   - drive restarted: idle, then it follows the planner's next valid setpoint (the planner never stopped);
//   - planner restarted: idle, the coils stay at 0 A until a new operator command, which it then follows;
//   - localization restarted: it re-acquires swimmer1 under the same ID; the planner, stopped by the loss, stays
//     stopped until a new operator command;
//   - plant restarted: ground truth again, the coils at 0 A (the planner stopped when the poses did).
// The suite runs the planner and the drive during a hover; the whole matrix is a bench (a few minutes):
//   build/tests/integration/integration_fault_matrix --gtest_also_run_disabled_tests \
//       --gtest_filter='FaultMatrix.DISABLED_AllServices' | grep '^\[fault'
// Results: docs/reliability.md "Fault matrix".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "support/bench_stack.h"

using namespace rotamag;
using namespace rotamag::testing;

namespace {

constexpr double kZeroCurrent = 0.02;  // [A]: "at 0 A" (the currents' settling noise is far below)

// Waits (bounded) until `pred`; returns the time it took, or a negative number.
template <class Pred>
double timeUntil(BenchStack& s, Pred pred, double timeout) {
  const double t0 = s.now();
  while (s.now() - t0 < timeout) {
    if (pred()) return s.now() - t0;
    s.advance(0.002);
  }
  return -1;
}

struct Expectation {
  double to_safe_bound;  // [s] what the design gives (watchdogs, horizons, ramps) + the paced stack's slack
  std::string by;        // which mechanism makes it safe
};

Expectation expected(const std::string& service, double watchdog) {
  // Ramp 0.6 T/s from <= 8 mT: 0.014 s. Slack: a paced stack on two loaded cores (stalls of tens of ms, the
  // localization's frame sets) - the bound says the mechanism acted, the printed figure is the measurement.
  // The planner's bound stays below the localization_timeout (0.5 s), so it shows the drive's watchdog acted.
  constexpr double kRamp = 0.02, kSlack = 1.0;
  if (service == "planner") return {watchdog + kRamp + 0.25, "drive watchdog (setpoints stop)"};
  if (service == "drive") return {0.12 + 0.02 + kSlack, "amplifiers play the streamed 120 ms, ramp 20 ms"};
  if (service == "localization") return {0.5 + kRamp + kSlack, "planner localization_timeout 0.5 s, disable"};
  return {0.1 + 0.5 + kRamp + kSlack, "no frames -> no poses -> planner stops -> drive zeros"};
}

void killAndRestart(const std::string& service, const std::string& phase, double watchdog) {
  StackOptions o{"fault_" + service + "_" + phase};
  o.sim_clock = false;  // real time, as on a rig (and the plant, the simulated clock's master, is killed too)
  o.start_localization = true;
  o.drive_watchdog_timeout = watchdog;
  BenchStack s(o);
  s.waitReady(30.0);
  const Vec3 p0 = holdWhereItIs(s, 3);
  s.advance(2);
  if (phase == "path") {
    sendPathAccepted(s, {{p0, 0.0}, {p0 + Vec3(1e-3, 0, 0), 0.2e-3}});
    s.advance(1);
  }
  ASSERT_GT(currentEnvelope(s, 0.5), 0.3) << "coils not running before the kill\n" << s.logs();

  s.service(service)->kill9();
  const Expectation e = expected(service, watchdog);
  double to_safe;
  if (service == "plant") {
    to_safe = timeUntil(
        s, [&] {
          auto c = s.latestCommand();
          return c && (!c->enabled() || maxAbsCurrent(*c) < kZeroCurrent);
        },
        10.0);
  } else {
    to_safe = timeUntil(
        s, [&] {
          auto c = s.latestCoils();
          return c && maxAbsCurrent(*c) < kZeroCurrent;
        },
        10.0);
  }
  std::printf("[fault] %-12s %-5s watchdog %.2f s: safe %.3f s after SIGKILL (%s)\n", service.c_str(), phase.c_str(),
              watchdog, to_safe, e.by.c_str());
  ASSERT_GE(to_safe, 0) << service << " killed: never safe within 10 s\n" << s.logs();
  EXPECT_LT(to_safe, e.to_safe_bound) << e.by;

  // Restart, and the defined state.
  s.restart(service);
  std::string state;
  if (service == "drive") {
    // The planner kept steering: the new drive starts idle and follows its next valid setpoint.
    const double back = timeUntil(
        s, [&] {
          auto d = s.latestDrive();
          auto c = s.latestCoils();
          return d && d->mode() == msg::DRIVE_RUNNING && c && maxAbsCurrent(*c) > 0.3;
        },
        30.0);
    EXPECT_GE(back, 0) << "restarted drive never followed the planner again\n" << s.logs();
    state = "drive idle, then running on the planner's setpoints after " + std::to_string(back) + " s";
  } else {
    if (service == "plant") {
      EXPECT_GE(timeUntil(s, [&] { return s.latestTruth().has_value() && s.plant()->running(); }, 30.0), 0) << s.logs();
    }
    if (service == "localization" || service == "plant") {
      // Re-acquired under the same ID (the pose reader keeps swimmer1's only).
      const auto before = s.latestPose();
      const double got = timeUntil(
          s, [&] {
            auto p = s.latestPose();
            return p && (!before || p->header().stamp_ns() > before->header().stamp_ns());
          },
          30.0);
      EXPECT_GE(got, 0) << "swimmer1 not re-acquired\n" << s.logs();
      auto p = s.latestPose();
      ASSERT_TRUE(p.has_value());
      EXPECT_EQ(p->device_id().to_string(), "swimmer1");
    }
    // Nothing moves on its own: the coils stay at 0 A until an operator command.
    s.advance(1.0);
    const double idle = currentEnvelope(s, 1.5);
    EXPECT_LT(idle, kZeroCurrent) << service << " restarted: the coils came back without a command\n" << s.logs();
    // A new operator command: the loop resumes.
    s.waitReady(30.0);
    holdWhereItIs(s, 1.0);
    const double resumed = currentEnvelope(s, 2.0);
    EXPECT_GT(resumed, 0.3) << "no resume on a new command\n" << s.logs();
    state = "coils at 0 A until a new command (max " + std::to_string(idle) + " A), then resumed";
  }
  std::printf("[fault] %-12s %-5s restarted: %s\n", service.c_str(), phase.c_str(), state.c_str());
}

}  // namespace

constexpr double kShippedWatchdog = 0.08;  // deploy/config/drive.yaml: 4 setpoint periods (issue 12's <= 100 ms)

TEST(FaultMatrix, PlannerKilledDuringHover) { killAndRestart("planner", "hover", kShippedWatchdog); }
TEST(FaultMatrix, DriveKilledDuringHover) { killAndRestart("drive", "hover", kShippedWatchdog); }

// Every service x {hover, path} at the shipped watchdog, and the planner at the earlier 0.5 s for comparison.
TEST(FaultMatrix, DISABLED_AllServices) {
  for (const char* service : {"planner", "drive", "localization", "plant"})
    for (const char* phase : {"hover", "path"}) killAndRestart(service, phase, kShippedWatchdog);
  killAndRestart("planner", "hover", 0.5);
}

// Issue 12's hot-standby field planner: two planners steer the same closed-loop hover side by side; exclusive
// ownership on rotamag/field/setpoint makes the drive follow the longer-running one (rotamag/dds/topic_ownership.h,
// services/field_planner/lib/rotamag/planner/planner_seniority.h).
//   1. SIGKILL the primary: the standby's setpoints take over before the drive's watchdog (80 ms) acts - the
//      field's magnitude never dips (a watchdog ramp would take it to 0 in 14 ms, and the soft start 0.4 s to
//      come back) and the hover's excursion grows by less than 50 um;
//   2. restart the primary: it rejoins as the junior - it starts idle, and its first (disable) setpoint and any
//      later one never take the field from the standby;
//   3. a new operator command, then SIGKILL the standby: the restarted primary, steering beside it since that
//      command, takes over in the same way.
// Paced (the wall clock): the takeover is the middleware's deadline on the setpoint stream, which a lock-step
// reader does not request.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "support/bench_stack.h"

using namespace rotamag;
using namespace rotamag::testing;

namespace {

struct Window {
  double max_deviation = 0;   // [m] largest distance of the ground truth from `centre`
  double min_magnitude = 1e9; // [T] smallest |B| the drive reported synthesising (DriveStatus.magnitude, 50 Hz)
  bool watchdog = false;      // the drive reported its watchdog mode
};

// Watches `seconds` of the hover every 10 ms: ground truth against `centre`, the drive's |B| and mode.
Window watch(BenchStack& s, const Vec3& centre, double seconds) {
  Window w;
  const int n = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < n; ++i) {
    s.advance(0.01);
    if (auto d = s.latestDrive()) {
      if (d->mode() == msg::DRIVE_WATCHDOG) w.watchdog = true;
      w.min_magnitude = std::min(w.min_magnitude, d->magnitude());
    }
    w.max_deviation = std::max(w.max_deviation, (positionNow(s) - centre).norm());
  }
  return w;
}

void print(const char* phase, const Window& w) {
  std::printf("[standby] %-28s max deviation %.1f um, min |B| %.2f mT, %s\n", phase, w.max_deviation * 1e6,
              w.min_magnitude * 1e3, w.watchdog ? "drive watchdog acted" : "no watchdog");
}

// The window shows a seamless hand-over: the field never dipped, and the hover's excursion grew by < 50 um over
// the same stack's excursion with both planners alive (the paced loop's own excursion on a loaded machine).
void expectSeamless(const Window& w, const Window& before, BenchStack& s) {
  EXPECT_FALSE(w.watchdog) << "the drive's watchdog acted: no planner's setpoint in time\n" << s.logs();
  EXPECT_GT(w.min_magnitude, 0.95 * before.min_magnitude) << "the field dipped\n" << s.logs();
  EXPECT_LT(w.max_deviation, before.max_deviation + 50e-6) << s.logs();
}

}  // namespace

TEST(HotStandby, StandbyTakesOverAndARestartedPrimaryRejoinsAsJunior) {
  StackOptions o{"hot_standby"};
  o.sim_clock = false;
  o.start_localization = true;
  o.standby_planner = true;
  BenchStack s(o);
  s.waitReady(30.0);
  holdWhereItIs(s, 3);
  s.advance(3);  // the closed loop settles
  const Vec3 centre = positionNow(s);
  const Window before = watch(s, centre, 2.0);
  print("both planners", before);
  ASSERT_GT(before.min_magnitude, 0.003) << "field not running before the kill\n" << s.logs();
  ASSERT_FALSE(before.watchdog) << s.logs();

  // 1. The primary dies: the standby steers on.
  s.planner()->kill9();
  const Window takeover = watch(s, centre, 3.0);
  print("primary killed", takeover);
  expectSeamless(takeover, before, s);

  // 2. The primary comes back: junior, idle (its start-up disable setpoint is not heard); the standby keeps the
  //    field.
  s.restart("planner");
  const Window rejoined = watch(s, centre, 4.0);
  print("primary restarted (junior)", rejoined);
  expectSeamless(rejoined, before, s);

  // 3. An operator command reaches both; then the standby dies and the restarted primary takes over.
  sendPathAccepted(s, {{centre, 0.0}});
  s.advance(3);  // the new goal settles
  const Window again = watch(s, centre, 2.0);
  print("both planners again", again);
  s.standbyPlanner()->kill9();
  const Window second = watch(s, centre, 3.0);
  print("standby killed", second);
  expectSeamless(second, again, s);
}

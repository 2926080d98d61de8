// Issue 11: the planner library's answers to operator commands (the acknowledgements the planner's main
// publishes), and the velocity command's lease that stops the motion when teleop dies. DDS-free, injected time.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/device_file.h"
#include "rotamag/device/device_types.h"
#include "rotamag/planner/field_planner.h"
#include "rotamag/planner/magnet_planner.h"
#include "rotamag/planner/magnet_planner_config.h"

using namespace rotamag;

namespace {

constexpr int64_t kMs = 1000000;

struct Sink : PlannerSink {
  std::vector<PlannerSetpoint> setpoints;
  std::vector<PlannerMode> modes;
  std::vector<std::string> counts, errors, infos;
  void setpoint(const PlannerSetpoint& sp) override { setpoints.push_back(sp); }
  void status(const PlannerStatusReport& st) override { modes.push_back(st.mode); }
  void count(const char* c) override { counts.emplace_back(c); }
  void error(const std::string& m) override { errors.push_back(m); }
  void info(const std::string& m) override { infos.push_back(m); }
  int counted(const std::string& c) const {
    int n = 0;
    for (const auto& x : counts) n += x == c;
    return n;
  }
};

PlannerConfig shipped() { return loadPlannerConfig(configPath("planner.yaml")); }

}  // namespace

TEST(PlannerAnswers, VelocityAboveMaxSpeedIsRejectedWithTheLimit) {
  const PlannerConfig cfg = shipped();
  FieldPlanner p(cfg, 0);
  Sink sink;
  // The example: 80 mm/s against the shipped max_speed of 2 mm/s.
  const CommandResult r = p.velocityCommand(cfg.active_device, Vec3(80e-3, 0, 0), sink);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("max_speed"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("80"), std::string::npos) << r.reason;
  for (int k = 1; k <= 10; ++k) p.step(k * 20 * kMs, sink);
  EXPECT_TRUE(sink.setpoints.empty());  // rejected: nothing commanded
  const CommandResult ok = p.velocityCommand(cfg.active_device, Vec3(1e-3, 0, 0), sink);
  EXPECT_TRUE(ok.accepted);
  EXPECT_TRUE(ok.reason.empty());
}

TEST(PlannerAnswers, EachRejectionNamesItsCause) {
  const PlannerConfig cfg = shipped();
  FieldPlanner p(cfg, 0);
  Sink sink;
  EXPECT_NE(p.velocityCommand("nobody", Vec3::Zero(), sink).reason.find("unknown device 'nobody'"), std::string::npos);
  EXPECT_NE(p.velocityCommand(cfg.active_device, Vec3(NAN, 0, 0), sink).reason.find("not finite"), std::string::npos);
  EXPECT_NE(p.velocityCommand(cfg.active_device, Vec3::Zero(), sink, {-1, 0}).reason.find("timeout"),
            std::string::npos);
  const std::vector<GoalWaypoint> goal{{Vec3(1e-3, 0, 0), 0}};
  EXPECT_NE(p.goal(cfg.active_device, goal, 3e-5, true, 0, sink).reason.find("no localized pose"), std::string::npos);
  p.pose(cfg.active_device, Vec3::Zero(), 0, 0, sink);
  const CommandResult stale = p.goal(cfg.active_device, goal, 3e-5, true, 2000 * kMs, sink);
  EXPECT_NE(stale.reason.find("too old"), std::string::npos) << stale.reason;
  EXPECT_TRUE(p.goal(cfg.active_device, goal, 3e-5, true, 100 * kMs, sink).accepted);
  EXPECT_TRUE(p.goal(cfg.active_device, {}, 0, true, 100 * kMs, sink).accepted);  // a cancel
  EXPECT_EQ(sink.counted("rejected_commands"), 5);
}

// The lease: renewed every 60 ms (teleop at ~17 Hz) the motion goes on; the renewals stop (teleop killed) and the
// planner stops it on the first tick after `timeout`, with a disabling setpoint, as on a cancel.
TEST(PlannerAnswers, VelocityLeaseStopsTheMotionWhenItRunsOut) {
  const PlannerConfig cfg = shipped();
  FieldPlanner p(cfg, 0);
  Sink sink;
  const std::string& id = cfg.active_device;
  const double timeout = 0.5;
  int64_t now = 0;
  int64_t last_command = 0;
  const Vec3 v(0.2e-3, 0, 0);
  for (int k = 0; now < 3000 * kMs; ++k) {
    now = p.nextTickNs();
    if (k % 3 == 0 && now < 2000 * kMs) {  // every 60 ms
      ASSERT_TRUE(p.velocityCommand(id, v, sink, {timeout, now}).accepted);
      last_command = now;
    }
    p.step(now, sink);
    if (now < 2000 * kMs) {
      ASSERT_TRUE(p.output(id).active) << "stopped at " << now * 1e-9 << " s";
    }
    if (!p.output(id).active) break;
  }
  ASSERT_FALSE(p.output(id).active);
  const double stopped_after = (now - last_command) * 1e-9;
  EXPECT_GT(stopped_after, timeout);
  EXPECT_LE(stopped_after, timeout + 1.0 / cfg.rate_hz + 1e-9);  // the first tick past the lease
  EXPECT_EQ(sink.counted("velocity_timeouts"), 1);
  ASSERT_FALSE(sink.setpoints.empty());
  p.step(p.nextTickNs(), sink);
  EXPECT_FALSE(sink.setpoints.back().enable);  // the drive is sent to zero
  EXPECT_TRUE(sink.errors.empty());            // an expected end of a teleop stream, not an error
}

TEST(PlannerAnswers, CommandWithoutLeaseHoldsAndANewCommandRenewsOrClearsTheLease) {
  const PlannerConfig cfg = shipped();
  FieldPlanner p(cfg, 0);
  Sink sink;
  const std::string& id = cfg.active_device;
  ASSERT_TRUE(p.velocityCommand(id, Vec3(0.1e-3, 0, 0), sink).accepted);  // timeout 0: until the next command
  while (p.nextTickNs() < 20000 * kMs) p.step(p.nextTickNs(), sink);
  EXPECT_TRUE(p.output(id).active);
  ASSERT_TRUE(p.velocityCommand(id, Vec3(0.1e-3, 0, 0), sink, {0.5, p.nextTickNs()}).accepted);
  ASSERT_TRUE(p.velocityCommand(id, Vec3(0.1e-3, 0, 0), sink, {0, p.nextTickNs()}).accepted);  // lease cleared
  while (p.nextTickNs() < 25000 * kMs) p.step(p.nextTickNs(), sink);
  EXPECT_TRUE(p.output(id).active);
  EXPECT_EQ(sink.counted("velocity_timeouts"), 0);
}

TEST(PlannerAnswers, MagnetTaskRejectionCarriesTheReason) {
  MagnetPlannerConfig c;
  const DeviceDescription d = loadDeviceFile(configPath("devices/rolling_sphere.yaml"));
  c.device = std::shared_ptr<const device::DeviceModel>(device::makeDeviceModel(d, DeviceEnvironment{}));
  c.active_device = d.device_id;
  c.limits.box_min = Vec3(-0.2, -0.2, 0.03);
  c.limits.box_max = Vec3(0.2, 0.2, 0.3);
  MagnetPlanner p(c, 0);
  struct : MagnetPlannerSink {
    void setpoint(const MagnetPlannerSetpoint&) override {}
    void status(const MagnetPlannerStatus&) override {}
    void count(const char*) override {}
    void error(const std::string&) override {}
  } sink;
  MagnetTask t;
  t.device_id = d.device_id;
  t.placement = MagnetPlacement::kRelative;
  t.offset = Vec3(0, 0, -0.15);
  t.direction = Vec3::UnitX();
  t.spin_rate = 0;
  const CommandResult bad = p.task(t, 0, sink);
  EXPECT_FALSE(bad.accepted);
  EXPECT_EQ(bad.reason, "spin_rate must be > 0 rad/s");
  t.spin_rate = 0.25;
  EXPECT_TRUE(p.task(t, 0, sink).accepted);
  t.device_id = "other";
  EXPECT_NE(p.task(t, 0, sink).reason.find("not the active device"), std::string::npos);
}

// An accepted cancel between two steps (the operator's, from the DDS callback) is on the next status: the
// operator's `rotamag status` must not keep showing the old mode after "accepted".
TEST(PlannerAnswers, CancelBetweenStepsIsReportedOnTheNextStatus) {
  const PlannerConfig cfg = shipped();
  FieldPlanner p(cfg, 0);
  Sink sink;
  const std::string& id = cfg.active_device;
  ASSERT_TRUE(p.velocityCommand(id, Vec3(0.1e-3, 0, 0), sink).accepted);
  for (int k = 0; k < 5; ++k) p.step(p.nextTickNs(), sink);
  ASSERT_FALSE(sink.modes.empty());
  EXPECT_EQ(sink.modes.back(), PlannerMode::kVelocity);
  ASSERT_TRUE(p.goal(id, {}, 0, true, p.nextTickNs(), sink).accepted);  // cancel
  const std::size_t before = sink.modes.size();
  p.step(p.nextTickNs(), sink);
  ASSERT_EQ(sink.modes.size(), before + 1);
  EXPECT_EQ(sink.modes.back(), PlannerMode::kStopped);
  p.step(p.nextTickNs(), sink);
  EXPECT_EQ(sink.modes.size(), before + 1);  // inactive: no status at the rate
}

// FieldPlanner (the planner's logic without DDS, issue 8): modes, input validation, goal acceptance, the
// localization timeout, arrival, stops and the tick / pose-step schedule, on injected time. The closed loop is
// closed here on the planner's own model (eq 54 integrated), which is all these checks need.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/control/velocity_control.h"
#include "rotamag/planner/field_planner.h"
#include "edited_planner_yaml.h"

using namespace rotamag;

namespace {

constexpr int64_t kMs = 1000000;

struct RecordingSink : PlannerSink {
  struct Setpoint {
    std::string device;
    PlannerSetpoint sp;
  };
  struct Status {
    std::string device;
    PlannerMode mode;
    PlannerOutput out;
  };
  std::vector<Setpoint> setpoints;
  std::vector<Status> statuses;
  std::vector<std::string> counts, errors;

  void setpoint(const PlannerSetpoint& sp) override { setpoints.push_back({*sp.device_id, sp}); }
  void status(const PlannerStatusReport& st) override { statuses.push_back({*st.device_id, st.mode, *st.output}); }
  void count(const char* c) override { counts.emplace_back(c); }
  void error(const std::string& m) override { errors.push_back(m); }
  int counted(const std::string& c) const {
    int n = 0;
    for (const auto& x : counts) n += x == c;
    return n;
  }
  void clear() {
    setpoints.clear();
    statuses.clear();
    counts.clear();
    errors.clear();
  }
};

// The shipped planner.yaml (swimmer1 active) plus a second device "b" with the same calibration.
PlannerConfig twoDevices() {
  PlannerConfig c = loadPlannerConfig(configPath("planner.yaml"));
  DeviceCalibration b = c.devices.front();
  b.device_id = "b";
  c.devices.push_back(b);
  return c;
}

// Steps the planner at its own ticks for `duration_s`, integrating the active device's position with the
// planner's model velocity and feeding it back as a pose after every step.
struct ModelLoop {
  FieldPlanner& planner;
  RecordingSink& sink;
  int64_t now = 0;
  Vec3 position = Vec3::Zero();
  bool feed_poses = true;

  void run(double duration_s) {
    const int64_t end = now + static_cast<int64_t>(duration_s * 1e9);
    const std::string& id = planner.activeDevice();
    while (now < end) {
      const int64_t next = planner.nextTickNs();
      const double dt = (next - now) * 1e-9;
      const PlannerOutput& o = planner.output(id);
      if (o.active) position += o.model_velocity * dt;
      now = next;
      if (feed_poses) planner.pose(id, position, now, now, sink);
      planner.step(now, sink);
    }
  }
};

}  // namespace

TEST(FieldPlanner, VelocityModeSendsSetpointsEveryTickForTheActiveDeviceOnly) {
  const PlannerConfig cfg = twoDevices();
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  EXPECT_TRUE(p.velocityCommand("b", Vec3(0.1e-3, 0, 0), sink));
  EXPECT_TRUE(p.velocityCommand(cfg.active_device, Vec3(0, 0.1e-3, 0), sink));
  for (int k = 1; k <= 50; ++k) p.step(k * 20 * kMs, sink);
  // 50 ticks at 50 Hz: one setpoint per tick, all for the active device, enabled, at its field magnitude.
  ASSERT_EQ(sink.setpoints.size(), 50u);
  for (const auto& s : sink.setpoints) {
    EXPECT_EQ(s.device, cfg.active_device);
    EXPECT_TRUE(s.sp.enable);
    EXPECT_DOUBLE_EQ(s.sp.magnitude, cfg.devices.front().field_magnitude);
    EXPECT_EQ(s.sp.source_frame_stamp_ns, 0);  // velocity mode: no camera frame behind it
  }
  // Status for both devices, velocity mode; "b" is planned (its status) but never sent to the drive.
  int a = 0, b = 0;
  for (const auto& st : sink.statuses) {
    EXPECT_EQ(st.mode, PlannerMode::kVelocity);
    (st.device == "b" ? b : a)++;
  }
  EXPECT_EQ(a, 50);
  EXPECT_EQ(b, 50);
  // The last setpoint is the eq 54 solution for the acceleration-capped request (1 s at 1e-4 m/s^2 reaches
  // 0.1 mm/s): the model velocity of (axis, Omega) is the request.
  const auto& last = p.output(cfg.active_device);
  const DeviceCalibration& cal = cfg.devices.front();
  EXPECT_LT((helicalVelocity(last.axis, last.omega, cal.gravity_direction, cal.weight, cal.mobility) -
             Vec3(0, 0.1e-3, 0)).norm(), 1e-9);
}

TEST(FieldPlanner, BadInputIsRejectedAndChangesNothing) {
  const PlannerConfig cfg = twoDevices();
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  EXPECT_FALSE(p.velocityCommand("nobody", Vec3(0.1e-3, 0, 0), sink));
  EXPECT_FALSE(p.velocityCommand(cfg.active_device, Vec3(NAN, 0, 0), sink));
  EXPECT_FALSE(p.velocityCommand(cfg.active_device, Vec3(1.0, 0, 0), sink));  // above max_speed
  EXPECT_FALSE(p.goal("nobody", {{Vec3(1e-3, 0, 0), 0}}, 3e-5, true, 0, sink));
  EXPECT_FALSE(p.pose(cfg.active_device, Vec3(INFINITY, 0, 0), 0, 0, sink));
  EXPECT_EQ(sink.counted("rejected_commands"), 4);
  EXPECT_EQ(sink.counted("rejected_poses"), 1);
  EXPECT_EQ(sink.errors.size(), 4u);
  for (int k = 1; k <= 10; ++k) p.step(k * 20 * kMs, sink);
  EXPECT_TRUE(sink.setpoints.empty());  // nothing was commanded
  EXPECT_FALSE(p.output(cfg.active_device).active);
}

TEST(FieldPlanner, GoalNeedsAFreshPose) {
  const PlannerConfig cfg = twoDevices();
  const std::string& id = cfg.active_device;
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  const std::vector<GoalWaypoint> goal{{Vec3(0.5e-3, 0, 0), 0}};
  EXPECT_FALSE(p.goal(id, goal, 3e-5, true, 0, sink));  // no pose ever
  p.pose(id, Vec3::Zero(), 0, 0, sink);
  const int64_t stale = static_cast<int64_t>((cfg.localization_timeout + 0.01) * 1e9);
  EXPECT_FALSE(p.goal(id, goal, 3e-5, true, stale, sink));  // pose too old
  EXPECT_TRUE(p.goal(id, goal, 3e-5, true, 10 * kMs, sink));
  EXPECT_TRUE(p.positionMode(id));
  // A pose for the active device in position mode asks for a step at once; for another device it does not.
  EXPECT_TRUE(p.pose(id, Vec3::Zero(), 15 * kMs, 15 * kMs, sink));
  EXPECT_FALSE(p.pose("b", Vec3::Zero(), 15 * kMs, 15 * kMs, sink));
  // A pose step (before the next tick) serves the active device only, with the frame stamp carried along.
  sink.clear();
  p.step(16 * kMs, sink);
  ASSERT_EQ(sink.setpoints.size(), 1u);
  EXPECT_EQ(sink.setpoints[0].sp.source_frame_stamp_ns, 15 * kMs);
  for (const auto& st : sink.statuses) EXPECT_EQ(st.device, id);
  // An operator velocity overrides the path.
  EXPECT_TRUE(p.velocityCommand(id, Vec3(0, 0, 0.1e-3), sink));
  EXPECT_FALSE(p.positionMode(id));
}

// limits.workspace_min/_max (planner.yaml: the vial): a goal beyond the box is rejected, not flown at full speed (the
// storm test's finding: a waypoint at 1e30 m was accepted). Inside it, and on its faces, goals stand.
TEST(FieldPlanner, GoalOutsideTheWorkspaceIsRejectedAndChangesNothing) {
  const PlannerConfig cfg = twoDevices();
  ASSERT_TRUE(cfg.workspace_min.allFinite() && cfg.workspace_max.allFinite());
  EXPECT_EQ(cfg.workspace_max, Vec3(0.0125, 0.0125, 0.025));
  EXPECT_EQ(cfg.workspace_min, Vec3(-0.0125, -0.0125, -0.025));
  const std::string& id = cfg.active_device;
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  p.pose(id, Vec3::Zero(), 0, 0, sink);
  const CommandResult far = p.goal(id, {{Vec3(0.5e-3, 0, 0), 0}, {Vec3(1e30, 0, 0), 0}}, 3e-5, true, kMs, sink);
  EXPECT_FALSE(far);
  EXPECT_NE(far.reason.find("waypoint 1"), std::string::npos) << far.reason;
  EXPECT_NE(far.reason.find("workspace"), std::string::npos) << far.reason;
  EXPECT_FALSE(p.goal(id, {{Vec3(0, 0, -0.0251), 0}}, 3e-5, true, kMs, sink));  // just below the floor of the box
  EXPECT_EQ(sink.counted("rejected_commands"), 2);
  EXPECT_FALSE(p.positionMode(id));
  EXPECT_TRUE(p.goal(id, {{Vec3(0.0125, -0.0125, 0.025), 0}}, 3e-5, true, kMs, sink));  // a corner: inside
  EXPECT_TRUE(p.positionMode(id));
}

TEST(PlannerConfig, WorkspaceBoxIsReadAndCheckedFromTheFile) {
  const std::string dir = ::testing::TempDir() + "/planner_workspace";
  auto load = [&](const std::string& from, const std::string& to) {
    return rotamag::testing::loadEditedPlannerYaml(dir, from, to);
  };
  const std::string max_line = "workspace_max: [0.0125, 0.0125, 0.025]";
  EXPECT_EQ(load(max_line, "workspace_max: [0.02, 0.0125, 0.025]").workspace_max.x(), 0.02);
  EXPECT_THROW(load(max_line, "workspace_max: [-0.02, 0.0125, 0.025]"), ConfigError);  // not above the minimum
  EXPECT_THROW(load(max_line, "workspace_max: [0.02, 0.0125]"), ConfigError);
  EXPECT_THROW(load(max_line, ""), ConfigError);  // the minimum alone
  std::filesystem::remove_all(dir);
}

TEST(FieldPlanner, LocalizationLossStopsAndDisablesOnce) {
  const PlannerConfig cfg = twoDevices();
  const std::string& id = cfg.active_device;
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  ModelLoop loop{p, sink};
  p.pose(id, Vec3::Zero(), 0, 0, sink);
  ASSERT_TRUE(p.goal(id, {{Vec3(1e-3, 0, 0), 0}}, 3e-5, true, 0, sink));
  loop.run(1.0);
  ASSERT_TRUE(p.positionMode(id));
  loop.feed_poses = false;  // the cameras go dark
  sink.clear();
  loop.run(2.0);
  EXPECT_FALSE(p.positionMode(id));
  EXPECT_FALSE(p.output(id).active);
  EXPECT_EQ(sink.counted("localization_lost"), 1);
  ASSERT_FALSE(sink.errors.empty());
  // Enabled setpoints until the timeout, then exactly one disable, then nothing.
  int disables = 0;
  int64_t last_enabled = 0;
  for (size_t i = 0; i < sink.setpoints.size(); ++i) {
    if (sink.setpoints[i].sp.enable) {
      EXPECT_EQ(disables, 0);
      last_enabled = static_cast<int64_t>(i);
    } else {
      ++disables;
      EXPECT_DOUBLE_EQ(sink.setpoints[i].sp.magnitude, 0.0);
    }
  }
  EXPECT_EQ(disables, 1);
  // The timeout acted within one tick of localization_timeout (0.5 s) after the last pose.
  const double ticks_enabled = last_enabled + 1;
  EXPECT_NEAR(ticks_enabled / cfg.rate_hz, cfg.localization_timeout, 1.5 / cfg.rate_hz);
  // Nothing resumes by itself when poses return: a new command is needed.
  loop.feed_poses = true;
  sink.clear();
  loop.run(1.0);
  EXPECT_TRUE(sink.setpoints.empty());
}

TEST(FieldPlanner, ArrivalWithoutHoldStopsTheField) {
  const PlannerConfig cfg = twoDevices();
  const std::string& id = cfg.active_device;
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  ModelLoop loop{p, sink};
  p.pose(id, Vec3::Zero(), 0, 0, sink);
  const Vec3 target(0.4e-3, -0.2e-3, 0.1e-3);
  ASSERT_TRUE(p.goal(id, {{target, 0.2e-3}}, 3e-5, false, 0, sink));
  loop.run(30.0);
  EXPECT_EQ(sink.counted("goals_reached"), 1);
  EXPECT_FALSE(p.output(id).active);
  EXPECT_LT((loop.position - target).norm(), 3e-5 + 5e-6);
  ASSERT_FALSE(sink.setpoints.empty());
  EXPECT_FALSE(sink.setpoints.back().sp.enable);
  // The last status says stopped.
  ASSERT_FALSE(sink.statuses.empty());
  EXPECT_EQ(sink.statuses.back().mode, PlannerMode::kStopped);
}

TEST(FieldPlanner, HeldGoalKeepsCommandingAndStopAllEndsIt) {
  const PlannerConfig cfg = twoDevices();
  const std::string& id = cfg.active_device;
  FieldPlanner p(cfg, 0);
  RecordingSink sink;
  ModelLoop loop{p, sink};
  p.pose(id, Vec3::Zero(), 0, 0, sink);
  const Vec3 target(0.3e-3, 0, 0);
  ASSERT_TRUE(p.goal(id, {{target, 0.2e-3}}, 3e-5, true, 0, sink));
  loop.run(20.0);
  EXPECT_TRUE(p.output(id).active);
  EXPECT_LT((loop.position - target).norm(), 3e-5);
  EXPECT_TRUE(sink.setpoints.back().sp.enable);
  sink.clear();
  p.stopAll(sink);
  loop.run(1.0);
  EXPECT_EQ(sink.counted("stops"), 1);
  ASSERT_EQ(sink.setpoints.size(), 1u);  // one disable, then silence
  EXPECT_FALSE(sink.setpoints[0].sp.enable);
  // Cancelling an empty goal list likewise stops a velocity command.
  ASSERT_TRUE(p.velocityCommand(id, Vec3(0.1e-3, 0, 0), sink));
  loop.run(0.2);
  sink.clear();
  EXPECT_TRUE(p.goal(id, {}, 0, true, loop.now, sink));
  loop.run(0.5);
  EXPECT_EQ(sink.counted("goals_cancelled"), 1);
  ASSERT_EQ(sink.setpoints.size(), 1u);
  EXPECT_FALSE(sink.setpoints[0].sp.enable);
}

TEST(FieldPlanner, TicksKeepTheirPeriodAndNeverBunchUp) {
  const PlannerConfig cfg = twoDevices();
  FieldPlanner p(cfg, 1000 * kMs);
  RecordingSink sink;
  EXPECT_EQ(p.nextTickNs(), 1020 * kMs);
  p.step(1020 * kMs, sink);
  EXPECT_EQ(p.nextTickNs(), 1040 * kMs);
  p.step(1030 * kMs, sink);  // a pose step: the tick schedule is unchanged
  EXPECT_EQ(p.nextTickNs(), 1040 * kMs);
  p.step(1500 * kMs, sink);  // a stall: the next tick is a quarter period on, not a burst of missed ones
  EXPECT_EQ(p.nextTickNs(), 1505 * kMs);
}

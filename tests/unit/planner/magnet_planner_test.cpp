// MagnetPlanner (the field planner of the magnet rig, seed ch.4-5) on injected time: task validation, relative
// placement with eq 5 re-solved from the magnet's measured position, the eq 20 cap on a constant spin, the
// device type's inverse giving the field axis from a path, the path's end, localization loss, and the ch.5 gain
// search against a device that steps out above a known rate.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/device_file.h"
#include "rotamag/device/device_types.h"
#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/field_rotation.h"
#include "rotamag/planner/lateral_gain_search.h"
#include "rotamag/planner/magnet_planner.h"
#include "rotamag/planner/magnet_planner_config.h"

using namespace rotamag;

namespace {

constexpr int64_t kMs = 1000000;

struct Sink : MagnetPlannerSink {
  std::vector<MagnetPlannerSetpoint> setpoints;
  std::vector<MagnetPlannerStatus> statuses;
  std::vector<std::string> errors, counts;
  void setpoint(const MagnetPlannerSetpoint& sp) override { setpoints.push_back(sp); }
  void status(const MagnetPlannerStatus& st) override { statuses.push_back(st); }
  void count(const char* c) override { counts.emplace_back(c); }
  void error(const std::string& m) override { errors.push_back(m); }
};

MagnetPlannerConfig sphereConfig() {
  MagnetPlannerConfig c;
  const DeviceDescription d = loadDeviceFile(configPath("devices/rolling_sphere.yaml"));
  c.device = std::shared_ptr<const device::DeviceModel>(device::makeDeviceModel(d, DeviceEnvironment{}));
  c.active_device = d.device_id;
  c.limits.box_min = Vec3(-0.2, -0.2, 0.03);
  c.limits.box_max = Vec3(0.2, 0.2, 0.3);
  return c;
}

MagnetTask rollX(double rate = 0.25) {
  MagnetTask t;
  t.device_id = "sphere1";
  t.placement = MagnetPlacement::kRelative;
  t.offset = Vec3(0, 0, -0.15);  // the magnet 15 cm above (radial position)
  t.direction = Vec3::UnitX();
  t.spin_rate = rate;
  return t;
}

TEST(MagnetPlanner, RejectsBadTasksAndChangesNothing) {
  Sink s;
  MagnetPlanner p(sphereConfig(), 0);
  auto bad = [&](MagnetTask t) {
    const std::size_t errors = s.errors.size();
    EXPECT_FALSE(p.task(t, 0, s));
    EXPECT_EQ(s.errors.size(), errors + 1);
  };
  MagnetTask t = rollX();
  t.device_id = "other";
  bad(t);
  t = rollX(0);
  bad(t);
  t = rollX();
  t.direction = Vec3::Zero();
  bad(t);
  t = rollX();
  t.offset = Vec3::Zero();
  bad(t);
  t = rollX();
  t.placement = MagnetPlacement::kTrajectory;
  t.trajectory = {{Vec3(0, 0, 0.15), 0}, {Vec3(0, 0, 0.01), 1e-3}};  // below the box
  bad(t);
  t = rollX();
  t.placement = static_cast<MagnetPlacement>(7);
  bad(t);
  t = rollX();
  t.path = {Vec3::Zero()};
  bad(t);
  EXPECT_FALSE(p.active());
  p.step(0, s);
  EXPECT_TRUE(s.setpoints.empty());
}

TEST(MagnetPlanner, RelativePlacementSolvesEq5AtTheMeasuredMagnet) {
  Sink s;
  MagnetPlanner p(sphereConfig(), 0);
  ASSERT_TRUE(p.task(rollX(), 0, s));
  const Vec3 device(0.01, 0.002, 6.35e-3);
  p.pose("sphere1", device, 1, 0);
  p.step(0, s);
  ASSERT_EQ(s.setpoints.size(), 1u);
  const MagnetPlannerSetpoint sp = s.setpoints.back();
  EXPECT_TRUE(sp.enable);
  EXPECT_LT((sp.magnet_position - (device + Vec3(0, 0, 0.15))).norm(), 1e-12);
  // Rolling toward +x about n x v = +y (the sphere's inverse); radial position: the magnet spins about -y.
  const Vec3 w_h = Vec3::UnitY();
  EXPECT_LT((magnet::fieldAxisFromActuatorAxis(sp.rotation_axis, device - sp.magnet_position) - w_h).norm(), 1e-9);
  EXPECT_LT((sp.rotation_axis + Vec3::UnitY()).norm(), 1e-9);
  // The magnet is elsewhere (still moving): eq 5 is solved where it is, and the status reports the error there.
  const Vec3 magnet_now = device + Vec3(0.03, -0.01, 0.14);
  p.magnetState(magnet_now, 10 * kMs);
  p.pose("sphere1", device, 2, 10 * kMs);
  p.step(20 * kMs, s);
  const MagnetPlannerSetpoint sp2 = s.setpoints.back();
  EXPECT_LT((magnet::fieldAxisFromActuatorAxis(sp2.rotation_axis, device - magnet_now) - w_h).norm(), 1e-9);
  EXPECT_LT(s.statuses.back().field_axis_error, 1e-9);
  EXPECT_GT(std::abs(sp2.rotation_axis.x()), 1e-3);  // not the radial answer any more
}

TEST(MagnetPlanner, ConstantSpinIsCappedBySyncLimitUnlessAllowed) {
  Sink s;
  const MagnetPlannerConfig cfg = sphereConfig();
  MagnetPlanner p(cfg, 0);
  ASSERT_TRUE(p.task(rollX(50.0), 0, s));
  const Vec3 device(0, 0, 6.35e-3);
  p.pose("sphere1", device, 1, 0);
  p.step(0, s);
  const MagnetPlannerSetpoint sp = s.setpoints.back();
  const double limit = magnet::maxSyncActuatorSpeed(0.296, p.rotationalDrag(), cfg.actuator_moment, sp.rotation_axis,
                                                    device - sp.magnet_position);
  EXPECT_NEAR(sp.angular_velocity, cfg.sync_margin * limit, 1e-9);
  EXPECT_TRUE(s.statuses.back().spin_limited);
  // The drag is the rolling sphere's c_roll (14 pi eta r^3 with unit factors), from its step-out rate.
  EXPECT_NEAR(p.rotationalDrag(), 14 * kPi * 2.5 * std::pow(6.35e-3, 3), 1e-9);
  MagnetTask t = rollX(50.0);
  t.allow_step_out = true;
  ASSERT_TRUE(p.task(t, 0, s));
  p.step(20 * kMs, s);
  EXPECT_NEAR(s.setpoints.back().angular_velocity, 50.0, 1e-12);
}

TEST(MagnetPlanner, PathGivesTheFieldAxisAndItsEndEndsTheTask) {
  Sink s;
  MagnetPlanner p(sphereConfig(), 0);
  MagnetTask t = rollX();
  t.direction = Vec3::Zero();
  const double h = 0.006;  // the path at the sphere centre's height
  t.path = {Vec3(0, 0, h), Vec3(0.05, 0, h), Vec3(0.05, 0.05, h)};  // a bend: +x, then +y
  ASSERT_TRUE(p.task(t, 0, s));
  p.pose("sphere1", Vec3(0.02, 0.0, h), 1, 0);
  p.step(0, s);
  EXPECT_LT((s.statuses.back().field_axis - Vec3::UnitY()).norm(), 1e-12);  // z x (+x)
  // 1 mm off the path: aim 50 mm (path_lookahead) ahead on it, so the rolling axis turns by atan(0.02).
  p.pose("sphere1", Vec3(0.02, 0.001, h), 2, 10 * kMs);
  p.step(20 * kMs, s);
  EXPECT_LT((s.statuses.back().field_axis - Vec3::UnitZ().cross(Vec3(0.05, -0.001, 0)).normalized()).norm(), 1e-12);
  p.pose("sphere1", Vec3(0.05, 0.03, h), 3, 30 * kMs);
  p.step(40 * kMs, s);
  EXPECT_LT((s.statuses.back().field_axis + Vec3::UnitX()).norm(), 1e-12);  // z x (+y): perpendicular to the bend
  p.pose("sphere1", Vec3(0.05, 0.0515, h), 4, 50 * kMs);
  p.step(60 * kMs, s);
  EXPECT_FALSE(p.active());
  EXPECT_FALSE(s.setpoints.back().enable);  // the drive retracts
}

TEST(MagnetPlanner, LocalizationLossStopsAndRetracts) {
  Sink s;
  MagnetPlanner p(sphereConfig(), 0);
  ASSERT_TRUE(p.task(rollX(), 0, s));
  p.pose("sphere1", Vec3(0, 0, 0.006), 1, 0);
  p.step(0, s);
  EXPECT_TRUE(s.setpoints.back().enable);
  p.step(600 * kMs, s);  // > localization_timeout 0.5 s without a pose
  EXPECT_FALSE(p.active());
  EXPECT_FALSE(s.setpoints.back().enable);
  ASSERT_FALSE(s.errors.empty());
  EXPECT_NE(s.errors.back().find("localization lost"), std::string::npos);
  const std::size_t n = s.setpoints.size();
  p.step(620 * kMs, s);
  EXPECT_EQ(s.setpoints.size(), n);  // the disable is sent once; the drive's watchdog does the rest
}

// A device that is synchronous below a rate it does not tell (the law's K̂ < K, ch.5 eq 2) and slips to a fifth
// of its speed above: the search must settle under that rate and keep probing it.
TEST(LateralGainSearch, SettlesBelowTheStepOutRate) {
  LateralSearchConfig c;
  c.initial_rate = 0.5;
  LateralGainSearch s(c, 10.0);
  const double step_out = 2.0, per_rad = 6.35e-3;
  double rate = s.rate();
  std::vector<double> history;  // rate over the window (the speed the device shows lags by the window)
  double max_after = 0, min_after = 1e9;
  const double dt = 0.02;
  for (int k = 0; k < 30000; ++k) {
    history.push_back(rate);
    const std::size_t w = static_cast<std::size_t>(c.window / dt);
    const double judged = history.size() > w ? history[history.size() - 1 - w] : history.front();
    const double expected = rate * per_rad;
    const double measured = (judged <= step_out ? judged : 0.2 * judged) * per_rad;
    rate = s.update(dt, measured, expected);
    if (k * dt > 300) {
      max_after = std::max(max_after, rate);
      min_after = std::min(min_after, rate);
    }
  }
  EXPECT_GT(s.stepOuts(), 2);
  EXPECT_LT(max_after, 1.15 * step_out);  // it never stays far above
  EXPECT_GT(min_after, 0.5 * step_out);   // nor far below
  EXPECT_THROW(LateralGainSearch(LateralSearchConfig{0.5, 0.03, 1.5}, 1.0), std::invalid_argument);
}

TEST(MagnetPlannerConfig, ReadsTheDeployFileAndRejectsUnknownKeys) {
  const MagnetPlannerConfig c = loadMagnetPlannerConfig(configPath("planner_magnet.yaml"));
  EXPECT_EQ(c.active_device, "sphere1");
  EXPECT_NEAR(c.actuator_moment, 12.6, 1e-12);
  EXPECT_EQ(plannerRig(configPath("planner_magnet.yaml")), "magnet");
  EXPECT_EQ(plannerRig(configPath("planner.yaml")), "coils");
  const std::string bad = ::testing::TempDir() + "planner_magnet_bad.yaml";
  {
    std::ofstream f(bad);
    f << "rig: magnet\nplant: " << configPath("plant_magnet.yaml") << "\ndevice: "
      << configPath("devices/rolling_sphere.yaml") << "\nmagnet: {moment: 12.6, colour: red}\n";
  }
  try {
    loadMagnetPlannerConfig(bad);
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos) << e.what();
  }
}

}  // namespace

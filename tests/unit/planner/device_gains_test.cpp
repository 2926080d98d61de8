// Gains from the device (issue 8): the position loop's gain from the measured axis time constant, and the
// damping that choice claims, checked by simulating the loop it was derived for.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/planner/device_gains.h"
#include "rotamag/planner/field_planner.h"
#include "rotamag/planner/planner_config.h"
#include "edited_planner_yaml.h"

using namespace rotamag;

namespace {

DeviceCalibration withAxisTimeConstant(double tau) {
  DeviceCalibration c = loadPlannerConfig(configPath("planner.yaml")).devices.front();
  if (tau > 0) c.axis_response = {1.79, 0.35, tau, 0.02, 0.01};
  return c;
}

// Peak overshoot of a unit position step for p' = v, tau v' = kp (1 - p) - v (the axis, hence the velocity,
// follows the command with the lag tau), integrated with small steps.
double stepOvershoot(double kp, double tau) {
  double p = 0, v = 0, peak = 0;
  const double dt = tau / 2000;
  for (double t = 0; t < 40 * tau + 40 / kp; t += dt) {
    v += dt * (kp * (1 - p) - v) / tau;
    p += dt * v;
    peak = std::max(peak, p);
  }
  return peak - 1;
}

}  // namespace

TEST(DeviceGains, ASlowAxisLowersTheGainToTheDampingBound) {
  const PlannerConfig cfg = loadPlannerConfig(configPath("planner.yaml"));
  const double tau = 4.5;  // the measured (2.23 rad/s) swimmer's axis at 8 mT (docs/physics.md)
  const DeviceGains g = deviceGains(withAxisTimeConstant(tau), cfg.closed_loop, cfg.limits, GainPolicy{});
  EXPECT_TRUE(g.derived);
  EXPECT_NEAR(g.kp, 1.0 / (2 * tau), 1e-3);  // zeta = 1/sqrt(2): kp = 1 / (4 zeta^2 tau)
  EXPECT_NEAR(g.ki, cfg.closed_loop.ki * std::pow(g.kp / cfg.closed_loop.kp, 2), 1e-12);
  EXPECT_DOUBLE_EQ(g.max_axis_rate, cfg.limits.max_axis_rate);  // not bounded (tried: docs/physics.md)
  // A second-order loop with zeta = 0.707 overshoots a step by exp(-pi zeta / sqrt(1 - zeta^2)) = 4.3 %.
  EXPECT_NEAR(stepOvershoot(g.kp, tau), 0.0432, 0.003);
  // The configured gain on the same axis would ring: zeta = 1 / (2 sqrt(kp tau)) = 0.24, 46 % overshoot.
  EXPECT_GT(stepOvershoot(cfg.closed_loop.kp, tau), 0.4);
  GainPolicy critical;
  critical.damping = 1.0;
  EXPECT_LT(stepOvershoot(deviceGains(withAxisTimeConstant(tau), cfg.closed_loop, cfg.limits, critical).kp, tau), 1e-3);
}

TEST(DeviceGains, AFastAxisOrNoResponseKeepsTheConfiguredCeiling) {
  const PlannerConfig cfg = loadPlannerConfig(configPath("planner.yaml"));
  for (double tau : {0.0, 0.24}) {  // no axis response; the RFT swimmer's 0.24 s (kp bound 2.1 /s)
    const DeviceGains g = deviceGains(withAxisTimeConstant(tau), cfg.closed_loop, cfg.limits, GainPolicy{});
    EXPECT_FALSE(g.derived) << tau;
    EXPECT_DOUBLE_EQ(g.kp, cfg.closed_loop.kp);
    EXPECT_DOUBLE_EQ(g.ki, cfg.closed_loop.ki);
    EXPECT_DOUBLE_EQ(g.max_axis_rate, cfg.limits.max_axis_rate);
  }
  GainPolicy fixed;
  fixed.from_device = false;
  const DeviceGains g = deviceGains(withAxisTimeConstant(4.5), cfg.closed_loop, cfg.limits, fixed);
  EXPECT_FALSE(g.derived);
  EXPECT_DOUBLE_EQ(g.kp, cfg.closed_loop.kp);
  DeviceCalibration explicit_rate = withAxisTimeConstant(4.5);
  explicit_rate.max_axis_rate = 0.5;
  EXPECT_DOUBLE_EQ(deviceGains(explicit_rate, cfg.closed_loop, cfg.limits, GainPolicy{}).max_axis_rate, 0.5);
}

TEST(DeviceGains, ThePlannerUsesThemPerDeviceAndTheConfigNamesThePolicy) {
  PlannerConfig cfg = loadPlannerConfig(configPath("planner.yaml"));
  DeviceCalibration slow = withAxisTimeConstant(4.5);
  slow.device_id = "slow";
  cfg.devices.push_back(slow);
  const FieldPlanner planner(cfg, 0);
  EXPECT_DOUBLE_EQ(planner.gains(cfg.devices.front().device_id).kp, cfg.closed_loop.kp);
  EXPECT_NEAR(planner.gains("slow").kp, 1.0 / 9.0, 1e-3);

  const std::string dir = ::testing::TempDir() + "/device_gains_cfg";
  auto load = [&](const std::string& from, const std::string& to) {
    return rotamag::testing::loadEditedPlannerYaml(dir, from, to);
  };
  EXPECT_FALSE(load("gains: device", "gains: fixed").gains.from_device);
  EXPECT_TRUE(load("gains: device", "gains: device").gains.from_device);
  EXPECT_THROW(load("gains: device", "gains: adaptive"), ConfigError);
  EXPECT_THROW(load("damping: 0.7071", "damping: -1"), ConfigError);
  std::filesystem::remove_all(dir);
}

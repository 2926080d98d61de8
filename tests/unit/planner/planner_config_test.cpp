// deploy/config/planner.yaml loading: the shipped file, and errors that name the file, line and key.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/planner/planner_config.h"

using namespace rotamag;

namespace {

const std::string kConfigDir = std::string(ROTAMAG_SOURCE_DIR) + "/deploy/config";

// A planner file in a scratch folder whose calibration points at the shipped one.
std::string writePlanner(const std::string& name, const std::string& body) {
  const auto dir = std::filesystem::temp_directory_path() / ("rotamag_planner_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << "devices:\n  - calibration: " << kConfigDir << "/calibration/swimmer1.yaml\n" << body;
  return path;
}

std::string errorOf(const std::string& path) {
  try {
    loadPlannerConfig(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PlannerConfig, ShippedFileLoads) {
  const PlannerConfig c = loadPlannerConfig(kConfigDir + "/planner.yaml");
  EXPECT_DOUBLE_EQ(c.rate_hz, 50);
  EXPECT_EQ(c.active_device, "swimmer1");
  EXPECT_DOUBLE_EQ(c.closed_loop.tolerance, 3e-5);
  EXPECT_DOUBLE_EQ(c.localization_timeout, 0.5);
  EXPECT_TRUE(c.step_on_pose);
  EXPECT_DOUBLE_EQ(c.limits.max_acceleration, 1e-4);
}

TEST(PlannerConfig, StepOnPoseCanBeSwitchedOff) {
  const PlannerConfig c = loadPlannerConfig(writePlanner("off.yaml", "closed_loop:\n  step_on_pose: false\n"));
  EXPECT_FALSE(c.step_on_pose);
}

TEST(PlannerConfig, MisspeltKeyIsAnErrorNamingLineAndKey) {
  const std::string e = errorOf(writePlanner("typo.yaml", "limits:\n  max_sped: 1.0e-3\n"));
  EXPECT_NE(e.find("typo.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("limits.max_sped: unknown key"), std::string::npos) << e;
  EXPECT_NE(errorOf(writePlanner("top.yaml", "rate: 50\n")).find("rate: unknown key"), std::string::npos);
}

TEST(PlannerConfig, BadValuesAreErrors) {
  EXPECT_NE(errorOf(writePlanner("neg.yaml", "rate_hz: -5\n")).find("rate_hz: must be > 0"), std::string::npos);
  EXPECT_NE(errorOf(writePlanner("nan.yaml", "closed_loop:\n  kp: .nan\n")).find("closed_loop.kp"), std::string::npos);
  EXPECT_NE(errorOf(writePlanner("margin.yaml", "limits:\n  step_out_margin: 1.5\n")).find("must be <= 1"),
            std::string::npos);
  EXPECT_NE(errorOf(writePlanner("bool.yaml", "closed_loop:\n  step_on_pose: maybe\n")).find("true or false"),
            std::string::npos);
}

// Pose gates (issue 8): a pose outside the workspace box, or one further from the device's last published pose
// than max_speed * dt + jump_margin, is never published, and is counted (LocalizerCounters rejected_workspace,
// rejected_jump -> health rejected_poses_workspace / rejected_poses_jump). Rendered frames of the default rig;
// truth is the rendered pose. Each gate test has a control run with the gate off, so it can fail.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "rotamag/config/coil_config.h"
#include "rotamag/vision/localization_config.h"
#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::vision::test::Scene;

namespace {

constexpr int64_t kStart = 1'000'000'000;
constexpr double kPeriod = 1.0 / 30.0;

int64_t stampOf(int k) { return kStart + static_cast<int64_t>(k * kPeriod * 1e9); }

DeviceConfig swimmer() {
  DeviceConfig d;
  d.device_id = "swimmer1";
  return d;
}

std::string writeConfig(const std::string& name, const std::string& gates) {
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/pose_gates";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "cameras_file: " << rotamag::configPath("cameras.yaml") << "\n"
                      << "devices:\n  - device_id: swimmer1\n    geometry: "
                      << rotamag::configPath("devices/swimmer.yaml") << "\n"
                      << gates;
  return path;
}

std::string loadError(const std::string& name, const std::string& gates) {
  try {
    loadLocalizationConfig(writeConfig(name, gates));
  } catch (const rotamag::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VisionPoseGates, ConfigurationIsLoadedAndBadValuesAreErrors) {
  const LocalizationConfig shipped = loadLocalizationConfig(rotamag::configPath("localization.yaml"));
  const PoseGateSettings& g = shipped.settings.gates;
  EXPECT_TRUE(g.workspace_enabled);
  EXPECT_LT(g.workspace_min.x(), g.workspace_max.x());
  EXPECT_GT(g.max_speed, 0.0);
  // The shipped workspace holds the whole common field of view (x, y within +-10 mm, z within +-7.5 mm).
  EXPECT_TRUE(g.inWorkspace(Eigen::Vector3d(10e-3, -10e-3, 7.5e-3)));
  EXPECT_TRUE(g.inWorkspace(Eigen::Vector3d(-10e-3, 10e-3, -7.5e-3)));
  EXPECT_FALSE(g.inWorkspace(Eigen::Vector3d(0, 0, 0.1)));

  const LocalizationConfig ok = loadLocalizationConfig(writeConfig(
      "ok", "pose_gates:\n  workspace_min: [-0.002, -0.003, -0.004]\n  workspace_max: [0.002, 0.003, 0.004]\n"
            "  max_speed: 0.001\n  jump_margin: 0.0001\nstereo:\n  consistency_weight: 0.1\n"));
  EXPECT_DOUBLE_EQ(ok.settings.gates.workspace_min.y(), -0.003);
  EXPECT_DOUBLE_EQ(ok.settings.gates.workspace_max.z(), 0.004);
  EXPECT_DOUBLE_EQ(ok.settings.gates.max_speed, 0.001);
  EXPECT_DOUBLE_EQ(ok.settings.gates.jump_margin, 0.0001);
  EXPECT_DOUBLE_EQ(ok.settings.estimator.consistency_weight, 0.1);

  struct Bad {
    const char* name;
    const char* yaml;
    const char* expect;  // in the message
  };
  const Bad bad[] = {
      {"inverted", "pose_gates:\n  workspace_min: [0, 0, 0.01]\n  workspace_max: [0.01, 0.01, 0.01]\n", "workspace_max"},
      {"only_min", "pose_gates:\n  workspace_min: [0, 0, 0]\n", "workspace_max"},
      {"two_numbers", "pose_gates:\n  workspace_min: [0, 0]\n  workspace_max: [1, 1, 1]\n", "workspace_min"},
      {"millimetres", "pose_gates:\n  workspace_min: [-12.5, -12.5, -25]\n  workspace_max: [12.5, 12.5, 25]\n", "metres"},
      {"zero_speed", "pose_gates:\n  max_speed: 0\n", "max_speed"},
      {"negative_margin", "pose_gates:\n  jump_margin: -1e-4\n", "jump_margin"},
      {"typo", "pose_gates:\n  max_sped: 0.001\n", "max_sped"},
      {"not_a_map", "pose_gates: 3\n", "pose_gates"},
      {"negative_consistency", "stereo:\n  consistency_weight: -1\n", "consistency_weight"},
  };
  for (const auto& b : bad) {
    const std::string msg = loadError(b.name, b.yaml);
    EXPECT_NE(msg.find(b.expect), std::string::npos) << b.name << ": '" << msg << "'";
    EXPECT_NE(msg.find(b.name), std::string::npos) << b.name << ": the message names the file: '" << msg << "'";
  }
}

namespace {

struct WorkspaceRun {
  int poses = 0, poses_inside = 0, frames_inside = 0, poses_far_outside = 0, poses_beyond_box = 0;
  uint64_t rejected = 0;
};

// The swimmer slides along +x at 2.5 mm/s from x = -1 mm to 4 mm; the workspace ends at x = 2 mm.
WorkspaceRun slideOutOfWorkspace(bool gate) {
  Scene scene;
  LocalizerSettings settings;
  settings.gates.workspace_enabled = gate;
  settings.gates.workspace_max.x() = 2e-3;
  Localizer loc(scene.rig.models(), {swimmer()}, settings, scene.rig.render);
  WorkspaceRun r;
  for (int k = 0; k < 60; ++k) {
    DevicePlacement d;
    d.position = {-1e-3 + 2.5e-3 * k * kPeriod, 0.5e-3, -0.3e-3};
    d.orientation = test::orientationAlong(Eigen::Vector3d(0.4, 1.0, 0.3), 14.0 * k * kPeriod);
    const auto& poses = loc.process(stampOf(k), scene.render({d}));
    const bool inside = d.position.x() < 2e-3 - 0.3e-3, far_outside = d.position.x() > 2e-3 + 0.3e-3;
    if (k >= 2 && inside) ++r.frames_inside;  // a pose from the third frame (confirm_hits)
    for (const auto& p : poses) {
      ++r.poses;
      if (inside) ++r.poses_inside;
      if (far_outside) ++r.poses_far_outside;
      if (p.position.x() > 2e-3) ++r.poses_beyond_box;
    }
  }
  r.rejected = loc.counters().rejected_workspace;
  return r;
}

}  // namespace

TEST(VisionPoseGates, PoseOutsideTheWorkspaceIsNotPublished) {
  const WorkspaceRun on = slideOutOfWorkspace(true);
  const WorkspaceRun off = slideOutOfWorkspace(false);
  std::printf("workspace gate: %d poses (%d of %d frames inside), %d beyond the box, %llu rejected; gate off: %d "
              "beyond the box\n", on.poses, on.poses_inside, on.frames_inside, on.poses_beyond_box,
              static_cast<unsigned long long>(on.rejected), off.poses_beyond_box);
  ASSERT_GT(on.frames_inside, 20);
  EXPECT_EQ(on.poses_inside, on.frames_inside);  // inside: every frame after confirmation
  EXPECT_EQ(on.poses_beyond_box, 0);
  EXPECT_EQ(on.poses_far_outside, 0);
  EXPECT_GT(on.rejected, 0u);
  EXPECT_GT(off.poses_beyond_box, 10);           // control: without the gate they are published
  EXPECT_EQ(off.rejected, 0u);
}

namespace {

struct JumpRun {
  int poses_before = 0, frames_before = 0;
  int first_pose_after = -1;          // frame index (after the jump) of the first pose published there
  int implausible = 0;                // consecutive published poses further apart than the gate allows
  double worst_after = 0;             // error of poses published after the jump
  uint64_t rejected = 0;
};

// Hovering at p0, then at frame 20 (a rendering glitch, a mismatched view: no device moves like this) 0.45 mm
// away: within the tracker's jump_tolerance (0.5 mm), so the measurement is accepted and, ungated, published.
JumpRun hoverThenJump(double max_speed) {
  Scene scene;
  LocalizerSettings settings;
  settings.gates.max_speed = max_speed;
  settings.gates.jump_margin = 0.2e-3;
  Localizer loc(scene.rig.models(), {swimmer()}, settings, scene.rig.render);
  JumpRun r;
  const Eigen::Vector3d p0(1e-3, -0.5e-3, 0.8e-3), jump(0.45e-3, 0, 0);
  bool have_last = false;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  int64_t last_ns = 0;
  for (int k = 0; k < 50; ++k) {
    DevicePlacement d;
    d.position = k < 20 ? p0 : Eigen::Vector3d(p0 + jump);
    d.orientation = test::orientationAlong(Eigen::Vector3d(0.2, 0.3, 1.0), 14.0 * k * kPeriod);
    const auto& poses = loc.process(stampOf(k), scene.render({d}));
    if (k >= 2 && k < 20) ++r.frames_before;
    for (const auto& p : poses) {
      if (k < 20) ++r.poses_before;
      if (k >= 20) {
        if (r.first_pose_after < 0) r.first_pose_after = k - 20;
        r.worst_after = std::max(r.worst_after, (p.position - d.position).norm());
      }
      const double dt = (stampOf(k) - last_ns) * 1e-9;
      if (have_last && (p.position - last).norm() > 1e-3 * dt + 0.2e-3) ++r.implausible;
      have_last = true;
      last = p.position;
      last_ns = stampOf(k);
    }
  }
  r.rejected = loc.counters().rejected_jump;
  return r;
}

}  // namespace

TEST(VisionPoseGates, JumpNoDeviceCanMakeIsNotPublished) {
  const JumpRun on = hoverThenJump(1e-3);   // 1 mm/s + 0.2 mm: 0.23 mm allowed between two frames
  const JumpRun off = hoverThenJump(0.0);   // gate off
  std::printf("jump gate: %llu rejected, first pose after the jump at +%d frames (error %.1f um), %d implausible; "
              "gate off: first pose at +%d frames, %d implausible\n", static_cast<unsigned long long>(on.rejected),
              on.first_pose_after, on.worst_after * 1e6, on.implausible, off.first_pose_after, off.implausible);
  ASSERT_GT(on.frames_before, 10);
  EXPECT_EQ(on.poses_before, on.frames_before);
  EXPECT_EQ(on.implausible, 0);
  EXPECT_GT(on.rejected, 0u);
  // Once enough time has passed for a device at max_speed to have got there, the poses come back:
  // (0.45 - 0.2) mm / 1 mm/s = 0.25 s = 7.5 frames.
  EXPECT_GE(on.first_pose_after, 6);
  EXPECT_LE(on.first_pose_after, 12);
  EXPECT_LT(on.worst_after, 100e-6);
  // Control: ungated, the jump is published at once.
  EXPECT_EQ(off.first_pose_after, 0);
  EXPECT_GT(off.implausible, 0);
  EXPECT_EQ(off.rejected, 0u);
}

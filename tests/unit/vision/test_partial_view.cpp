// A swimmer partly out of a camera's view (its silhouette cut by the image border): the localizer must not
// publish the biased pose such a view gives. The device is rendered sliding out of camera0's image (the
// default rig: camera0 looks along +y and sees x across its 640 px, +-10 mm; camera1 looks along -x, so x is
// its depth and the device stays whole there). Truth for "cut" comes from the geometry (projected centre line
// and head), not from the blob detector.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::vision::test::Scene;

namespace {

// True if any part of the device's silhouette comes within `margin_px` of camera `cam`'s image edge or beyond.
bool cutByBorder(const CameraModel& cam, const DeviceGeometry& g, const DevicePlacement& d, double margin_px) {
  const Eigen::Matrix3d rot = d.orientation.toRotationMatrix();
  const double f = 0.5 * (cam.fx() + cam.fy());
  auto outside = [&](const Eigen::Vector3d& w, double radius) {
    const double depth = cam.toCamera(w).z();
    const double r = f * radius / depth + margin_px;
    const cv::Point2d p = cam.project(w);
    return p.x - r < 0 || p.y - r < 0 || p.x + r > cam.width - 1 || p.y + r > cam.height - 1;
  };
  for (const auto& s : g.sampleCentreLine(0.5 * g.filament_radius))
    if (outside(d.position + rot * s, g.filament_radius)) return true;
  return outside(d.position + rot.col(0) * g.head_offset, g.head_radius);
}

// The swimmer sliding along +x at 2.5 mm/s (30 frames/s), axis tilted in the x-y plane, rolling; x from x0.
DevicePlacement slidingSwimmer(int k, double x0) {
  const double t = k / 30.0;
  DevicePlacement d;
  d.position = {x0 + 2.5e-3 * t, 0.5e-3, -0.5e-3};
  d.orientation = test::orientationAlong(Eigen::Vector3d(1.0, 0.3, 0.6), 3.0 * t);
  return d;
}

struct Flight {
  int whole_frames = 0, cut_frames = 0, edge_frames = 0;
  int poses_edge = 0;                    // frames at the edge (within a few px of it): either is right
  double worst_edge = 0;
  int poses_whole = 0, poses_cut = 0;    // published poses in frames where the device is whole / cut in camera0
  double worst_whole = 0, worst_cut = 0; // largest |pose - truth| of those [m]
  double sq_whole = 0;
  LocalizerCounters counters;
};

// 4 s from x = 3 mm to 13 mm: whole in camera0, then cut by its right border (x = +10 mm), at last beyond it.
Flight fly(Scene& scene, const LocalizerSettings& settings) {
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  Localizer loc(scene.rig.models(), {dev}, settings, scene.rig.render);
  const CameraModel cam0 = scene.rig.cameras[0].model;
  Flight f;
  for (int k = 0; k < 120; ++k) {
    const DevicePlacement d = slidingSwimmer(k, 3e-3);
    // Cut: the silhouette reaches the edge. Whole: it stays 6 px off (the blur and the detector's 2 px margin
    // make the frames in between go either way).
    const bool cut = cutByBorder(cam0, scene.geometry, d, 0.0);
    const bool whole = !cutByBorder(cam0, scene.geometry, d, 6.0);
    const auto& poses = loc.process(1'000'000'000 + static_cast<int64_t>(k * 1e9 / 30), scene.render({d}));
    if (k < 5) continue;  // confirmation
    (cut ? f.cut_frames : whole ? f.whole_frames : f.edge_frames) += 1;
    for (const auto& p : poses) {
      const double err = (p.position - d.position).norm();
      if (!cut && !whole) {
        ++f.poses_edge;
        f.worst_edge = std::max(f.worst_edge, err);
      } else if (cut) {
        ++f.poses_cut;
        f.worst_cut = std::max(f.worst_cut, err);
      } else {
        ++f.poses_whole;
        f.worst_whole = std::max(f.worst_whole, err);
        f.sq_whole += err * err;
      }
    }
  }
  f.counters = loc.counters();
  return f;
}

}  // namespace

TEST(VisionPartialView, CutViewPublishesNoPose) {
  Scene scene;
  const Flight f = fly(scene, LocalizerSettings{});
  std::printf("whole in camera0: %d frames, %d poses, RMS %.1f um, max %.1f um; at the edge: %d frames, %d poses, "
              "max %.1f um; cut: %d frames, %d poses; border_blobs %llu, partial_views %llu\n",
              f.whole_frames, f.poses_whole, f.poses_whole ? std::sqrt(f.sq_whole / f.poses_whole) * 1e6 : 0.0,
              f.worst_whole * 1e6, f.edge_frames, f.poses_edge, f.worst_edge * 1e6, f.cut_frames, f.poses_cut, static_cast<unsigned long long>(f.counters.border_blobs),
              static_cast<unsigned long long>(f.counters.partial_views));
  ASSERT_GT(f.whole_frames, 30);
  ASSERT_GT(f.cut_frames, 30);
  // Whole in both views: localized every frame within the accuracy bound of VisionAccuracy.
  EXPECT_EQ(f.poses_whole, f.whole_frames);
  EXPECT_LT(std::sqrt(f.sq_whole / std::max(1, f.poses_whole)), 50e-6);
  // At the edge a pose may or may not come; one that does is as good as a whole view's.
  EXPECT_LT(f.worst_edge, 100e-6);
  // Cut in one of two views: only one whole view remains, so no pose at all (not a coasting guess either).
  EXPECT_EQ(f.poses_cut, 0);
  EXPECT_GT(f.counters.border_blobs, 0u);
  EXPECT_GE(f.counters.partial_views, static_cast<uint64_t>(f.cut_frames));
}

TEST(VisionPartialView, WithoutTheBorderCheckTheCutViewGivesWrongPoses) {
  // The same flight with the check disabled: the hazard the check removes is real (poses millimetres off, or
  // at least far outside the accuracy bound), so the test above can fail.
  Scene scene;
  LocalizerSettings settings;
  settings.segmentation.border_margin_px = -1;
  const Flight f = fly(scene, settings);
  std::printf("border check off: cut frames %d, poses %d, worst error %.0f um\n", f.cut_frames, f.poses_cut,
              f.worst_cut * 1e6);
  EXPECT_GT(f.poses_cut, 0);
  EXPECT_GT(f.worst_cut, 200e-6);
}

TEST(VisionPartialView, ThirdWholeViewStillLocalizes) {
  // A third camera that sees the right half of the workspace whole: with camera0's view cut, cameras 1 and 2
  // still triangulate, within the normal bound.
  Scene scene;
  RigCamera c2 = scene.rig.cameras[0];
  c2.model = lookAtCamera("camera2", {0.009 - 0.177, -0.177, 0.02}, {0.009, 0, 0}, {0, 0, -1}, 8000.0, 640, 480);
  scene.rig.cameras.push_back(c2);
  scene.renderers.emplace_back(c2.model, scene.rig.render, scene.geometry, c2.exposure_time);
  scene.frames.resize(scene.renderers.size());
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  LocalizerSettings settings;
  settings.gates.workspace_enabled = false;  // the flight ends at x = 13.2 mm, past the default vial wall (12.5 mm)
  Localizer loc(scene.rig.models(), {dev}, settings, scene.rig.render);
  const CameraModel cam0 = scene.rig.cameras[0].model;
  int cut_frames = 0, measured_cut = 0;
  double sq = 0, worst = 0;
  for (int k = 0; k < 75; ++k) {
    const DevicePlacement d = slidingSwimmer(k, 7e-3);  // 7 -> 12 mm
    ASSERT_FALSE(cutByBorder(scene.rig.cameras[1].model, scene.geometry, d, 1.0)) << "frame " << k;
    ASSERT_FALSE(cutByBorder(scene.rig.cameras[2].model, scene.geometry, d, 1.0)) << "frame " << k;
    const bool cut = cutByBorder(cam0, scene.geometry, d, 1.0);
    const auto& poses = loc.process(1'000'000'000 + static_cast<int64_t>(k * 1e9 / 30), scene.render({d}));
    if (k < 5 || !cut) continue;
    ++cut_frames;
    ASSERT_EQ(poses.size(), 1u) << "frame " << k;
    EXPECT_TRUE(poses[0].measured) << "frame " << k;
    const double err = (poses[0].position - d.position).norm();
    worst = std::max(worst, err);
    sq += err * err;
    ++measured_cut;
  }
  const double rms = std::sqrt(sq / std::max(1, measured_cut));
  std::printf("three cameras, camera0 cut: %d frames, RMS %.1f um, max %.1f um, border_blobs %llu\n", cut_frames,
              rms * 1e6, worst * 1e6, static_cast<unsigned long long>(loc.counters().border_blobs));
  ASSERT_GT(cut_frames, 20);
  EXPECT_LT(rms, 50e-6);
  EXPECT_GT(loc.counters().border_blobs, 0u);
  EXPECT_EQ(loc.counters().partial_views, 0u);
}

// Issue 8, "Localization for every orientation": the swimmer localized over helix-axis directions sampled on
// the whole sphere (a Fibonacci sphere plus the end-on views: the exact rays from each camera to the device,
// both senses, and the world axes, +-z being the hover), at several positions in the workspace. Frames come
// from the renderer and camera rig the plant uses (deploy/config/cameras.yaml, devices/swimmer.yaml); the
// pipeline is the service's, with the service's settings (deploy/config/localization.yaml). Truth is the pose
// that was rendered; "whole in a view" is decided from the geometry (projected centre line and head), not by the
// detector.
//
// Each visit (position, direction) starts with no track: the swimmer hovers there spinning about its axis
// (2.2 Hz at 30 frames/s: 26 deg of roll per frame) for kFrames frame sets, then empty frames for longer than
// max_coast_time drop the track. The first confirm_hits - 1 frame sets of a visit cannot give a pose (the
// track is tentative) and are not counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/vision/localization_config.h"
#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFrames = 8;
constexpr double kFramePeriod = 1.0 / 30.0;
constexpr double kRollPerFrame = 2 * kPi * 2.23 * kFramePeriod;

// True if any part of the device's silhouette comes within `margin_px` of camera `cam`'s image edge or beyond.
bool cutByBorder(const CameraModel& cam, const DeviceGeometry& g, const DevicePlacement& d, double margin_px) {
  const Eigen::Matrix3d rot = d.orientation.toRotationMatrix();
  const double f = 0.5 * (cam.fx() + cam.fy());
  auto outside = [&](const Eigen::Vector3d& w, double radius) {
    const double depth = cam.toCamera(w).z();
    if (depth <= 0) return true;
    const double r = f * radius / depth + margin_px;
    const cv::Point2d p = cam.project(w);
    return p.x - r < 0 || p.y - r < 0 || p.x + r > cam.width - 1 || p.y + r > cam.height - 1;
  };
  for (const auto& s : g.sampleCentreLine(0.5 * g.filament_radius))
    if (outside(d.position + rot * s, g.filament_radius)) return true;
  return outside(d.position + rot.col(0) * g.head_offset, g.head_radius);
}

std::vector<Eigen::Vector3d> fibonacciSphere(int n) {
  std::vector<Eigen::Vector3d> out;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    out.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

struct Visit {
  Eigen::Vector3d position;
  Eigen::Vector3d axis;
  const char* kind;   // "sphere", "end-on camera0", ...
};

struct Result {
  int frame_sets = 0;          // counted frame sets (after the confirmation frames)
  int whole_sets = 0;          // ... in which both cameras see the device whole
  int poses_whole = 0;         // poses published in those
  int poses = 0;               // all poses published in counted frame sets
  int off_200um = 0;           // published poses more than 200 um from the truth
  double sq = 0, worst = 0;
  int visits = 0;
  LocalizerCounters counters;
};

struct VisitStats {
  const Visit* v = nullptr;
  double worst = 0;
  int poses = 0, whole = 0;
};

Result fly(const std::vector<Visit>& visits, std::vector<VisitStats>* stats) {
  const LocalizationConfig cfg = loadLocalizationConfig(rotamag::configPath("localization.yaml"));
  const CameraRig& rig = cfg.rig;
  const DeviceGeometry& geometry = cfg.devices.at(0).geometry;
  std::vector<SilhouetteRenderer> renderers;
  for (const auto& c : rig.cameras) renderers.emplace_back(c.model, rig.render, geometry, c.exposure_time);
  std::vector<cv::Mat> frames(renderers.size());
  Localizer loc(rig.models(), cfg.devices, cfg.settings, rig.render);
  const int warmup = cfg.settings.tracker.confirm_hits - 1;
  const int64_t gap_ns = static_cast<int64_t>((cfg.settings.tracker.max_coast_time + 0.5) * 1e9);
  const int64_t period_ns = static_cast<int64_t>(kFramePeriod * 1e9);

  Result res;
  int64_t stamp = 1'000'000'000;
  std::vector<DevicePlacement> devices(1);
  const std::vector<DevicePlacement> none;
  for (size_t vi = 0; vi < visits.size(); ++vi) {
    const Visit& v = visits[vi];
    VisitStats vs;
    vs.v = &v;
    for (int k = 0; k < kFrames; ++k) {
      DevicePlacement& d = devices[0];
      d.position = v.position;
      d.orientation = test::orientationAlong(v.axis, 0.7 * static_cast<double>(vi) + kRollPerFrame * k);
      for (size_t c = 0; c < renderers.size(); ++c) renderers[c].render(devices, frames[c]);
      bool whole = true;
      for (const auto& c : rig.cameras) whole = whole && !cutByBorder(c.model, geometry, d, 1.0);
      const auto& poses = loc.process(stamp, frames);
      stamp += period_ns;
      if (k < warmup) continue;
      ++res.frame_sets;
      if (whole) ++res.whole_sets, ++vs.whole;
      EXPECT_LE(poses.size(), 1u);
      for (const auto& p : poses) {
        const double err = (p.position - d.position).norm();
        ++res.poses;
        ++vs.poses;
        if (whole) ++res.poses_whole;
        res.sq += err * err;
        res.worst = std::max(res.worst, err);
        vs.worst = std::max(vs.worst, err);
        if (err > 200e-6) ++res.off_200um;
      }
    }
    // Nothing in view for longer than max_coast_time: the track is dropped, the next visit starts afresh.
    for (size_t c = 0; c < renderers.size(); ++c) renderers[c].render(none, frames[c]);
    loc.process(stamp, frames);
    stamp += gap_ns;
    loc.process(stamp, frames);
    stamp += period_ns;
    EXPECT_TRUE(loc.tracker().tracks().empty()) << "visit " << vi;
    ++res.visits;
    if (stats) stats->push_back(vs);
  }
  res.counters = loc.counters();
  return res;
}

}  // namespace

TEST(VisionEveryOrientation, SphereOfDirectionsAtSeveralPositions) {
  const LocalizationConfig cfg = loadLocalizationConfig(rotamag::configPath("localization.yaml"));
  // Positions across the common field of view (x, y within +-10 mm, z within +-7.5 mm; the swimmer reaches
  // 2.7 mm from O_h): the centre and four corners of a +-5 x +-5 x +-3.5 mm box, one at the edge.
  const std::vector<Eigen::Vector3d> positions = {
      {0, 0, 0}, {5e-3, -5e-3, 3.5e-3}, {-5e-3, 5e-3, -3.5e-3}, {5e-3, 5e-3, -3.5e-3}, {-5e-3, -5e-3, 3.5e-3},
      {7.5e-3, 1e-3, 0}};
  const std::vector<Eigen::Vector3d> sphere = fibonacciSphere(100);
  std::vector<Visit> visits;
  for (const auto& p : positions) {
    for (const auto& a : sphere) visits.push_back({p, a, "sphere"});
    for (size_t c = 0; c < cfg.rig.cameras.size(); ++c) {
      const Eigen::Vector3d ray = (p - cfg.rig.cameras[c].model.centre()).normalized();
      visits.push_back({p, ray, c == 0 ? "end-on camera0 (away)" : "end-on camera1 (away)"});
      visits.push_back({p, -ray, c == 0 ? "end-on camera0 (toward)" : "end-on camera1 (toward)"});
    }
    for (int k = 0; k < 3; ++k) {
      visits.push_back({p, Eigen::Vector3d::Unit(k), "world axis +"});
      visits.push_back({p, -Eigen::Vector3d::Unit(k), "world axis -"});
    }
  }
  std::vector<VisitStats> stats;
  const Result r = fly(visits, &stats);
  const double rms = std::sqrt(r.sq / std::max(1, r.poses));
  const double rate = static_cast<double>(r.poses_whole) / std::max(1, r.whole_sets);
  std::printf("every orientation: %d visits (%zu directions x %zu positions), %d frame sets (%d whole in both views); "
              "%d poses, RMS %.1f um, max %.1f um, %d off by > 200 um; pose rate when whole %.1f %%\n",
              r.visits, visits.size() / positions.size(), positions.size(), r.frame_sets, r.whole_sets, r.poses,
              rms * 1e6, r.worst * 1e6, r.off_200um, 100 * rate);
  std::printf("  counters: poses %llu, partial_views %llu, border_blobs %llu, rejected workspace %llu, jump %llu, "
              "coasted %llu\n",
              static_cast<unsigned long long>(r.counters.poses), static_cast<unsigned long long>(r.counters.partial_views),
              static_cast<unsigned long long>(r.counters.border_blobs),
              static_cast<unsigned long long>(r.counters.rejected_workspace),
              static_cast<unsigned long long>(r.counters.rejected_jump),
              static_cast<unsigned long long>(r.counters.coasted));
  // The worst visits, with the angle between the axis and each camera's ray (0 or 180 deg: end-on).
  std::sort(stats.begin(), stats.end(), [](const VisitStats& a, const VisitStats& b) { return a.worst > b.worst; });
  for (size_t i = 0; i < std::min<size_t>(8, stats.size()); ++i) {
    const Visit& v = *stats[i].v;
    std::printf("  worst %zu: %.1f um at (%.1f, %.1f, %.1f) mm, axis (%.3f, %.3f, %.3f) [%s]", i, stats[i].worst * 1e6,
                v.position.x() * 1e3, v.position.y() * 1e3, v.position.z() * 1e3, v.axis.x(), v.axis.y(), v.axis.z(),
                v.kind);
    for (const auto& c : cfg.rig.cameras) {
      const Eigen::Vector3d ray = (v.position - c.model.centre()).normalized();
      std::printf(" %s %.0f deg", c.model.camera_id.c_str(),
                  std::acos(std::clamp(ray.dot(v.axis.normalized()), -1.0, 1.0)) * 180 / kPi);
    }
    std::printf(", %d poses / %d whole\n", stats[i].poses, stats[i].whole);
  }
  {
    // Per kind of direction.
    std::vector<std::string> kinds;
    for (const auto& s : stats)
      if (std::find(kinds.begin(), kinds.end(), s.v->kind) == kinds.end()) kinds.push_back(s.v->kind);
    for (const auto& k : kinds) {
      double w = 0;
      int p = 0, wh = 0;
      for (const auto& s : stats)
        if (k == s.v->kind) w = std::max(w, s.worst), p += s.poses, wh += s.whole;
      std::printf("  %-24s max %.1f um, %d poses / %d whole\n", k.c_str(), w * 1e6, p, wh);
    }
  }
  int missing_visits = 0;
  for (const auto& s : stats)
    if (s.whole > 0 && s.poses < s.whole) ++missing_visits;
  std::printf("  visits with a missing pose while whole: %d\n", missing_visits);

  ASSERT_GT(r.whole_sets, static_cast<int>(0.8 * r.frame_sets));  // the scene is mostly in view
  EXPECT_LE(rms, 50e-6);
  EXPECT_EQ(r.off_200um, 0);
  EXPECT_GE(rate, 0.95);
}

TEST(VisionEveryOrientation, TrackedTumbleThroughEndOnViews) {
  // One track, no restarts: the axis turns at 0.6 rad/s through three great circles — the horizontal one
  // (end-on to camera1 at +-x, to camera0 at +-y, and the axis both cameras see in one plane in between), the
  // x-z one (vertical, end-on to camera1) and the y-z one (vertical, end-on to camera0) — while the swimmer
  // spins about it at 2.2 Hz and drifts slowly. The tracker's axis prior must follow the turning axis.
  const LocalizationConfig cfg = loadLocalizationConfig(rotamag::configPath("localization.yaml"));
  const CameraRig& rig = cfg.rig;
  const DeviceGeometry& geometry = cfg.devices.at(0).geometry;
  std::vector<SilhouetteRenderer> renderers;
  for (const auto& c : rig.cameras) renderers.emplace_back(c.model, rig.render, geometry, c.exposure_time);
  std::vector<cv::Mat> frames(renderers.size());
  Localizer loc(rig.models(), cfg.devices, cfg.settings, rig.render);
  constexpr double kTurn = 0.6;  // [rad/s]
  const int per_circle = static_cast<int>(2 * kPi / kTurn / kFramePeriod);
  std::vector<DevicePlacement> devices(1);
  double sq = 0, worst = 0;
  int poses = 0, whole_sets = 0, poses_whole = 0, off = 0;
  for (int k = 0; k < 3 * per_circle; ++k) {
    const double t = k * kFramePeriod;
    const int circle = k / per_circle;
    const double a = kTurn * t;
    const Eigen::Vector3d axis = circle == 0 ? Eigen::Vector3d(std::cos(a), std::sin(a), 0)
                                 : circle == 1 ? Eigen::Vector3d(std::cos(a), 0, std::sin(a))
                                               : Eigen::Vector3d(0, std::cos(a), std::sin(a));
    DevicePlacement& d = devices[0];
    d.position = {1e-3 + 1e-3 * std::sin(0.05 * t), -1e-3 + 0.5e-3 * std::cos(0.07 * t), 0.5e-3};
    d.orientation = test::orientationAlong(axis, kRollPerFrame * k);
    for (size_t c = 0; c < renderers.size(); ++c) renderers[c].render(devices, frames[c]);
    bool whole = true;
    for (const auto& c : rig.cameras) whole = whole && !cutByBorder(c.model, geometry, d, 1.0);
    const auto& out = loc.process(1'000'000'000 + static_cast<int64_t>(k * kFramePeriod * 1e9), frames);
    if (k < cfg.settings.tracker.confirm_hits - 1) continue;
    if (whole) ++whole_sets;
    ASSERT_LE(out.size(), 1u) << "frame " << k;
    for (const auto& p : out) {
      const double err = (p.position - d.position).norm();
      ++poses;
      if (whole) ++poses_whole;
      sq += err * err;
      worst = std::max(worst, err);
      if (err > 200e-6) ++off;
    }
  }
  const double rms = std::sqrt(sq / std::max(1, poses));
  const double rate = static_cast<double>(poses_whole) / std::max(1, whole_sets);
  std::printf("tracked tumble: %d frame sets (%d whole), %d poses, RMS %.1f um, max %.1f um, %d off by > 200 um, "
              "pose rate %.1f %%, tracks born %u, rejected jump %llu\n", 3 * per_circle, whole_sets, poses, rms * 1e6,
              worst * 1e6, off, 100 * rate, loc.tracker().tracks().empty() ? 0u : loc.tracker().tracks().back().id,
              static_cast<unsigned long long>(loc.counters().rejected_jump));
  EXPECT_LE(rms, 50e-6);
  EXPECT_EQ(off, 0);
  EXPECT_GE(rate, 0.95);
}

// Two swimmers: crossing 1 mm apart and touching, at 30 frames/s. IDs must not swap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::vision::test::Scene;

namespace {

struct Outcome {
  int frames_both = 0;          // frames where both tracks are reported
  int swaps = 0;                // frames where a device's track is nearer the other device
  double min_separation = 1e9;  // closest approach of the true O_h [m]
  double rms_clear = 0;         // error while both are measured and apart [m]
  std::map<std::string, uint32_t> ids;
  bool id_changed = false;
  uint64_t merged = 0;
};

template <class Path>
Outcome runTwo(Path path, int frames) {
  Scene scene;
  DeviceConfig a, b;
  a.device_id = "swimmer1";
  b.device_id = "swimmer2";
  std::vector<DevicePlacement> start(2);
  path(0.0, start);
  a.initial_position = start[0].position;
  b.initial_position = start[1].position;
  Localizer loc(scene.rig.models(), {a, b}, LocalizerSettings{}, scene.rig.render);
  Outcome out;
  double sq = 0;
  int n = 0;
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0;
    std::vector<DevicePlacement> d(2);
    path(t, d);
    out.min_separation = std::min(out.min_separation, (d[0].position - d[1].position).norm());
    const auto& poses = loc.process(1'000'000'000 + static_cast<int64_t>(t * 1e9), scene.render(d));
    int found = 0;
    for (const auto& p : poses) {
      if (p.device_id.empty()) continue;
      const int mine = p.device_id == "swimmer1" ? 0 : 1;
      auto it = out.ids.find(p.device_id);
      if (it == out.ids.end()) out.ids[p.device_id] = p.track_id;
      else if (it->second != p.track_id) out.id_changed = true;
      const double own = (p.position - d[mine].position).norm();
      const double other = (p.position - d[1 - mine].position).norm();
      if (other < own) ++out.swaps;
      if (other < own && std::getenv("VISION_TRACE")) std::printf("SWAP ");
      if (std::getenv("VISION_TRACE"))
        std::printf("rms %.2f ", p.rms_px), std::printf("k %d %s track %u measured %d pos %.2f %.2f %.2f  own err %.0f um other %.0f um\n", k,
                    p.device_id.c_str(), p.track_id, p.measured, p.position.x() * 1e3, p.position.y() * 1e3,
                    p.position.z() * 1e3, own * 1e6, other * 1e6);
      if (p.measured && (d[0].position - d[1].position).norm() > 6e-3) {
        sq += own * own;
        ++n;
      }
      ++found;
    }
    if (found == 2) ++out.frames_both;
    if (std::getenv("VISION_TRACE"))
      for (const auto& tr : loc.tracker().tracks())
        std::printf("   track %u kf pos %.3f %.3f %.3f vel %.2f %.2f %.2f mm/s sd %.0f um upd %d part %d\n", tr.id, tr.position().x() * 1e3,
                    tr.position().y() * 1e3, tr.position().z() * 1e3, tr.velocity().x() * 1e3, tr.velocity().y() * 1e3,
                    tr.velocity().z() * 1e3, std::sqrt(tr.positionCovariance().trace()) * 1e6, tr.updated, tr.partially_updated);
  }
  out.rms_clear = n ? std::sqrt(sq / n) : 0;
  out.merged = loc.counters().merged_measurements;
  return out;
}

}  // namespace

TEST(VisionTracking, CrossingOneMillimetreApartKeepsIds) {
  // A and B swim towards each other along x (2 mm/s), offset 1 mm in y at the crossing and closing in z, so
  // camera0 (looking along +y) sees them overlap for ~2 s and camera1 (along -x) sees them touch near t = 2 s.
  auto path = [](double t, std::vector<DevicePlacement>& d) {
    const double tau = t - 2.0;
    d[0].position = {-2e-3 * tau, -0.5e-3, 0.5e-3 * tau};
    d[1].position = {2e-3 * tau, 0.5e-3, -0.5e-3 * tau};
    d[0].orientation = test::orientationAlong({-2, 0, 0.5}, 3.0 * t);
    d[1].orientation = test::orientationAlong({2, 0, -0.5}, -2.0 * t);
  };
  const Outcome o = runTwo(path, 120);
  std::printf("crossing: closest approach %.2f mm, both reported in %d/120 frames, merged track-views %llu, "
              "RMS while apart %.1f um\n", o.min_separation * 1e3, o.frames_both,
              static_cast<unsigned long long>(o.merged), o.rms_clear * 1e6);
  EXPECT_LE(o.min_separation, 1.0001e-3);
  EXPECT_EQ(o.ids.size(), 2u);
  EXPECT_FALSE(o.id_changed);
  EXPECT_EQ(o.swaps, 0);
  EXPECT_GT(o.merged, 0u);  // the merge really happened and was handled as one
  EXPECT_GE(o.frames_both, 110);
  EXPECT_LT(o.rms_clear, 60e-6);
}

TEST(VisionTracking, TouchingBlobsKeepIds) {
  // Side by side, both along x, approaching in z until the silhouettes touch in both views for ~0.5 s, then apart.
  auto path = [](double t, std::vector<DevicePlacement>& d) {
    const double gap = 0.95e-3 + 1.5e-3 * std::abs(t - 2.0);  // O_h distance: 0.95 mm at t = 2 s
    d[0].position = {-0.3e-3 + 0.4e-3 * t, 0.2e-3, gap / 2};
    d[1].position = {0.3e-3 + 0.4e-3 * t, 0.2e-3, -gap / 2};
    d[0].orientation = test::orientationAlong({1, 0.3, 0}, t);
    d[1].orientation = test::orientationAlong({1, -0.3, 0}, -t);
  };
  const Outcome o = runTwo(path, 120);
  std::printf("touching: closest approach %.2f mm, both reported in %d/120 frames, merged track-views %llu\n",
              o.min_separation * 1e3, o.frames_both, static_cast<unsigned long long>(o.merged));
  EXPECT_EQ(o.ids.size(), 2u);
  EXPECT_FALSE(o.id_changed);
  EXPECT_EQ(o.swaps, 0);
  EXPECT_GT(o.merged, 0u);
  EXPECT_GE(o.frames_both, 110);
}

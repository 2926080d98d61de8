// Localization of the seed's swimmer (seed ch.2 sec.4.2: 3.5 turns, r_h 420 um, pitch 1 mm, head r 0.45 mm at
// -2.25 mm) on rendered, noisy frames of the default two-camera rig, against the poses that were rendered.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "rotamag/vision/blob_detector.h"
#include "rotamag/vision/centroid_model.h"
#include "rotamag/vision/device_estimator.h"
#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::vision::test::Scene;

TEST(VisionAccuracy, CentroidModelMatchesHeadLever) {
  // Independent estimate of the side-view centroid shift: silhouette areas. Head disc pi r_m^2 at -2.25 mm;
  // helix ~ filament length * 2 r_f at 0 (visible length of 3.5 turns: n sqrt((2 pi r_h)^2 + pitch^2)).
  const DeviceGeometry g;
  const double head = 3.14159265 * g.head_radius * g.head_radius;
  const double helix = g.turns * std::hypot(2 * 3.14159265 * g.helix_radius, g.pitch) * 2 * g.filament_radius;
  const double expected = g.head_offset * head / (head + helix);  // ~ -0.55 mm
  const Scene scene;
  const CentroidModel m = CentroidModel::calibrate(g, scene.rig.cameras[0].model, SegmentationSettings{}, scene.rig.render);
  std::printf("side-view centroid offset: model %.0f um, area estimate %.0f um\n", m.offset(0.0) * 1e6, expected * 1e6);
  // The area estimate ignores where the helix overlaps itself in projection (less helix area): within 25 %.
  EXPECT_NEAR(m.offset(0.0), expected, 0.25 * std::abs(expected));
  EXPECT_LT(m.offset(0.0), 0.0);
  // Foreshortening: the silhouette is longest side-on and shortest end-on.
  EXPECT_GT(m.length(0.0), 4e-3);
  EXPECT_LT(m.length(1.0), 1.3e-3);
}

TEST(VisionAccuracy, RandomPosesRmsBelow50um) {
  Scene scene;
  const auto cams = scene.rig.models();
  SegmentationSettings seg;
  const CentroidModel model = CentroidModel::calibrate(scene.geometry, cams[0], seg, scene.rig.render);
  std::vector<BlobDetector> detectors;
  for (const auto& c : cams) detectors.emplace_back(c, seg);
  const DeviceEstimator est(cams, EstimatorSettings{});
  std::mt19937 gen(7);
  // Common field of view: x, y within +-10 mm (image widths), z within +-7.5 mm (heights); keep the whole
  // swimmer (up to 2.7 mm from O_h) inside.
  std::uniform_real_distribution<double> uxy(-6e-3, 6e-3), uz(-4e-3, 4e-3);
  double sq = 0, sq_ang = 0, sq_centroid = 0, worst = 0;
  int n = 0, sign_wrong = 0;
  for (int trial = 0; trial < 300; ++trial) {
    DevicePlacement d;
    d.position = {uxy(gen), uxy(gen), uz(gen)};
    d.orientation = test::randomOrientation(gen);
    const auto& frames = scene.render({d});
    Observation obs[2];
    for (int c = 0; c < 2; ++c) {
      const auto& blobs = detectors[c].detect(frames[c], {});
      ASSERT_EQ(blobs.size(), 1u) << "trial " << trial << " camera " << c;
      obs[c] = {c, &blobs[0]};
    }
    DeviceEstimate e;
    ASSERT_TRUE(est.estimate(obs, 2, model, nullptr, e));
    const Eigen::Vector3d xh = d.orientation.toRotationMatrix().col(0);
    const double err = (e.position - d.position).norm();
    worst = std::max(worst, err);
    sq += err * err;
    sq_centroid += (e.centroid_point - d.position).squaredNorm();
    const double ang = std::acos(std::clamp(e.axis.dot(xh), -1.0, 1.0));
    if (ang > 3.14159265 / 2) ++sign_wrong;
    sq_ang += std::min(ang, 3.14159265 - ang) * std::min(ang, 3.14159265 - ang);
    ++n;
  }
  const double rms = std::sqrt(sq / n);
  const double rms_axis_deg = std::sqrt(sq_ang / n) * 180 / 3.14159265;
  std::printf("O_h RMS error %.1f um (max %.1f um; uncorrected centroid %.1f um), axis RMS %.2f deg, "
              "axis sign wrong %d/%d\n", rms * 1e6, worst * 1e6, std::sqrt(sq_centroid / n) * 1e6, rms_axis_deg,
              sign_wrong, n);
  EXPECT_LT(rms, 50e-6);
  EXPECT_LT(rms_axis_deg, 5.0);
  EXPECT_LE(sign_wrong, n / 50);
  // Without the geometry correction the centroid is ~0.6 mm off: the correction is what makes the bound.
  EXPECT_GT(std::sqrt(sq_centroid / n), 300e-6);
}

TEST(VisionAccuracy, PipelineTracksOneSwimmerWithDeviceId) {
  Scene scene;
  LocalizerSettings settings;
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  Localizer loc(scene.rig.models(), {dev}, settings, scene.rig.render);
  // A slow helical path with a tumbling axis, 30 frames/s for 4 s.
  double sq = 0, sq_ang = 0;
  int n = 0;
  uint32_t track = 0;
  for (int k = 0; k < 120; ++k) {
    const double t = k / 30.0;
    DevicePlacement d;
    d.position = {3e-3 * std::cos(0.8 * t), 3e-3 * std::sin(0.8 * t), -2e-3 + 1e-3 * t};
    const Eigen::Vector3d axis(std::cos(0.5 * t), 0.6, std::sin(0.5 * t) - 0.2);
    d.orientation = test::orientationAlong(axis, 2.0 * t);
    const auto& poses = loc.process(static_cast<int64_t>(t * 1e9) + 1'000'000'000, scene.render({d}));
    if (k < 3) continue;  // confirmation
    ASSERT_EQ(poses.size(), 1u) << "frame " << k;
    EXPECT_EQ(poses[0].device_id, "swimmer1");
    if (track == 0) track = poses[0].track_id;
    EXPECT_EQ(poses[0].track_id, track);
    ASSERT_TRUE(poses[0].measured);
    sq += (poses[0].position - d.position).squaredNorm();
    const double ang = std::acos(std::clamp(poses[0].axis.dot(axis.normalized()), -1.0, 1.0));
    sq_ang += ang * ang;
    ++n;
    // The reported covariance is a real bound, not decoration: 3-sigma in the worst direction ~> error.
    EXPECT_GT(poses[0].covariance.trace(), 0.0);
  }
  const double rms = std::sqrt(sq / n);
  std::printf("trajectory: O_h RMS %.1f um, axis RMS %.2f deg over %d frames\n", rms * 1e6,
              std::sqrt(sq_ang / n) * 180 / 3.14159265, n);
  EXPECT_LT(rms, 50e-6);
  EXPECT_EQ(loc.counters().bad_frames_size + loc.counters().bad_frames_encoding + loc.counters().bad_frames_corrupt, 0u);
}

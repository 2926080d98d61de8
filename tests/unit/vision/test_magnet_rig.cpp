// The magnet rig's cameras (deploy/config/cameras_magnet.yaml, localization_magnet.yaml): they frame the tank
// floor and the lumen with the actuator magnet out of their lines of sight, and the localization finds the
// rolling sphere's centre (and a capsule's centre and axis) on rendered, noisy frames, against the poses that
// were rendered; the tracker keeps the sphere's ID along a rolled path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "rotamag/camera/camera_rig.h"
#include "rotamag/camera/device_geometry.h"
#include "rotamag/camera/silhouette_renderer.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/vision/blob_detector.h"
#include "rotamag/vision/centroid_model.h"
#include "rotamag/vision/device_estimator.h"
#include "rotamag/vision/localization_config.h"
#include "rotamag/vision/localizer.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSphereRadius = 6.35e-3;   // deploy/config/devices/rolling_sphere.yaml
constexpr double kLumenRadius = 11.1e-3;    // 22.2 mm bore (seed ch.4 sec.III)

struct MagnetScene {
  LocalizationConfig cfg = loadLocalizationConfig(rotamag::configPath("localization_magnet.yaml"));
  std::vector<CameraModel> cams = cfg.rig.models();
  std::vector<SilhouetteRenderer> renderers;
  std::vector<cv::Mat> frames;
  explicit MagnetScene(const DeviceGeometry& g) {
    for (const auto& c : cfg.rig.cameras) renderers.emplace_back(c.model, cfg.rig.render, g, c.exposure_time);
    frames.resize(renderers.size());
  }
  const std::vector<cv::Mat>& render(const std::vector<DevicePlacement>& d) {
    for (size_t i = 0; i < renderers.size(); ++i) renderers[i].render(d, frames[i]);
    return frames;
  }
};

// Distance from point c to the segment a-b.
double segmentDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - c).norm();
}

}  // namespace

TEST(MagnetRig, CamerasFrameTheTankAndTheLumenAndTheMagnetStaysOutOfSight) {
  const CameraRig rig = loadCameraRig(rotamag::configPath("cameras_magnet.yaml"));
  ASSERT_EQ(rig.cameras.size(), 2u);
  EXPECT_DOUBLE_EQ(rig.frame_rate, 30.0);  // seed ch.4 sec.III
  for (const auto& rc : rig.cameras) {
    const CameraModel& c = rc.model;
    SCOPED_TRACE(c.camera_id);
    // Basler A602FC (656 x 490, 9.9 um pixels) behind a 4.5 mm lens.
    EXPECT_EQ(c.width, 656);
    EXPECT_EQ(c.height, 490);
    EXPECT_NEAR(c.fx(), 4.5e-3 / 9.9e-6, 0.1);
    const Eigen::Vector3d centre(0, 0, 0.01);
    std::printf("%s: %.3f mm/px at the workspace centre (%.0f mm away)\n", c.camera_id.c_str(),
                (c.centre() - centre).norm() / c.fx() * 1e3, (c.centre() - centre).norm() * 1e3);
    // The tank floor (60 x 60 mm) with a sphere resting at its corners, and the lumen (22.2 mm bore, 100 mm
    // long along x) on the floor: every such point at least a sphere's image radius + 10 px inside the image.
    std::vector<Eigen::Vector3d> pts;
    for (double x : {-0.03, 0.03})
      for (double y : {-0.03, 0.03})
        for (double z : {0.0, 2 * kSphereRadius}) pts.emplace_back(x, y, z);
    for (double x : {-0.05, 0.05})
      for (double y : {-kLumenRadius, kLumenRadius})
        for (double z : {0.0, 2 * kLumenRadius}) pts.emplace_back(x, y, z);
    for (const auto& p : pts) {
      const double depth = c.toCamera(p).z();
      ASSERT_GT(depth, 0.05);
      const cv::Point2d q = c.project(p);
      const double margin = 10 + c.fx() * kSphereRadius / depth;
      EXPECT_GT(q.x, margin) << p.transpose();
      EXPECT_LT(q.x, c.width - margin) << p.transpose();
      EXPECT_GT(q.y, margin) << p.transpose();
      EXPECT_LT(q.y, c.height - margin) << p.transpose();
    }
    // The actuator magnet (25.4 x 25.4 mm cylinder, bounding sphere 18 mm) 60..150 mm straight above a device
    // anywhere on the floor, or 100 mm away behind it (+y, ch.4 fig.5 p1), never crosses a line of sight.
    const double magnet_bound = std::hypot(12.7e-3, 12.7e-3);
    for (double x = -0.03; x <= 0.0301; x += 0.01)
      for (double y = -0.03; y <= 0.0301; y += 0.01) {
        const Eigen::Vector3d device(x, y, kSphereRadius);
        for (double h : {0.06, 0.1, 0.15})
          EXPECT_GT(segmentDistance(c.centre(), device, device + Eigen::Vector3d(0, 0, h)), magnet_bound + 2e-3)
              << "device " << device.transpose() << " magnet " << h << " m above";
        EXPECT_GT(segmentDistance(c.centre(), device, device + Eigen::Vector3d(0, 0.1, 0)), magnet_bound + 2e-3);
      }
  }
  // Stereo: 60 deg between the lines of sight (good depth), neither along the lumen axis x.
  const Eigen::Vector3d r0 = (Eigen::Vector3d(0, 0, 0.01) - rig.cameras[0].model.centre()).normalized();
  const Eigen::Vector3d r1 = (Eigen::Vector3d(0, 0, 0.01) - rig.cameras[1].model.centre()).normalized();
  EXPECT_NEAR(std::acos(r0.dot(r1)) * 180 / kPi, 60.0, 0.5);
  EXPECT_LT(std::abs(r0.x()), 0.6);
  EXPECT_LT(std::abs(r1.x()), 0.6);
}

TEST(MagnetRig, SphereCentreOnAGridOverTheFloor) {
  const DeviceGeometry g = loadDeviceGeometry(rotamag::configPath("devices/rolling_sphere.yaml"));
  MagnetScene scene(g);
  const auto& seg = scene.cfg.settings.segmentation;
  const CentroidModel model = CentroidModel::calibrate(g, scene.cams[0], seg, scene.cfg.rig.render);
  std::vector<BlobDetector> detectors;
  for (const auto& c : scene.cams) detectors.emplace_back(c, seg);
  const DeviceEstimator est(scene.cams, scene.cfg.settings.estimator);
  std::mt19937 gen(11);
  double sq = 0, worst = 0, sq_raw = 0, worst_raw = 0, sq_px = 0;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero(), bias_raw = Eigen::Vector3d::Zero();
  int n = 0;
  for (double x = -0.03; x <= 0.0301; x += 0.005)
    for (double y = -0.03; y <= 0.0301; y += 0.005) {
      DevicePlacement d;
      d.position = {x, y, kSphereRadius};  // resting on the floor z = 0
      d.orientation = test::randomOrientation(gen);
      d.geometry = &g;
      const auto& frames = scene.render({d});
      Observation obs[2];
      for (int c = 0; c < 2; ++c) {
        const auto& blobs = detectors[c].detect(frames[c], {});
        ASSERT_EQ(blobs.size(), 1u) << x << " " << y << " camera " << c;
        ASSERT_FALSE(blobs[0].touches_border);
        obs[c] = {c, &blobs[0]};
      }
      DeviceEstimate e;
      ASSERT_TRUE(est.estimate(obs, 2, model, nullptr, e));
      EXPECT_FALSE(e.axis_valid);
      EXPECT_EQ(e.axis, Eigen::Vector3d::Zero());
      const double err = (e.position - d.position).norm(), raw = (e.centroid_point - d.position).norm();
      sq += err * err;
      worst = std::max(worst, err);
      sq_raw += raw * raw;
      bias += e.position - d.position;
      bias_raw += e.centroid_point - d.position;
      worst_raw = std::max(worst_raw, raw);
      sq_px += e.rms_px * e.rms_px;
      ++n;
    }
  const double rms = std::sqrt(sq / n), rms_raw = std::sqrt(sq_raw / n);
  bias /= n;
  bias_raw /= n;
  std::printf("mean error (bias): corrected [%.1f %.1f %.1f] um, uncorrected [%.1f %.1f %.1f] um\n", bias.x() * 1e6,
              bias.y() * 1e6, bias.z() * 1e6, bias_raw.x() * 1e6, bias_raw.y() * 1e6, bias_raw.z() * 1e6);
  std::printf("sphere centre over the floor (%d positions): RMS %.1f um, max %.1f um; centroids triangulated "
              "without the perspective correction: RMS %.1f um, max %.1f um; reprojection RMS %.3f px\n",
              n, rms * 1e6, worst * 1e6, rms_raw * 1e6, worst_raw * 1e6, std::sqrt(sq_px / n));
  EXPECT_LT(rms, 10e-6);
  EXPECT_LT(worst, 25e-6);
  // The correction is what makes the bound: the bare centroids are shifted outward by perspective/distortion.
  EXPECT_GT(rms_raw, 3 * rms);
  EXPECT_LT(bias.norm(), 0.5 * bias_raw.norm());
}

TEST(MagnetRig, TracksTheRollingSphereWithOneIdAndNoAxis) {
  const DeviceGeometry g = loadDeviceGeometry(rotamag::configPath("devices/rolling_sphere.yaml"));
  MagnetScene scene(g);
  ASSERT_EQ(scene.cfg.devices.size(), 1u);
  Localizer loc(scene.cams, scene.cfg.devices, scene.cfg.settings, scene.cfg.rig.render);
  // Rolled without slipping along a loop over the floor: a 20 mm circle at 12.7 mm/s (2 rad/s), then straight
  // across the floor; 30 frames/s for 10 s. The rolling rotates the ball about z x v (invisible on a
  // uniform sphere, drawn anyway).
  const double w = 0.635;  // [rad/s] angular rate around the loop: v = 20 mm * w = 12.7 mm/s
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d prev(0.02, 0, kSphereRadius);
  double sq = 0, worst = 0;
  int n = 0;
  uint32_t track = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k / 30.0;
    Eigen::Vector3d p;
    if (t < 7.0) p = {0.02 * std::cos(w * t), 0.02 * std::sin(w * t), kSphereRadius};
    else {
      const Eigen::Vector3d start(0.02 * std::cos(w * 7.0), 0.02 * std::sin(w * 7.0), kSphereRadius);
      p = start + (t - 7.0) * 12.7e-3 * Eigen::Vector3d(0.6, 0.8, 0);
    }
    const Eigen::Vector3d step = p - prev;
    if (step.norm() > 0)
      q = Eigen::Quaterniond(Eigen::AngleAxisd(step.norm() / kSphereRadius,
                                               Eigen::Vector3d::UnitZ().cross(step).normalized())) * q;
    prev = p;
    DevicePlacement d;
    d.position = p;
    d.orientation = q;
    d.geometry = &g;
    const auto& poses = loc.process(static_cast<int64_t>(t * 1e9) + 1'000'000'000, scene.render({d}));
    if (k < 3) continue;  // confirmation
    const auto& cn = loc.counters();
    ASSERT_EQ(poses.size(), 1u) << "frame " << k << " p " << p.transpose() << " tracks " << loc.tracker().tracks().size()
                                << " ws " << cn.rejected_workspace << " jump " << cn.rejected_jump << " border "
                                << cn.border_blobs << " partial " << cn.partial_views << " merged "
                                << cn.merged_measurements;
    EXPECT_EQ(poses[0].device_id, "sphere1");
    if (track == 0) track = poses[0].track_id;
    EXPECT_EQ(poses[0].track_id, track) << "frame " << k;
    ASSERT_TRUE(poses[0].measured) << "frame " << k;
    EXPECT_FALSE(poses[0].axis_valid);
    EXPECT_EQ(poses[0].axis, Eigen::Vector3d::Zero());
    const double err = (poses[0].position - p).norm();
    sq += err * err;
    worst = std::max(worst, err);
    ++n;
    // The covariance says how well the centre is known: 4 sigma in the worst direction covers the error.
    const double sigma_max = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(poses[0].covariance).eigenvalues().maxCoeff());
    EXPECT_LT(err, 4 * sigma_max) << "frame " << k;
  }
  const double rms = std::sqrt(sq / n);
  std::printf("rolled path: centre RMS %.1f um, max %.1f um over %d frames, one track (%u)\n", rms * 1e6,
              worst * 1e6, n, track);
  EXPECT_LT(rms, 10e-6);
  EXPECT_EQ(loc.counters().rejected_workspace + loc.counters().rejected_jump, 0u);
}

TEST(MagnetRig, CapsuleCentreAndAxisLine) {
  // A capsule like the threaded one of ch.4 fig.4(d) (no thread drawn): radius 8 mm, hemispherical ends 16 mm
  // apart (32 mm long), in the 22.2 mm lumen along x: centre on the lumen axis +-1.5 mm, axis within 25 deg of x.
  const DeviceGeometry g = capsuleGeometry(8e-3, 16e-3);
  MagnetScene scene(g);
  const auto& seg = scene.cfg.settings.segmentation;
  const CentroidModel model = CentroidModel::calibrate(g, scene.cams[0], seg, scene.cfg.rig.render);
  EXPECT_TRUE(model.axisObservable());
  // Side-on: L + 2r; end-on: 2r (the binary contour through boundary pixel centres is ~1 px short: 0.66 mm at
  // the calibration distance of 20 bounding radii).
  EXPECT_NEAR(model.length(0.0), 32e-3, 1.5e-3);
  EXPECT_NEAR(model.length(1.0), 16e-3, 1.5e-3);
  std::vector<BlobDetector> detectors;
  for (const auto& c : scene.cams) detectors.emplace_back(c, seg);
  const DeviceEstimator est(scene.cams, scene.cfg.settings.estimator);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> ux(-0.035, 0.035), uyz(-1.5e-3, 1.5e-3), utilt(-25.0, 25.0),
      uroll(0, 2 * kPi);
  double sq = 0, worst = 0, sq_ang = 0, worst_ang = 0;
  int n = 0;
  for (int trial = 0; trial < 60; ++trial) {
    DevicePlacement d;
    d.position = {ux(gen), uyz(gen), kLumenRadius + uyz(gen)};
    const double yaw = utilt(gen) * kPi / 180, pitch = utilt(gen) * kPi / 180;
    const Eigen::Vector3d axis(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    d.orientation = test::orientationAlong(axis, uroll(gen));
    d.geometry = &g;
    const auto& frames = scene.render({d});
    Observation obs[2];
    for (int c = 0; c < 2; ++c) {
      const auto& blobs = detectors[c].detect(frames[c], {});
      ASSERT_EQ(blobs.size(), 1u) << "trial " << trial << " camera " << c;
      obs[c] = {c, &blobs[0]};
    }
    DeviceEstimate e;
    ASSERT_TRUE(est.estimate(obs, 2, model, nullptr, e));
    EXPECT_TRUE(e.axis_valid);
    const double err = (e.position - d.position).norm();
    // The axis is a line (symmetric end to end): its sign is not observed.
    const double ang = std::acos(std::clamp(std::abs(e.axis.dot(axis)), 0.0, 1.0));
    sq += err * err;
    worst = std::max(worst, err);
    sq_ang += ang * ang;
    worst_ang = std::max(worst_ang, ang);
    ++n;
  }
  const double rms = std::sqrt(sq / n), rms_ang = std::sqrt(sq_ang / n) * 180 / kPi;
  std::printf("capsule in the lumen (%d poses): centre RMS %.1f um, max %.1f um; axis line RMS %.2f deg, max "
              "%.2f deg\n", n, rms * 1e6, worst * 1e6, rms_ang, worst_ang * 180 / kPi);
  EXPECT_LT(rms, 60e-6);
  EXPECT_LT(worst, 200e-6);
  // Two views 60 deg apart of a 2:1 silhouette: each image axis is good to ~1 deg, their planes' intersection
  // amplifies that (measured 2.8 deg RMS, 5.5 deg max).
  EXPECT_LT(rms_ang, 4.0);
  EXPECT_LT(worst_ang * 180 / kPi, 8.0);
}

TEST(MagnetRig, BadSubpixelSettingsAreErrorsNamingTheKey) {
  // localization_magnet.yaml with its ramp set out of range, or the switch set to a non-boolean: refused with
  // the file and key named, nothing loaded.
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/magnet_rig";
  std::filesystem::create_directories(dir);
  std::ifstream in(rotamag::configPath("localization_magnet.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string base = text.str();
  auto withLine = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    // Relative paths (cameras, device) stay resolvable from the temporary file.
    const std::string cfg = rotamag::configPath("");
    for (const char* key : {"cameras_file: ", "geometry: "}) {
      const size_t k = s.find(key);
      if (k != std::string::npos) s.insert(k + std::string(key).size(), cfg + "/");
    }
    const std::string path = dir + "/localization_bad.yaml";
    std::ofstream(path) << s;
    return path;
  };
  for (const auto& [from, to, key] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"subpixel_ramp: 60", "subpixel_ramp: 0", "subpixel_ramp"},
           {"subpixel_ramp: 60", "subpixel_ramp: 200", "subpixel_ramp"},
           {"subpixel_centroid: true", "subpixel_centroid: maybe", "subpixel_centroid"}}) {
    const std::string p = withLine(from, to);
    try {
      loadLocalizationConfig(p);
      ADD_FAILURE() << "accepted " << to;
    } catch (const rotamag::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p), std::string::npos) << what;
      EXPECT_NE(what.find(key), std::string::npos) << what;
    }
  }
  // The shipped file itself loads with the option on.
  const LocalizationConfig ok = loadLocalizationConfig(rotamag::configPath("localization_magnet.yaml"));
  EXPECT_TRUE(ok.settings.segmentation.subpixel_centroid);
  EXPECT_DOUBLE_EQ(ok.settings.segmentation.subpixel_ramp, 60.0);
  EXPECT_EQ(ok.devices[0].geometry.shape, BodyShape::kSphere);
}

// plant.yaml's `cameras:` key, the camera rig checked against the plant, and the device geometry the cameras
// render (taken from the plant's device spec). Needs rotamag_plant_dds (rotamag_vision), no DDS participant.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "plant_cameras.h"
#include "plant_test_util.h"
#include "rotamag/camera/convex_outline.h"
#include "rotamag/camera/silhouette_renderer.h"

namespace rotamag::plant {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A plant file with the shipped swimmer and the given extra top-level text.
std::string plantFile(const std::string& name, const std::string& extra) {
  return writeTemp(name, "devices:\n  - file: " + configPath("devices/swimmer.yaml") + "\n" + extra);
}

// A one-camera rig with an inline calibration (camera0's numbers) of the given size and frame rate.
std::string rigFile(const std::string& name, double frame_rate, int width = 640, int height = 480,
                    const std::string& id = "cam_a") {
  return writeTemp(name, "frame_rate: " + std::to_string(frame_rate) + "\ncameras:\n  - camera_id: " + id +
                             "\n    width: " + std::to_string(width) + "\n    height: " + std::to_string(height) +
                             "\n    camera_matrix: [8000, 0, 320, 0, 8000, 240, 0, 0, 1]"
                             "\n    distortion: [0, 0, 0, 0, 0]"
                             "\n    rotation: [1, 0, 0, 0, 0, -1, 0, 1, 0]"
                             "\n    translation: [0, 0, 0.25]\n    exposure_time: 1.0e-3\n");
}

std::string errorOf(const std::string& plant_path) {
  try {
    loadPlantCameras(loadPlantConfig(plant_path));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantCameras, ShippedPlantRendersTheShippedRigWithTheSimulatedGeometry) {
  const PlantConfig c = loadPlantConfig(configPath("plant.yaml"));
  EXPECT_NE(c.cameras_file.find("deploy/config/cameras.yaml"), std::string::npos) << c.cameras_file;
  const PlantCameras cams = loadPlantCameras(c);
  ASSERT_TRUE(cams.enabled());
  ASSERT_EQ(cams.rig.cameras.size(), 2u);
  EXPECT_EQ(cams.rig.cameras[0].model.camera_id, "camera0");
  EXPECT_EQ(cams.rig.cameras[1].model.camera_id, "camera1");
  EXPECT_DOUBLE_EQ(cams.rig.frame_rate, 30.0);
  ASSERT_EQ(cams.geometry.size(), 1u);
  // deploy/config/devices/swimmer.yaml, as written there.
  const camera::DeviceGeometry& g = cams.geometry[0];
  EXPECT_DOUBLE_EQ(g.turns, 3.5);
  EXPECT_DOUBLE_EQ(g.helix_radius, 420e-6);
  EXPECT_DOUBLE_EQ(g.pitch, 1e-3);
  EXPECT_DOUBLE_EQ(g.filament_radius, 0.1e-3);
  EXPECT_DOUBLE_EQ(g.head_radius, 0.4726e-3);
  EXPECT_DOUBLE_EQ(g.head_offset, -2.25e-3);
}

TEST(PlantCameras, RenderGeometryFollowsTheDeviceSpec) {
  DeviceSpec s = loadDeviceSpec(configPath("devices/swimmer.yaml"));
  s.turns = 5.0;
  s.helix_radius = 0.6e-3;
  s.pitch = 0.8e-3;
  s.filament_radius = 0.05e-3;
  s.head_radius = 0.3e-3;
  s.head_offset = 2.5e-3;
  const camera::DeviceGeometry g = renderGeometry(s);
  EXPECT_DOUBLE_EQ(g.turns, 5.0);
  EXPECT_DOUBLE_EQ(g.helix_radius, 0.6e-3);
  EXPECT_DOUBLE_EQ(g.pitch, 0.8e-3);
  EXPECT_DOUBLE_EQ(g.filament_radius, 0.05e-3);
  EXPECT_DOUBLE_EQ(g.head_radius, 0.3e-3);
  EXPECT_DOUBLE_EQ(g.head_offset, 2.5e-3);
}

TEST(PlantCameras, AbsentKeyMeansNoCameras) {
  const PlantConfig c = loadPlantConfig(plantFile("plant_nocam.yaml", ""));
  EXPECT_TRUE(c.cameras_file.empty());
  const PlantCameras cams = loadPlantCameras(c);
  EXPECT_FALSE(cams.enabled());
  EXPECT_EQ(cams.geometry.size(), 1u);
}

TEST(PlantCameras, RigPathIsResolvedBesideThePlantFile) {
  rigFile("rig_beside.yaml", 60.0);
  const std::string p = plantFile("plant_beside.yaml", "cameras: rig_beside.yaml\n");
  const PlantCameras cams = loadPlantCameras(loadPlantConfig(p));
  ASSERT_TRUE(cams.enabled());
  EXPECT_EQ(cams.rig.cameras[0].model.camera_id, "cam_a");
  EXPECT_DOUBLE_EQ(cams.rig.frame_rate, 60.0);
}

TEST(PlantCameras, MissingRigFileIsAConfigErrorNamingTheKey) {
  const std::string p = plantFile("plant_missing_rig.yaml", "cameras: no_such_rig.yaml\n");
  try {
    loadPlantConfig(p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p), std::string::npos) << what;
    EXPECT_NE(what.find("cameras"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_rig.yaml"), std::string::npos) << what;
  }
}

TEST(PlantCameras, NonScalarKeyIsRejected) {
  EXPECT_THROW(loadPlantConfig(plantFile("plant_list_rig.yaml", "cameras: [a.yaml, b.yaml]\n")), ConfigError);
}

TEST(PlantCameras, FrameRateAboveOneFramePerIntegrationStepIsRejected) {
  rigFile("rig_120.yaml", 120.0);
  // 10 ms steps: at most 100 frames/s.
  const std::string p = plantFile("plant_slow_step.yaml",
                                  "integration: {step: 0.01}\npublish: {state_rate: 100}\ncameras: rig_120.yaml\n");
  const std::string what = errorOf(p);
  EXPECT_NE(what.find("frame_rate"), std::string::npos) << what;
  EXPECT_NE(what.find(p), std::string::npos) << what;
  rigFile("rig_100.yaml", 100.0);
  EXPECT_EQ(errorOf(plantFile("plant_slow_ok.yaml",
                              "integration: {step: 0.01}\npublish: {state_rate: 100}\ncameras: rig_100.yaml\n")),
            "");
}

TEST(PlantCameras, ImageLargerThanTheFrameMessageIsRejected) {
  rigFile("rig_big.yaml", 30.0, 1600, 1200);
  const std::string what = errorOf(plantFile("plant_big.yaml", "cameras: rig_big.yaml\n"));
  EXPECT_NE(what.find("1228800"), std::string::npos) << what;
  rigFile("rig_max.yaml", 30.0, 1280, 960);
  EXPECT_EQ(errorOf(plantFile("plant_max.yaml", "cameras: rig_max.yaml\n")), "");
}

TEST(PlantCameras, CameraIdLongerThanTheMessageBoundIsRejected) {
  rigFile("rig_long_id.yaml", 30.0, 640, 480, std::string(40, 'c'));
  const std::string what = errorOf(plantFile("plant_long_id.yaml", "cameras: rig_long_id.yaml\n"));
  EXPECT_NE(what.find("31 characters"), std::string::npos) << what;
}

TEST(PlantCameras, ErrorsOfTheRigFileNameBothFiles) {
  const std::string rig = writeTemp("rig_typo.yaml", "frame_rat: 30\ncameras: []\n");
  const std::string p = plantFile("plant_typo_rig.yaml", "cameras: rig_typo.yaml\n");
  const std::string what = errorOf(p);
  EXPECT_NE(what.find(p), std::string::npos) << what;
  EXPECT_NE(what.find(rig), std::string::npos) << what;
}

// The silhouette of the simulated swimmer in camera0 (noise off) has the size the device spec gives it. Pinhole
// scale at the vial centre: f / d = 8000 px / 0.25 m = 32 px/mm; the swimmer stands on its axis (world z = image
// up), so its image is 2 (r_h + r_f) wide and from the helix end (+n pitch / 2 + r_f) to the head's far side
// (|k| + r_m) tall.
TEST(PlantCameras, RenderedSilhouetteHasTheSizeOfTheSimulatedDevice) {
  const PlantConfig c = loadPlantConfig(configPath("plant.yaml"));
  const PlantCameras cams = loadPlantCameras(c);
  const camera::RigCamera& cam0 = cams.rig.cameras[0];
  ASSERT_EQ(cam0.model.camera_id, "camera0");
  auto extent = [&](const camera::DeviceGeometry& g, int& width, int& height) {
    camera::SilhouetteRenderer r(cam0.model, cams.rig.render, g, cam0.exposure_time);
    r.setNoise(false);
    std::vector<camera::DevicePlacement> d(1);
    d[0].orientation = PlantModel::initialOrientation(Vec3::UnitZ(), 0.0);
    d[0].geometry = &g;
    std::vector<uint8_t> img(static_cast<std::size_t>(cam0.model.width) * cam0.model.height);
    r.render(d, img.data());
    const double threshold = 0.5 * (cams.rig.render.background_level + cams.rig.render.silhouette_level);
    int umin = 1 << 30, umax = -1, vmin = 1 << 30, vmax = -1;
    for (int v = 0; v < cam0.model.height; ++v)
      for (int u = 0; u < cam0.model.width; ++u)
        if (img[static_cast<std::size_t>(v) * cam0.model.width + u] < threshold) {
          umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v), vmax = std::max(vmax, v);
        }
    width = umax - umin + 1;
    height = vmax - vmin + 1;
  };
  const DeviceSpec& s = c.devices[0].spec;
  const double px_per_m = 8000.0 / 0.25;
  int w = 0, h = 0;
  extent(cams.geometry[0], w, h);
  EXPECT_NEAR(w, 2 * (s.helix_radius + s.filament_radius) * px_per_m, 2.0);  // 33.3 px
  EXPECT_NEAR(h, (s.turns * s.pitch / 2 + s.filament_radius + std::abs(s.head_offset) + s.head_radius) * px_per_m,
              3.0);  // 146 px
  // A fatter helix in the spec gives a wider silhouette: the renderer follows the spec, not its own default.
  DeviceSpec fat = s;
  fat.helix_radius = 0.8e-3;
  const camera::DeviceGeometry g_fat = renderGeometry(fat);
  extent(g_fat, w, h);
  EXPECT_NEAR(w, 2 * (fat.helix_radius + fat.filament_radius) * px_per_m, 2.0);  // 57.6 px
  // A rolling sphere (issue 9) is drawn as a disc of its radius (the renderer's head at the centre).
  DeviceSpec sphere;
  sphere.type = DeviceType::kRollingSphere;
  sphere.device_id = "sphere1";
  sphere.sphere_radius = 1e-3;
  const camera::DeviceGeometry g_sphere = renderGeometry(sphere);
  EXPECT_NO_THROW(g_sphere.validate());
  EXPECT_DOUBLE_EQ(g_sphere.boundingRadius(), 1e-3);
  extent(g_sphere, w, h);
  EXPECT_NEAR(w, 2e-3 * px_per_m, 2.0);  // 64 px
  EXPECT_NEAR(h, 2e-3 * px_per_m, 2.0);
}

// The magnet bench (issue 9): plant_magnet.yaml names the stereo pair of cameras_magnet.yaml and the cameras draw
// the simulated sphere as a ball of its file's radius; at its start (resting below the magnet) each camera sees a
// disc of the area of its exact perspective outline.
TEST(PlantCameras, MagnetPlantRendersTheSphereInTheMagnetRig) {
  const PlantConfig c = loadPlantConfig(configPath("plant_magnet.yaml"));
  EXPECT_NE(c.cameras_file.find("deploy/config/cameras_magnet.yaml"), std::string::npos) << c.cameras_file;
  const PlantCameras cams = loadPlantCameras(c);
  ASSERT_TRUE(cams.enabled());
  ASSERT_EQ(cams.rig.cameras.size(), 2u);
  EXPECT_EQ(cams.rig.cameras[0].model.camera_id, "camera_left");
  EXPECT_EQ(cams.rig.cameras[1].model.camera_id, "camera_right");
  ASSERT_EQ(cams.geometry.size(), 1u);
  const camera::DeviceGeometry& g = cams.geometry[0];
  EXPECT_EQ(g.shape, camera::BodyShape::kSphere);
  EXPECT_DOUBLE_EQ(g.body_radius, 6.35e-3);
  for (const camera::RigCamera& rc : cams.rig.cameras) {
    camera::SilhouetteRenderer r(rc.model, cams.rig.render, g, rc.exposure_time);
    r.setNoise(false);
    std::vector<camera::DevicePlacement> d(1);
    d[0].position = c.devices[0].initial_position;
    d[0].geometry = &g;
    std::vector<uint8_t> img(static_cast<std::size_t>(rc.model.width) * rc.model.height);
    r.render(d, img.data());
    int dark = 0;
    for (uint8_t v : img) dark += v < 0.5 * (cams.rig.render.background_level + cams.rig.render.silhouette_level);
    camera::ConvexOutline outline;
    ASSERT_TRUE(outline.compute(rc.model, g, d[0].position, Eigen::Vector3d::UnitX()));
    EXPECT_NEAR(dark, outline.area(), 0.03 * outline.area()) << rc.model.camera_id;  // ~ 900 px^2
    EXPECT_GT(outline.area(), 500.0);
  }
}

}  // namespace
}  // namespace rotamag::plant

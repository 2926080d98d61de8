// Device files for the localization (issue 8): loadDeviceGeometry reads them through the one device-file reader in
// common/ (rotamag::loadDeviceFile, shared with the plant), so every shipped file loads, the geometry is the
// description's numbers, and a misspelt key or an unsupported type is the same error as for the plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rotamag/config/coil_config.h"
#include "rotamag/config/device_file.h"
#include "rotamag/camera/device_geometry.h"
#include "rotamag/vision/localization_config.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::ConfigError;

namespace {

std::string tmpDir() {
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/device_file";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = tmpDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string readText(const std::string& path) {
  std::ostringstream os;
  os << std::ifstream(path).rdbuf();
  return os.str();
}

std::vector<std::string> shippedDeviceFiles() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(rotamag::configPath("devices")))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// swimmer.yaml with the first `from` replaced by `to`; `line` gets the 1-based line of the change.
std::string swimmerWith(const std::string& from, const std::string& to, int& line) {
  std::string text = readText(rotamag::configPath("devices/swimmer.yaml"));
  const std::size_t at = text.find(from);
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), to);
  line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  return text;
}

}  // namespace

TEST(VisionDeviceFile, EveryShippedFileGivesTheDescriptionsGeometry) {
  const std::vector<std::string> files = shippedDeviceFiles();
  ASSERT_GE(files.size(), 4u);  // swimmer, swimmer_half, swimmer_measured, swimmer_measured_hz (+ rolling_sphere)
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const rotamag::DeviceDescription d = rotamag::loadDeviceFile(f);
    if (d.type == rotamag::DeviceType::kRollingSphere) {  // a ball of the file's radius (test_convex_outline.cpp)
      const DeviceGeometry g = loadDeviceGeometry(f);
      EXPECT_EQ(g.shape, BodyShape::kSphere);
      EXPECT_EQ(g.body_radius, d.sphere_radius);
      continue;
    }
    if (d.type == rotamag::DeviceType::kThreadedCapsule) {  // a capsule over the thread crests, end to end
      const DeviceGeometry g = loadDeviceGeometry(f);
      EXPECT_EQ(g.shape, BodyShape::kCapsule);
      EXPECT_EQ(g.body_radius, 0.5 * d.capsule_diameter);
      EXPECT_NEAR(g.body_length + 2 * g.body_radius, d.capsule_length, 1e-12);
      continue;
    }
    if (d.type == rotamag::DeviceType::kRollingCylinder) {  // seed ch.3: a flat-ended cylinder, end to end
      const DeviceGeometry g = loadDeviceGeometry(f);
      EXPECT_EQ(g.shape, BodyShape::kCapsule);
      EXPECT_EQ(g.body_radius, d.cylinder_radius);
      EXPECT_EQ(g.body_length, d.cylinder_length);
      continue;
    }
    const DeviceGeometry g = loadDeviceGeometry(f);
    EXPECT_NO_THROW(g.validate());
    EXPECT_EQ(g.turns, d.turns);
    EXPECT_EQ(g.helix_radius, d.helix_radius);
    EXPECT_EQ(g.pitch, d.pitch);
    EXPECT_EQ(g.filament_radius, d.filament_radius);
    EXPECT_EQ(g.head_radius, d.head_radius);
    EXPECT_EQ(g.head_offset, d.head_offset);
    const DeviceGeometry from_description = deviceGeometry(d);
    EXPECT_EQ(from_description.helix_radius, g.helix_radius);
    EXPECT_EQ(from_description.head_offset, g.head_offset);
  }
  // The seed swimmer's numbers (seed ch.2 sec.4.2, deploy/config/devices/swimmer.yaml).
  const DeviceGeometry g = loadDeviceGeometry(rotamag::configPath("devices/swimmer.yaml"));
  EXPECT_DOUBLE_EQ(g.turns, 3.5);
  EXPECT_DOUBLE_EQ(g.helix_radius, 420e-6);
  EXPECT_DOUBLE_EQ(g.pitch, 1e-3);
  EXPECT_DOUBLE_EQ(g.filament_radius, 0.1e-3);
  EXPECT_DOUBLE_EQ(g.head_radius, 0.4726e-3);
  EXPECT_DOUBLE_EQ(g.head_offset, -2.25e-3);
  const DeviceGeometry half = loadDeviceGeometry(rotamag::configPath("devices/swimmer_half.yaml"));
  EXPECT_DOUBLE_EQ(half.helix_radius, 210e-6);
  EXPECT_DOUBLE_EQ(half.head_offset, -1.125e-3);
}

TEST(VisionDeviceFile, MisspeltKeyIsTheCommonReadersErrorWithFileAndLine) {
  // Keys the localization does not use are checked as well (the plant's magnet block): a typo anywhere in the
  // file stops both processes with one message.
  struct Case {
    std::string from, to, key;
  };
  for (const Case& c : {Case{"  pitch:", "  ptich:", "helix.ptich"}, Case{"  offset:", "  ofset:", "head.ofset"},
                        Case{"  remanence:", "  remanance:", "magnet.remanance"}}) {
    SCOPED_TRACE(c.key);
    int line = 0;
    const std::string text = swimmerWith(c.from, c.to, line);
    ASSERT_FALSE(text.empty());
    const std::string p = writeFile("misspelt.yaml", text);
    const std::string e = errorOf([&] { loadDeviceGeometry(p); });
    const std::string prefix = p + ":" + std::to_string(line) + ": " + c.key + ": unknown key (allowed: ";
    EXPECT_EQ(e.rfind(prefix, 0), 0u) << e << "\nexpected to start with: " << prefix;
    EXPECT_EQ(errorOf([&] { rotamag::loadDeviceFile(p); }), e);
  }
}

TEST(VisionDeviceFile, LocalizationConfigReportsTheDeviceFilesError) {
  int line = 0;
  const std::string dev = writeFile("misspelt_for_localization.yaml", swimmerWith("  turns:", "  turn:", line));
  const std::string expected = errorOf([&] { rotamag::loadDeviceFile(dev); });
  ASSERT_NE(expected.find(dev + ":" + std::to_string(line) + ": helix.turn: unknown key"), std::string::npos)
      << expected;
  // The shipped localization.yaml pointed at that file instead of devices/swimmer.yaml.
  std::string cfg = readText(rotamag::configPath("localization.yaml"));
  const std::string shipped = "geometry: devices/swimmer.yaml";
  const std::size_t at = cfg.find(shipped);
  ASSERT_NE(at, std::string::npos);
  cfg.replace(at, shipped.size(), "geometry: " + dev);
  const std::string cameras = "cameras_file: cameras.yaml";  // relative to the shipped file: make it absolute
  const std::size_t cam_at = cfg.find(cameras);
  ASSERT_NE(cam_at, std::string::npos);
  cfg.replace(cam_at, cameras.size(), "cameras_file: " + rotamag::configPath("cameras.yaml"));
  const std::string loc = writeFile("localization.yaml", cfg);
  EXPECT_EQ(errorOf([&] { loadLocalizationConfig(loc); }), expected);
}

TEST(VisionDeviceFile, UnsupportedTypeIsAClearError) {
  // A type the registry does not know: refused, naming the accepted types (rolling_sphere and threaded_capsule
  // are, issue 9; rolling_cylinder, issue 10).
  for (const std::string type : {"soft_helix"}) {
    SCOPED_TRACE(type);
    const std::string p = writeFile("typed.yaml", "type: " + type + "\n" +
                                                      readText(rotamag::configPath("devices/swimmer.yaml")));
    const std::string e = errorOf([&] { loadDeviceGeometry(p); });
    EXPECT_EQ(e, p + ":1: type: unsupported device type '" + type + "' (accepted: helical_swimmer, rolling_sphere, threaded_capsule, rolling_cylinder)");
    EXPECT_EQ(errorOf([&] { rotamag::loadDeviceFile(p); }), e);
  }
  const std::string ok = writeFile("typed_ok.yaml", "type: helical_swimmer\n" +
                                                        readText(rotamag::configPath("devices/swimmer.yaml")));
  EXPECT_EQ(loadDeviceGeometry(ok).helix_radius, 420e-6);
}

TEST(VisionDeviceFile, GeometryOutsideTheCameraModelNamesTheFile) {
  // Valid for the plant, but 60 turns is beyond what the renderer and the estimator draw (DeviceGeometry::validate).
  int line = 0;
  const std::string p = writeFile("many_turns.yaml", swimmerWith("turns: 3.5", "turns: 60", line));
  EXPECT_NO_THROW(rotamag::loadDeviceFile(p));
  const std::string e = errorOf([&] { loadDeviceGeometry(p); });
  EXPECT_EQ(e.rfind(p + ": helix/head: ", 0), 0u) << e;
  EXPECT_NE(e.find("turns"), std::string::npos) << e;
}

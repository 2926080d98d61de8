// rotamag-bench --device (issue 8): the configuration copy flies the given device file under the plant's
// device ID, the localization sees its geometry, and nothing of the original folder changes.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "rotamag/bench/device_override.h"
#include "rotamag/bench/plant_override.h"
#include "rotamag/config/coil_config.h"

using namespace rotamag::bench;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("rotamag_device_override_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
}  // namespace

TEST(DeviceOverride, CopyFliesTheDeviceUnderThePlantsId) {
  const fs::path config = fs::path(ROTAMAG_BENCH_SOURCE_DIR) / "deploy" / "config";
  const fs::path out = scratch("copy");
  const std::string before = YAML::Dump(YAML::LoadFile((config / "plant.yaml").string()));
  const DeviceOverride d =
      writeDeviceOverride(config.string(), (config / "devices" / "swimmer_half.yaml").string(), out.string());
  EXPECT_EQ(d.config_dir, out.string());
  EXPECT_EQ(d.device_id, YAML::LoadFile((config / "devices" / "swimmer.yaml").string())["device_id"].as<std::string>());
  EXPECT_DOUBLE_EQ(d.field_magnitude,
                   YAML::LoadFile((config / "calibration" / "swimmer1.yaml").string())["field_magnitude"].as<double>());
  EXPECT_EQ(fs::path(d.calibration).parent_path(), out / "calibration");
  // The plant's first device is the half-size swimmer, renamed; the localization sees the same file.
  const YAML::Node plant = YAML::LoadFile(d.plant_config);
  const std::string file = plant["devices"][0]["file"].as<std::string>();
  const YAML::Node dev = YAML::LoadFile((out / file).string());
  const YAML::Node half = YAML::LoadFile((config / "devices" / "swimmer_half.yaml").string());
  EXPECT_EQ(dev["device_id"].as<std::string>(), d.device_id);
  EXPECT_DOUBLE_EQ(dev["helix"]["radius"].as<double>(), half["helix"]["radius"].as<double>());
  EXPECT_EQ(YAML::LoadFile((out / "localization.yaml").string())["devices"][0]["geometry"].as<std::string>(), file);
  // Everything else was copied (relative paths keep working) and the original is untouched.
  EXPECT_TRUE(fs::exists(out / "coils.yaml"));
  EXPECT_TRUE(fs::exists(out / "cameras.yaml"));
  EXPECT_EQ(YAML::Dump(YAML::LoadFile((config / "plant.yaml").string())), before);
  fs::remove_all(out);
}

TEST(DeviceOverride, MissingFilesAreClearErrors) {
  const fs::path config = fs::path(ROTAMAG_BENCH_SOURCE_DIR) / "deploy" / "config";
  const fs::path out = scratch("errors");
  EXPECT_THROW(writeDeviceOverride(config.string(), "/nonexistent/device.yaml", out.string()), PlantOverrideError);
  EXPECT_THROW(writeDeviceOverride("/nonexistent", (config / "devices" / "swimmer.yaml").string(), out.string()),
               PlantOverrideError);
  fs::remove_all(out);
}

#include "rotamag/bench/device_override.h"

#include <filesystem>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "rotamag/bench/plant_override.h"

namespace rotamag::bench {
namespace fs = std::filesystem;

namespace {

YAML::Node load(const fs::path& p) {
  try {
    return YAML::LoadFile(p.string());
  } catch (const YAML::Exception& e) {
    throw PlantOverrideError(p.string() + ": " + e.what());
  }
}

void save(const YAML::Node& n, const fs::path& p, const std::string& comment) {
  std::ofstream f(p);
  f << "# " << comment << "\n" << n << "\n";
  if (!f) throw PlantOverrideError(p.string() + ": cannot write");
}

YAML::Node firstDevice(const YAML::Node& root, const fs::path& file) {
  const YAML::Node devs = root["devices"];
  if (!devs || !devs.IsSequence() || devs.size() == 0) throw PlantOverrideError(file.string() + ": no 'devices' list");
  return devs[0];
}

}  // namespace

DeviceOverride writeDeviceOverride(const std::string& config_dir, const std::string& device_file,
                                   const std::string& out_config_dir) {
  const fs::path src(config_dir), dst(out_config_dir), dev_src(device_file);
  std::error_code ec;
  if (!fs::is_directory(src)) throw PlantOverrideError(config_dir + ": not a configuration folder");
  if (!fs::is_regular_file(dev_src)) throw PlantOverrideError(device_file + ": no such device file");
  fs::remove_all(dst, ec);
  fs::create_directories(dst, ec);
  fs::copy(src, dst, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
  if (ec) throw PlantOverrideError("cannot copy " + config_dir + " to " + out_config_dir + ": " + ec.message());

  DeviceOverride o;
  o.config_dir = dst.string();
  o.plant_config = (dst / "plant.yaml").string();

  // The ID the rest of the configuration uses: that of the plant's first device.
  YAML::Node plant = load(dst / "plant.yaml");
  YAML::Node plant_dev = firstDevice(plant, dst / "plant.yaml");
  if (!plant_dev["file"]) throw PlantOverrideError(o.plant_config + ": devices[0] has no 'file'");
  const YAML::Node original = load(dst / plant_dev["file"].as<std::string>());
  if (!original["device_id"]) throw PlantOverrideError("the plant's device file has no device_id");
  o.device_id = original["device_id"].as<std::string>();

  YAML::Node dev = load(dev_src);
  dev["device_id"] = o.device_id;
  const std::string dev_name = "devices/flown_" + dev_src.filename().string();
  save(dev, dst / dev_name, "rotamag-bench --device: " + fs::absolute(dev_src).string() + " as '" + o.device_id + "'");
  plant_dev["file"] = dev_name;
  save(plant, dst / "plant.yaml", "rotamag-bench --device: the plant flies " + dev_name);

  YAML::Node loc = load(dst / "localization.yaml");
  firstDevice(loc, dst / "localization.yaml")["geometry"] = dev_name;
  save(loc, dst / "localization.yaml", "rotamag-bench --device: geometry of " + dev_name);

  const YAML::Node planner = load(dst / "planner.yaml");
  const YAML::Node cal = firstDevice(planner, dst / "planner.yaml")["calibration"];
  if (!cal) throw PlantOverrideError(out_config_dir + "/planner.yaml: devices[0] has no 'calibration'");
  o.calibration = (dst / cal.as<std::string>()).string();
  const YAML::Node c = load(o.calibration);
  o.field_magnitude = c["field_magnitude"] ? c["field_magnitude"].as<double>() : 0.008;
  return o;
}

}  // namespace rotamag::bench

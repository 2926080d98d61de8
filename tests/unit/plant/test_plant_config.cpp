// plant.yaml and device-file loading and validation. Device files go through the one reader in common/
// (rotamag::loadDeviceFile, issue 8), which the localization shares: the PlantDeviceFile tests check that the plant
// and the localization read the same numbers and report the same errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plant_test_util.h"
#include "rotamag/config/device_file.h"
#include "rotamag/device/helical_swimmer.h"
#include "rotamag/camera/device_geometry.h"

namespace rotamag::plant {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string deviceFile() { return configPath("devices/swimmer.yaml"); }

std::string readText(const std::string& path) {
  std::ostringstream os;
  os << std::ifstream(path).rdbuf();
  return os.str();
}

// Every shipped device file (deploy/config/devices/*.yaml), sorted.
std::vector<std::string> shippedDeviceFiles() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(configPath("devices")))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The ConfigError message of f(), or "" when it does not throw.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(PlantConfig, ShippedFilesLoadWithSeedValues) {
  const PlantConfig c = loadPlantConfig(configPath("plant.yaml"));
  EXPECT_DOUBLE_EQ(c.fluid.viscosity, 2.5);
  EXPECT_DOUBLE_EQ(c.fluid.density, 1360.0);
  EXPECT_DOUBLE_EQ(c.gravity.z(), -9.80665);
  EXPECT_DOUBLE_EQ(c.integration.step, 1e-3);
  EXPECT_DOUBLE_EQ(c.publish.state_rate, 200.0);
  EXPECT_DOUBLE_EQ(c.amplifier.current_loop_bandwidth, 2000.0);
  ASSERT_EQ(c.devices.size(), 1u);
  const DeviceSpec& s = c.devices[0].spec;
  EXPECT_EQ(s.device_id, "swimmer1");
  EXPECT_DOUBLE_EQ(s.turns, 3.5);
  EXPECT_DOUBLE_EQ(s.helix_radius, 420e-6);
  EXPECT_DOUBLE_EQ(s.pitch, 1e-3);
  EXPECT_DOUBLE_EQ(s.head_offset, -2.25e-3);
  EXPECT_DOUBLE_EQ(s.mass, 8.9e-6);
  // N50 cylinder 0.75 mm x 1 mm: Br V / mu0, computed independently here.
  EXPECT_NEAR(s.moment, 1.43 * 3.14159265358979 * 0.375e-3 * 0.375e-3 * 1e-3 / 1.25663706212e-6, 1e-9);
  EXPECT_EQ(s.resistance_model, ResistanceModel::kRft);
  EXPECT_NEAR(c.devices[0].initial_axis.norm(), 1.0, 1e-15);
}

TEST(PlantConfig, CoilFileIsResolvedBesideThePlantFile) {
  const PlantConfig c = loadPlantConfig(configPath("plant.yaml"));
  ASSERT_FALSE(c.coils_file.empty());
  EXPECT_NE(c.coils_file.find("deploy/config/coils.yaml"), std::string::npos) << c.coils_file;
}

TEST(PlantConfig, UnknownKeyIsRejectedWithFileAndKey) {
  const std::string p = writeTemp("plant_unknown.yaml", "fluid: {viscosty: 2.5}\ndevices:\n  - file: " + deviceFile() + "\n");
  try {
    loadPlantConfig(p);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p), std::string::npos) << what;
    EXPECT_NE(what.find("fluid.viscosty"), std::string::npos) << what;
  }
}

TEST(PlantConfig, BadValuesAreRejected) {
  const std::string dev = "devices:\n  - file: " + deviceFile() + "\n";
  EXPECT_THROW(loadPlantConfig(writeTemp("p1.yaml", "fluid: {viscosity: -1}\n" + dev)), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p2.yaml", "gravity: [0, 0]\n" + dev)), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p3.yaml", "publish: {state_rate: 50}\n" + dev)), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p4.yaml", "integration: {step: .nan}\n" + dev)), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p5.yaml", "fluid: {viscosity: 2.5}\n")), ConfigError);  // no devices
  EXPECT_THROW(loadPlantConfig(writeTemp("p6.yaml", "devices:\n  - file: nowhere.yaml\n")), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p7.yaml", "devices: [\n")), ConfigError);  // syntax
  EXPECT_THROW(loadPlantConfig(writeTemp("p8.yaml", dev + "  - file: " + deviceFile() + "\n")), ConfigError);  // dup id
  EXPECT_THROW(loadPlantConfig(writeTemp("p9.yaml", "amplifier: {current_loop_bandwidth: 1}\n" + dev)), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p10.yaml", "amplifier: {command_timeout: -0.1}\n" + dev)), ConfigError);
  EXPECT_THROW(loadPlantConfig(writeTemp("p11.yaml", "amplifier: {command_timeout: .nan}\n" + dev)), ConfigError);
  EXPECT_DOUBLE_EQ(loadPlantConfig(writeTemp("p12.yaml", "amplifier: {command_timeout: 0.05}\n" + dev)).amplifier.command_timeout,
                   0.05);
}

TEST(PlantConfig, DeviceFileValidation) {
  const std::string good =
      "device_id: s\nhelix: {turns: 3.5, radius: 420e-6, pitch: 1e-3, filament_radius: 1e-4}\n"
      "head: {radius: 0.45e-3, offset: -2.25e-3}\nmagnet: {direction: [0, 0, 1], moment: 5e-4}\n"
      "mass: 8.9e-6\nvolume: 1e-9\n";
  EXPECT_NO_THROW(loadDeviceSpec(writeTemp("d0.yaml", good)));
  EXPECT_THROW(loadDeviceSpec(writeTemp("d1.yaml", good + "resistance_model: magic\n")), ConfigError);
  EXPECT_THROW(loadDeviceSpec(writeTemp("d2.yaml", good + "field_magnitude: 5e-3\n")), ConfigError);  // planner's
  EXPECT_THROW(loadDeviceSpec(writeTemp("d3.yaml", "device_id: s\n")), ConfigError);
  std::string no_moment = good;
  no_moment.replace(no_moment.find(", moment: 5e-4"), 14, "");
  EXPECT_THROW(loadDeviceSpec(writeTemp("d4.yaml", no_moment)), ConfigError);
}

TEST(PlantDeviceFile, EveryShippedFileLoadsForThePlantAndTheLocalizationWithTheSameNumbers) {
  const std::vector<std::string> files = shippedDeviceFiles();
  ASSERT_GE(files.size(), 5u);  // swimmer, swimmer_half, swimmer_measured, swimmer_measured_hz, rolling_sphere
  int swimmers = 0;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const DeviceSpec s = loadDeviceSpec(f);
    const DeviceDescription d = loadDeviceFile(f);
    if (s.type == DeviceType::kThreadedCapsule) {  // threaded_capsule.yaml: a capsule over the thread crests
      EXPECT_NO_THROW(device::makeDeviceModel(s, DeviceEnvironment{}));
      const camera::DeviceGeometry g = camera::loadDeviceGeometry(f);
      EXPECT_EQ(g.shape, camera::BodyShape::kCapsule);
      EXPECT_EQ(g.body_radius, 0.5 * s.capsule_diameter);
      EXPECT_NEAR(g.body_length + 2 * g.body_radius, s.capsule_length, 1e-12);
      continue;
    }
    if (s.type == DeviceType::kRollingSphere) {  // rolling_sphere.yaml: the localization sees a ball of its radius
      EXPECT_NO_THROW(device::makeDeviceModel(s, DeviceEnvironment{}));
      const camera::DeviceGeometry g = camera::loadDeviceGeometry(f);
      EXPECT_EQ(g.shape, camera::BodyShape::kSphere);
      EXPECT_EQ(g.body_radius, s.sphere_radius);
      continue;
    }
    if (s.type == DeviceType::kRollingCylinder) {  // rolling_n42/n52.yaml (ch.3): a flat-ended cylinder
      EXPECT_NO_THROW(device::makeDeviceModel(s, DeviceEnvironment{}));
      const camera::DeviceGeometry g = camera::loadDeviceGeometry(f);
      EXPECT_EQ(g.shape, camera::BodyShape::kCapsule);
      EXPECT_EQ(g.body_radius, s.cylinder_radius);
      EXPECT_EQ(g.body_length, s.cylinder_length);
      continue;
    }
    ++swimmers;
    EXPECT_EQ(s.type, DeviceType::kHelicalSwimmer);  // no `type:` in the swimmer files: the default
    EXPECT_EQ(s.device_id, d.device_id);
    EXPECT_EQ(s.source_file, f);
    EXPECT_EQ(s.moment, d.moment);
    EXPECT_EQ(s.resistance_model, d.resistance_model);
    // The geometry the localization gets is the plant's, number for number.
    const camera::DeviceGeometry g = camera::loadDeviceGeometry(f);
    EXPECT_EQ(g.turns, s.turns);
    EXPECT_EQ(g.helix_radius, s.helix_radius);
    EXPECT_EQ(g.pitch, s.pitch);
    EXPECT_EQ(g.filament_radius, s.filament_radius);
    EXPECT_EQ(g.head_radius, s.head_radius);
    EXPECT_EQ(g.head_offset, s.head_offset);
    EXPECT_NO_THROW(device::HelicalSwimmerModel::make(s, FluidConfig{}, Vec3(0, 0, -kStandardGravity)));
  }
  EXPECT_GE(swimmers, 4);
}

TEST(PlantDeviceFile, ExplicitHelicalSwimmerTypeIsTheDefault) {
  const std::string p = writeTemp("dev_typed.yaml", "type: helical_swimmer\n" + readText(deviceFile()));
  const DeviceSpec typed = loadDeviceSpec(p);
  const DeviceSpec plain = loadDeviceSpec(deviceFile());
  EXPECT_EQ(typed.type, DeviceType::kHelicalSwimmer);
  EXPECT_EQ(typed.device_id, plain.device_id);
  EXPECT_EQ(typed.moment, plain.moment);
  EXPECT_EQ(std::string(deviceTypeName(typed.type)), "helical_swimmer");
  EXPECT_EQ(acceptedDeviceTypes(),
            (std::vector<std::string>{"helical_swimmer", "rolling_sphere", "threaded_capsule", "rolling_cylinder"}));
}

TEST(PlantDeviceFile, MisspeltKeyIsTheSameErrorForThePlantAndTheLocalization) {
  // swimmer.yaml with helix.filament_radius misspelt, and (second file) center_of_mass_offset misspelt.
  struct Case {
    std::string from, to, key;
  };
  for (const Case& c : {Case{"  filament_radius:", "  filament_raduis:", "helix.filament_raduis"},
                        Case{"center_of_mass_offset:", "center_of_mass_ofset:", "center_of_mass_ofset"}}) {
    SCOPED_TRACE(c.key);
    std::string text = readText(deviceFile());
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, c.from.size(), c.to);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    const std::string p = writeTemp("dev_misspelt.yaml", text);

    const std::string plant_error = errorOf([&] { loadDeviceSpec(p); });
    const std::string vision_error = errorOf([&] { camera::loadDeviceGeometry(p); });
    const std::string prefix = p + ":" + std::to_string(line) + ": " + c.key + ": unknown key (allowed: ";
    EXPECT_EQ(plant_error.rfind(prefix, 0), 0u) << plant_error << "\nexpected to start with: " << prefix;
    EXPECT_EQ(vision_error, plant_error);
    // Through plant.yaml too.
    const std::string plant_yaml = writeTemp("plant_misspelt_device.yaml", "devices:\n  - file: " + p + "\n");
    EXPECT_EQ(errorOf([&] { loadPlantConfig(plant_yaml); }), plant_error);
  }
}

TEST(PlantDeviceFile, UnsupportedTypeIsAClearError) {
  // A type the registry does not know is refused up front, naming the accepted types (rolling_cylinder, seed ch.3,
  // is registered since issue 10).
  const std::string p = writeTemp("dev_cylinder.yaml", "device_id: cylinder1\ntype: soft_helix\n");
  const std::string e = errorOf([&] { loadDeviceSpec(p); });
  EXPECT_EQ(e, p + ":2: type: unsupported device type 'soft_helix' (accepted: helical_swimmer, rolling_sphere, "
               "threaded_capsule, rolling_cylinder)");
  EXPECT_EQ(errorOf([&] { camera::loadDeviceGeometry(p); }), e);
  // rolling_sphere (issue 9) loads for the plant and, as a ball of its radius, for the localization.
  const std::string sphere = configPath("devices/rolling_sphere.yaml");
  EXPECT_EQ(loadDeviceSpec(sphere).type, DeviceType::kRollingSphere);
  EXPECT_EQ(camera::loadDeviceGeometry(sphere).shape, camera::BodyShape::kSphere);
  // Not a name at all.
  EXPECT_NE(errorOf([&] { loadDeviceSpec(writeTemp("dev_type_list.yaml", "type: [a]\n")); }).find("type: "),
            std::string::npos);
}

TEST(PlantConfig, MeasuredModelOverridesA11A22B11AndKeepsTheRest) {
  PlantConfig cfg = testing::seedPlant();
  DeviceSpec spec = cfg.devices[0].spec;
  const device::HelicalSwimmerModel rft = device::HelicalSwimmerModel::make(spec, cfg.fluid, cfg.gravity);
  spec.resistance_model = ResistanceModel::kMeasured;
  const device::HelicalSwimmerModel meas = device::HelicalSwimmerModel::make(spec, cfg.fluid, cfg.gravity);
  EXPECT_DOUBLE_EQ(meas.resistance.A(0, 0), 0.42);
  EXPECT_DOUBLE_EQ(meas.resistance.A(1, 1), 4.4);
  EXPECT_DOUBLE_EQ(meas.resistance.A(2, 2), 4.4);
  EXPECT_DOUBLE_EQ(meas.resistance.B(0, 0), -3.9e-5);
  EXPECT_DOUBLE_EQ(meas.resistance.C(0, 0), rft.resistance.C(0, 0));
  EXPECT_DOUBLE_EQ(meas.resistance.B(1, 2), rft.resistance.B(1, 2));
  // Seed sec.4.3: d11 = 2.4, d22 = 0.23, e11 = 9.3e-5.
  const HelicalMobility m = meas.helicalMobility();
  EXPECT_NEAR(m.d11, 2.4, 0.02);
  EXPECT_NEAR(m.d22, 0.23, 0.005);
  EXPECT_NEAR(m.e11, 9.3e-5, 0.05e-5);
  // Mobility is the inverse of the resistance.
  EXPECT_LT((meas.mobility6 * meas.resistance6 - Mat6::Identity()).norm(), 1e-9);

  // Measured entries scale with viscosity (sec.4.4).
  FluidConfig thin = cfg.fluid;
  thin.viscosity = 1.25;
  EXPECT_NEAR(device::HelicalSwimmerModel::make(spec, thin, cfg.gravity).resistance.A(0, 0), 0.21, 1e-12);
}

TEST(PlantConfig, MeasuredModelThatIsNotPositiveDefiniteIsRejected) {
  PlantConfig cfg = testing::seedPlant();
  DeviceSpec spec = cfg.devices[0].spec;
  spec.resistance_model = ResistanceModel::kMeasured;
  // b11^2 > a11 c11 makes the axial 2x2 block of eq 1 indefinite: a swimmer that gains energy.
  const device::HelicalSwimmerModel rft = device::HelicalSwimmerModel::make(cfg.devices[0].spec, cfg.fluid, cfg.gravity);
  spec.measured.b11 = -2.0 * std::sqrt(spec.measured.a11 * rft.resistance.C(0, 0));
  EXPECT_THROW(device::HelicalSwimmerModel::make(spec, cfg.fluid, cfg.gravity), ConfigError);
}

}  // namespace
}  // namespace rotamag::plant

// drive.yaml loading and validation; the comedi port's error when the device cannot be opened.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/drive/drive_config.h"
#include "rotamag/drive/drive_controller.h"
#ifdef ROTAMAG_HAVE_COMEDI
#include "rotamag/drive/comedi_coil_port.h"
#endif

namespace rotamag::drive {
namespace {

class TempYaml {
 public:
  explicit TempYaml(const std::string& text) {
    char name[] = "/tmp/rotamag_drive_cfg_XXXXXX";
    const int fd = mkstemp(name);
    if (fd >= 0) close(fd);
    path_ = name;
    std::ofstream(path_) << text;
  }
  ~TempYaml() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string loadError(const std::string& text) {
  TempYaml f(text);
  try {
    loadDriveConfig(f.path());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The shipped deploy/config/drive.yaml loads, and its values are the ones the documentation promises.
TEST(DriveConfig, ShippedFileLoads) {
  const DriveConfig c = loadDriveConfig(configPath("drive.yaml"));
  EXPECT_EQ(c.port, "sim");
  EXPECT_DOUBLE_EQ(c.rate_hz, 1000);
  EXPECT_DOUBLE_EQ(c.watchdog_timeout, 0.08);
  EXPECT_DOUBLE_EQ(c.ramp_down_rate, 0.6);
  EXPECT_NEAR(c.max_omega, 2 * kPi * 30, 1e-6);
  EXPECT_DOUBLE_EQ(c.max_field, 0.012);
  EXPECT_NEAR(c.max_axis_rate, kPi / 2, 1e-6);
  EXPECT_EQ(c.comedi.device, "/dev/comedi0");
  EXPECT_EQ(c.comedi.subdevice, -1);
  EXPECT_EQ(c.comedi.channels, (std::array<int, 3>{0, 1, 2}));
  // And it works with the shipped coil configuration.
  const CoilConfig coils = loadCoilConfig(configPath("coils.yaml"));
  EXPECT_NO_THROW(makeDriveAllocator(coils, c));
}

TEST(DriveConfig, EmptyFileGivesDefaults) {
  TempYaml f("");
  const DriveConfig c = loadDriveConfig(f.path());
  EXPECT_EQ(c.port, "sim");
  EXPECT_DOUBLE_EQ(c.rate_hz, DriveConfig{}.rate_hz);
}

TEST(DriveConfig, ErrorsNameFileLineAndKey) {
  std::string e = loadError("port: sim\nrate_hz: fast\n");
  EXPECT_NE(e.find(":2: rate_hz"), std::string::npos) << e;
  e = loadError("port: usb\n");
  EXPECT_NE(e.find("port: must be sim or comedi"), std::string::npos) << e;
  e = loadError("watchdog_timeout: -1\n");
  EXPECT_NE(e.find("watchdog_timeout"), std::string::npos) << e;
  e = loadError("max_field: 12\n");
  EXPECT_NE(e.find("max_field"), std::string::npos) << e;
  e = loadError("max_feild: 0.01\n");
  EXPECT_NE(e.find("max_feild: unknown key"), std::string::npos) << e;
  e = loadError("comedi:\n  channels: [0, 1]\n");
  EXPECT_NE(e.find("comedi.channels: must be a list of 3"), std::string::npos) << e;
  e = loadError("comedi:\n  channels: [0, 1, 1]\n");
  EXPECT_NE(e.find("three different channels"), std::string::npos) << e;
  e = loadError("comedi:\n  volts_per_amp: [1, 0, 1]\n");
  EXPECT_NE(e.find("comedi.volts_per_amp[1]"), std::string::npos) << e;
  e = loadError("ramp_down_rate: .nan\n");
  EXPECT_NE(e.find("ramp_down_rate: must be finite"), std::string::npos) << e;
  e = loadError("start_enabled: maybe\n");
  EXPECT_NE(e.find("start_enabled"), std::string::npos) << e;
  e = loadError("[1, 2]\n");
  EXPECT_NE(e.find("must be a map"), std::string::npos) << e;
  EXPECT_THROW(loadDriveConfig("/nonexistent/drive.yaml"), ConfigError);
}

#ifdef ROTAMAG_HAVE_COMEDI
TEST(ComediCoilPort, MissingDeviceGivesClearError) {
  ComediPortConfig cfg;
  cfg.device = "/dev/rotamag_no_such_comedi";
  try {
    ComediCoilPort port(cfg, defaultCoilConfig().channelLimits());
    FAIL() << "opened a device that does not exist";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/dev/rotamag_no_such_comedi"), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  }
}
#endif

}  // namespace
}  // namespace rotamag::drive

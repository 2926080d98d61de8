// The coil drive's read-back: the comedi current-monitor conversion (raw code -> A, without hardware), its
// configuration (comedi.measure in drive.yaml), and measured currents surfacing in the drive's status.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <tuple>
#include <unistd.h>

#include "behaviour_config.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/drive/analog_input.h"
#include "rotamag/drive/drive_config.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive/recording_coil_port.h"
#ifdef ROTAMAG_HAVE_COMEDI
#include <comedilib.h>
#endif

namespace rotamag::drive {
namespace {

using testing::behaviourConfig;

AnalogInputScale twelveBit() {
  AnalogInputScale s;
  s.min_volts = -10;
  s.max_volts = 10;
  s.maxdata = 4095;
  s.amps_per_volt = 0.8;
  s.offset_volts = 0;
  return s;
}

TEST(ComediInput, RawToAmpsIsLinearInTheRange) {
  const AnalogInputScale s = twelveBit();
  const CurrentReading mid = rawToAmps(2048, s);
  EXPECT_FALSE(mid.out_of_range);
  EXPECT_NEAR(mid.amps, 0.8 * (-10 + 20.0 * 2048 / 4095), 1e-12);
  // Every step of one code is (max - min) / maxdata volts.
  for (uint32_t raw = 1; raw < 4094; raw += 97) {
    const double step = rawToAmps(raw + 1, s).amps - rawToAmps(raw, s).amps;
    ASSERT_NEAR(step, 0.8 * 20.0 / 4095, 1e-12);
  }
  EXPECT_NEAR(rawToAmps(1, s).amps, 0.8 * (-10 + 20.0 / 4095), 1e-12);
}

TEST(ComediInput, RangeEndsAreFlaggedNotTrusted) {
  const AnalogInputScale s = twelveBit();
  const CurrentReading lo = rawToAmps(0, s), hi = rawToAmps(4095, s), past = rawToAmps(70000, s);
  EXPECT_TRUE(lo.out_of_range);
  EXPECT_TRUE(hi.out_of_range);
  EXPECT_TRUE(past.out_of_range);
  EXPECT_DOUBLE_EQ(lo.amps, -8.0);
  EXPECT_DOUBLE_EQ(hi.amps, 8.0);
  EXPECT_DOUBLE_EQ(past.amps, 8.0);  // clamped to the range end, and flagged
  EXPECT_FALSE(rawToAmps(1, s).out_of_range);
  EXPECT_FALSE(rawToAmps(4094, s).out_of_range);
  AnalogInputScale none = s;
  none.maxdata = 0;
  EXPECT_TRUE(std::isnan(rawToAmps(10, none).amps));
  EXPECT_TRUE(rawToAmps(10, none).out_of_range);
}

TEST(ComediInput, OffsetAndGainIncludingAnInvertedMonitor) {
  AnalogInputScale s = twelveBit();
  s.min_volts = 0;
  s.max_volts = 5;
  s.offset_volts = 2.5;  // a unipolar monitor centred at 2.5 V
  s.amps_per_volt = -4.0;  // wired inverted
  const double v = 5.0 * 3000 / 4095;
  EXPECT_NEAR(rawToAmps(3000, s).amps, -4.0 * (v - 2.5), 1e-12);
  const std::array<double, 2> span = measurableAmps(s);
  EXPECT_DOUBLE_EQ(span[0], -10.0);
  EXPECT_DOUBLE_EQ(span[1], 10.0);
  EXPECT_DOUBLE_EQ(measurableAmps(twelveBit())[1], 8.0);
}

#ifdef ROTAMAG_HAVE_COMEDI
// The volts are comedilib's own conversion for a linear range (comedi_to_phys needs no device).
TEST(ComediInput, VoltsMatchComediToPhys) {
  comedi_set_global_oor_behavior(COMEDI_OOR_NUMBER);
  for (const auto& [lo, hi, maxdata] : {std::tuple{-10.0, 10.0, 65535u}, std::tuple{0.0, 5.0, 4095u},
                                         std::tuple{-0.5, 0.5, 65535u}}) {
    comedi_range r{lo, hi, UNIT_volt};
    AnalogInputScale s{lo, hi, maxdata, 1.0, 0.0};
    for (lsampl_t raw : {0u, 1u, maxdata / 3, maxdata / 2, maxdata - 1, maxdata}) {
      ASSERT_NEAR(rawToAmps(raw, s).amps, comedi_to_phys(raw, &r, maxdata), 1e-12) << raw << " of " << maxdata;
    }
  }
}
#endif

class TempYaml {
 public:
  explicit TempYaml(const std::string& text) {
    char name[] = "/tmp/rotamag_drive_measure_XXXXXX";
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

TEST(DriveConfig, MeasureSectionIsOptionalAndOffByDefault) {
  EXPECT_FALSE(DriveConfig{}.comedi.measure.enabled);
  EXPECT_FALSE(loadDriveConfig(configPath("drive.yaml")).comedi.measure.enabled);
  TempYaml f(
      "state_rate_hz: 100\n"
      "comedi:\n"
      "  measure:\n"
      "    enabled: true\n"
      "    subdevice: 0\n"
      "    channels: [4, 5, 6]\n"
      "    range: -1\n"
      "    voltage_range: [-5, 5]\n"
      "    aref: diff\n"
      "    amps_per_volt: [2, 2, -2]\n"
      "    offset_volts: [0.01, 0, -0.02]\n"
      "    settle_ns: 2000\n");
  const DriveConfig c = loadDriveConfig(f.path());
  const ComediMeasureConfig& m = c.comedi.measure;
  EXPECT_DOUBLE_EQ(c.state_rate_hz, 100);
  EXPECT_TRUE(m.enabled);
  EXPECT_EQ(m.subdevice, 0);
  EXPECT_EQ(m.channels, (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(m.range, -1);
  EXPECT_EQ(m.voltage_range, (std::array<double, 2>{-5, 5}));
  EXPECT_EQ(m.aref, "diff");
  EXPECT_EQ(m.amps_per_volt, (std::array<double, 3>{2, 2, -2}));
  EXPECT_DOUBLE_EQ(m.offset_volts[2], -0.02);
  EXPECT_EQ(m.settle_ns, 2000);
}

TEST(DriveConfig, MeasureErrorsNameTheKey) {
  auto has = [](const std::string& e, const std::string& what) {
    return e.find(what) != std::string::npos;
  };
  std::string e = loadError("comedi:\n  measure:\n    aref: floating\n");
  EXPECT_TRUE(has(e, "comedi.measure.aref")) << e;
  e = loadError("comedi:\n  measure:\n    channels: [1, 1, 2]\n");
  EXPECT_TRUE(has(e, "comedi.measure.channels")) << e;
  e = loadError("comedi:\n  measure:\n    amps_per_volt: [1, 0, 1]\n");
  EXPECT_TRUE(has(e, "comedi.measure.amps_per_volt[1]")) << e;
  e = loadError("comedi:\n  measure:\n    offset_volts: [0, 0, 3]\n");
  EXPECT_TRUE(has(e, "comedi.measure.offset_volts[2]")) << e;
  e = loadError("comedi:\n  measure:\n    gain: 1\n");
  EXPECT_TRUE(has(e, "gain")) << e;
  e = loadError("comedi:\n  measure:\n    voltage_range: [5, -5]\n");
  EXPECT_TRUE(has(e, "comedi.measure.voltage_range")) << e;
  e = loadError("rate_hz: 100\nstate_rate_hz: 200\n");
  EXPECT_TRUE(has(e, "state_rate_hz")) << e;
}

// A port that measures: the drive's status carries its currents (what rotamag/coil/state publishes), apart
// from the commanded ones; a port that does not leaves currents_measured false.
TEST(DriveController, MeasuredCurrentsSurfaceInTheStatus) {
  const CoilConfig coils = defaultCoilConfig();
  const DriveConfig cfg = behaviourConfig();
  const FieldAllocator allocator = makeDriveAllocator(coils, cfg);
  FieldSetpoint sp;
  sp.axis = Vec3(0.2, 0.3, 1).normalized();
  sp.angular_velocity = 30;
  sp.magnitude = 0.006;

  RecordingCoilPort plain;
  DriveController blind(cfg, allocator, plain);
  EXPECT_FALSE(blind.measures());
  blind.applySetpoint(sp, 0);
  for (int k = 1; k <= 300; ++k) blind.tick(k * 1e-3);
  EXPECT_FALSE(blind.status().currents_measured);
  EXPECT_GT(blind.status().currents.norm(), 0.5);

  RecordingCoilPort port;
  port.playMeasurement(Vec3(NAN, NAN, NAN));  // echo the command
  DriveController drive(cfg, allocator, port);
  EXPECT_TRUE(drive.measures());
  drive.applySetpoint(sp, 0);
  for (int k = 1; k <= 300; ++k) drive.tick(k * 1e-3);
  EXPECT_TRUE(drive.status().currents_measured);
  EXPECT_EQ(drive.status().measured_currents, drive.status().currents);
  EXPECT_NEAR(drive.status().measured_at, 0.3, 1e-12);
  EXPECT_EQ(port.reads(), 300u);
  // The same commands as the port that does not measure: reading back changes no output.
  EXPECT_EQ(port.last().currents, plain.last().currents);

  port.playMeasurement(Vec3(1.0, -2.0, 0.5), 0b100);
  drive.tick(0.301);
  EXPECT_EQ(drive.status().measured_currents, Vec3(1.0, -2.0, 0.5));
  EXPECT_EQ(drive.status().measured_out_of_range, 0b100u);
  port.failNextRead(3);
  for (int k = 0; k < 3; ++k) drive.tick(0.302 + k * 1e-3);
  EXPECT_FALSE(drive.status().currents_measured);
  EXPECT_EQ(drive.status().read_errors, 3u);
  EXPECT_EQ(drive.mode(), DriveMode::kRunning);
  std::vector<DriveEvent> events;
  drive.takeEvents(events);
  int measurement_events = 0;
  for (const auto& e : events) measurement_events += e.kind == DriveEvent::Kind::kMeasurement;
  EXPECT_EQ(measurement_events, 2);  // current 2 at the end of the range; the failed reads, once
}

}  // namespace
}  // namespace rotamag::drive

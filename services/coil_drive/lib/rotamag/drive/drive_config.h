#pragma once
// Coil-current drive configuration (deploy/config/drive.yaml), validated on load: errors name the file, the
// line, the key and the reason, and are thrown as rotamag::ConfigError.
#include <array>
#include <string>
#include "rotamag/control/rotating_field.h"
#include "rotamag/drive/setpoint.h"
#include "rotamag/drive_core/drive_core.h"

namespace rotamag::drive {

// comedilib analog input of the amplifiers' current monitors (optional, off by default): the drive then
// publishes the measured currents on rotamag/coil/state. current = amps_per_volt * (V - offset_volts).
struct ComediMeasureConfig {
  bool enabled = false;
  int subdevice = -1;                          // -1: the first analog-input subdevice
  std::array<int, 3> channels{0, 1, 2};        // AI channel of coil channel x, y, z
  int range = 0;                               // range index; -1: comedi_find_range over voltage_range
  std::array<double, 2> voltage_range{-10.0, 10.0};  // [V] wanted input range (used when range = -1)
  std::string aref = "ground";                 // ground | common | diff (how the monitor outputs are wired)
  std::array<double, 3> amps_per_volt{0.8, 0.8, 0.8};  // [A/V] current-monitor gain: calibrate per amplifier
  std::array<double, 3> offset_volts{0.0, 0.0, 0.0};   // [V] monitor output at 0 A
  int settle_ns = 0;                           // > 0: comedi_data_read_delayed (multiplexer settling) [ns]
};

// comedilib analog output (the seed drove its three S16A8 amplifiers from a Sensoray 626, seed ch.2 sec.4.1).
struct ComediPortConfig {
  std::string device = "/dev/comedi0";
  int subdevice = -1;                          // -1: the first analog-output subdevice
  std::array<int, 3> channels{0, 1, 2};        // DAQ channel of coil channel x, y, z
  int range = 0;                               // range index; -1: comedi_find_range over voltage_range
  std::array<double, 2> voltage_range{-10.0, 10.0};  // [V] wanted output range (used when range = -1)
  std::array<double, 3> volts_per_amp{1.25, 1.25, 1.25};  // [V/A] amplifier command gain (S16A8: 10 V = 8 A)
  std::array<double, 3> offset_volts{0.0, 0.0, 0.0};       // [V] output at 0 A (amplifier offset trim)
  ComediMeasureConfig measure;                 // read-back of the currents (optional)
};

struct DriveConfig {
  std::string port = "sim";          // sim | comedi
  double rate_hz = 1000;             // loop rate
  double status_rate_hz = 50;        // rotamag/drive/status rate
  double state_rate_hz = 200;        // rotamag/coil/state rate, published only when the port measures
  double watchdog_timeout = 0.08;    // [s] no valid setpoint for this long -> ramp to zero (4 setpoint periods)
  double ramp_down_rate = 0.6;       // [T/s] watchdog / disable ramp (12 mT in 20 ms)
  double shutdown_ramp_time = 0.2;   // [s] SIGINT/SIGTERM: ramp to zero within this time
  double max_axis_rate = kPi / 2;    // [rad/s]
  double max_omega_accel = 2 * kPi * 60;  // [rad/s^2]
  double max_magnitude_rate = 0.02;  // [T/s]
  double max_phase_rate = kPi;       // [rad/s] slew of a phase reference
  double hold_below_omega = 0;       // [rad/s] axis hold below this |Omega| (RotatingFieldLimits); 0 = off
  double hold_swing_amplitude = 0.6; // [rad]
  double hold_swing_frequency = 2.0; // [Hz]
  double max_omega = 2 * kPi * 30;   // [rad/s] setpoints above are rejected
  double max_field = 0.012;          // [T] setpoints above are rejected
  double allocation_margin = 0.98;   // fraction of the current/voltage limits the allocator may use
  bool start_enabled = true;         // false: the drive waits for DriveControl enable
  // Streamed output (docs/drive.md "Streamed output"), with a port that plays schedules (the sim port): every
  // command carries the next stream_horizon of samples at the loop rate; past them the amplifiers ramp to 0 A
  // over safe_ramp_time. stream_horizon 0 = plain commands.
  double stream_horizon = 0.12;      // [s] a drive stall shorter than this changes nothing
  double safe_ramp_time = 0.02;      // [s]
  ComediPortConfig comedi;

  DriveCoreConfig coreConfig() const;
  RotatingFieldLimits synthesisLimits() const;
  SetpointLimits setpointLimits() const;
};

// Throws rotamag::ConfigError if a value is out of range (names the key).
void validate(const DriveConfig& cfg, const std::string& source = "drive config");

DriveConfig loadDriveConfig(const std::string& path);

}  // namespace rotamag::drive

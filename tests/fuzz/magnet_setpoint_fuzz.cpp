// Fuzz target: the motor drive's magnet-setpoint validation (services/motor_drive MotorAllocator::validate
// inside the drive's validation frame, MotorDrive::applySetpoint; MagnetSetpoint is the DDS-free mirror of
// idl/magnet.idl MagnetSetpoint, speed_law an enum byte with out-of-range values). Bytes -> a stream of setpoints
// around the shipped motor_drive.yaml workspace (NaN, +-inf, huge, non-unit axes, law on/off, device positions,
// enable on/off, operator enable/disable, ticks between them) into the real drive on a recording port; then:
//   rejected -> not accepted, with a non-empty reason;
//   whatever was accepted -> the drive never faults, and every command the arm and motor get is finite, a unit
//   holder orientation, a spin rate within max_spin_rate.
#include "fuzz_support.h"
#include "rotamag/config/coil_config.h"  // configPath
#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/recording_motor_port.h"

using namespace rotamag;
using namespace rotamag::motor;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const MotorDriveConfig config = loadMotorDriveConfig(configPath("motor_drive.yaml"));
  fuzz::ByteReader in(data, size);
  RecordingMotorPort port(config.retract_position);
  MotorDrive drive(config, port);
  double now = 0;
  auto tick = [&] {
    drive.tick(now);
    now += 1.0 / config.rate_hz;
    fuzz::fuzzCheck(drive.mode() != drive::DriveMode::kFault, "accepted setpoints faulted the motor drive");
    const MagnetCommandData& c = port.last().cmd;
    fuzz::fuzzCheck(c.position.allFinite() && c.velocity.allFinite() && c.orientation.coeffs().allFinite() &&
                        std::isfinite(c.spin_angle) && std::isfinite(c.spin_rate),
                    "a non-finite motor command");
    fuzz::fuzzCheck(std::abs(c.orientation.norm() - 1) < 1e-6, "holder orientation not a unit quaternion");
    fuzz::fuzzCheck(std::abs(c.spin_rate) <= config.max_spin_rate * (1 + 1e-9),
                    "spin rate " + std::to_string(c.spin_rate) + " above max_spin_rate");
  };
  tick();
  const Vec3 centre = 0.5 * (config.workspace_min + config.workspace_max);
  const double span = (config.workspace_max - config.workspace_min).maxCoeff();
  for (int k = 0; k < 8 && in.remaining() > 0; ++k) {
    const uint8_t op = in.byte();
    if (op % 16 == 0) {
      drive.applyControl(in.boolean(), "fuzz", now);
      continue;
    }
    MagnetSetpoint sp;
    sp.device_id = in.text(40);
    sp.position = centre + in.vec3(span);
    sp.rotation_axis = in.axis();
    sp.angular_velocity = in.number(config.max_spin_rate);
    sp.speed_law = in.byte() % 4;  // 0, 1 valid; 2, 3 out of range
    sp.device_position_valid = in.boolean();
    sp.device_position = in.vec3(span);
    sp.enable = in.byte() % 4 != 0;
    const drive::SetpointResult r = drive.applySetpoint(sp, now);
    fuzz::fuzzCheck(r.accepted || !r.reason.empty(), "a rejection without a reason");
    const int ticks = 1 + in.byte() % 64;
    for (int t = 0; t < ticks; ++t) tick();
  }
  return 0;
}

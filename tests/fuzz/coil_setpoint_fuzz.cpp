// Fuzz target: the coil drive's setpoint validation (services/coil_drive validateSetpoint inside the drive's
// validation frame, DriveController::applySetpoint; FieldSetpoint is the DDS-free mirror of idl/coil.idl
// RotatingFieldSetpoint, field for field). Bytes -> a stream of setpoints (NaN, +-inf, huge, denormal axes and
// rates, over-long device ids, enable on/off, operator enable/disable, ticks between them) into the real drive
// on the shipped drive.yaml and coils.yaml; then:
//   rejected -> not accepted, with a non-empty reason;
//   whatever was accepted -> the drive never faults (a fault = a non-finite allocator output), and every command
//   the amplifiers get is finite and within max_current (ARCHITECTURE: bad input never reaches an amplifier).
#include "fuzz_support.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/drive/drive_controller.h"
#include "rotamag/drive/recording_coil_port.h"

using namespace rotamag;
using namespace rotamag::drive;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const DriveConfig config = loadDriveConfig(configPath("drive.yaml"));
  static const FieldAllocator field_allocator = makeDriveAllocator(loadCoilConfig(configPath("coils.yaml")), config);
  fuzz::ByteReader in(data, size);
  RecordingCoilPort port;
  DriveController drive(config, field_allocator, port);
  double now = 0;
  auto tick = [&] {
    now += 1.0 / config.rate_hz;
    drive.tick(now);
    fuzz::fuzzCheck(drive.mode() != DriveMode::kFault, "accepted setpoints faulted the coil drive");
    const RecordingCoilPort::Sample& s = port.last();
    fuzz::fuzzCheck(s.currents.allFinite() && s.rates.allFinite(), "a non-finite coil command");
    for (int c = 0; c < 3; ++c) {
      const double limit = field_allocator.limits()[c].max_current;
      fuzz::fuzzCheck(std::abs(s.currents[c]) <= limit * (1 + 1e-9),
                      "coil " + std::to_string(c) + " command " + std::to_string(s.currents[c]) +
                          " A above max_current " + std::to_string(limit) + " A");
    }
  };
  tick();
  for (int k = 0; k < 8 && in.remaining() > 0; ++k) {
    const uint8_t op = in.byte();
    if (op % 16 == 0) {
      drive.applyControl(in.boolean(), "fuzz", now);
      continue;
    }
    FieldSetpoint sp;
    sp.device_id = in.text(40);
    sp.axis = in.axis();
    sp.angular_velocity = in.number(2 * kPi * 20);
    sp.magnitude = in.number(0.008);
    sp.phase_reference = in.byte() % 2 ? in.vec3() : Vec3::Zero();
    sp.enable = in.byte() % 4 != 0;
    const SetpointResult r = drive.applySetpoint(sp, now);
    fuzz::fuzzCheck(r.accepted || !r.reason.empty(), "a rejection without a reason");
    const std::string why = validateSetpoint(sp, config.setpointLimits());
    fuzz::fuzzCheck(r.accepted == why.empty(), "the drive and validateSetpoint disagree: " + r.reason + " / " + why);
    const int ticks = 1 + in.byte() % 64;
    for (int t = 0; t < ticks; ++t) tick();
  }
  return 0;
}

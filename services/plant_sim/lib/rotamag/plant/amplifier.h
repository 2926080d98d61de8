#pragma once
// One amplifier channel driving one Helmholtz pair: the current-mode PWM servo drive of seed ch.2 sec.4.1
// (AMC S16A8: 8 A continuous, 16 A peak) on the pair's RL load (seed Table 1).
//   servo:  V = clamp(Kp (i_ref - i) + R i_ref + L di_ref/dt, +-V_supply)
//   load:   L di/dt = V - R i
// With the feed-forward R i_ref + L di_ref/dt the tracking error obeys L de/dt = -(Kp + R) e, so the
// current-loop bandwidth is (Kp + R) / (2 pi L): Kp is set from the configured bandwidth.
// i_ref is clamped to the active limit: peak current, folded back to the continuous current while the
// i^2 t budget (I_peak^2 - I_cont^2) t_peak is spent (the drive's thermal protection).
#include <cstdint>

#include "rotamag/config/coil_config.h"
#include "rotamag/plant/plant_config.h"

namespace rotamag::plant {

// CoilState.fault_flags (idl/coil.idl).
enum FaultFlag : uint32_t {
  kFaultCurrentLimit = 1u << 0,      // the commanded current exceeded the active limit and was clamped
  kFaultVoltageSaturation = 1u << 1, // the servo output hit the supply rail
  kFaultPeakTrip = 1u << 2,          // i^2 t budget spent: limit folded back to the continuous current
  kFaultCommandExpired = 1u << 3,    // the streamed command schedule ran out: ramping to / at 0 A (a drive stall)
  kFaultAmplifierWatchdog = 1u << 4, // no command for amplifier.command_timeout: outputs at 0 A (the amplifiers'
                                     // own watchdog, independent of the drive process)
};

// Plain commands (no schedule) are extrapolated with their rate for at most this long, then held (a DAQ holds its
// last output). A streamed schedule is played instead (PlantInputs::schedule, docs/drive.md "Streamed output").
constexpr double kMaxCommandExtrapolation = 5e-3;  // [s]

// Const model of one channel.
struct AmplifierChannel {
  double resistance = 1.0;          // R of the pair [Ohm]
  double inductance = 1e-3;         // L of the pair [H]
  double kp = 0.0;                  // proportional current-loop gain [V/A]
  double peak_current = 16.0;       // [A]
  double continuous_current = 8.0;  // [A]
  double supply_voltage = 48.0;     // [V]
  double i2t_budget = 0.0;          // (I_peak^2 - I_cont^2) t_peak [A^2 s]

  static AmplifierChannel make(const HelmholtzPair& pair, const AmplifierLimits& limits,
                               const AmplifierDynamics& dynamics);
  double bandwidthHz() const { return (kp + resistance) / (2.0 * kPi * inductance); }
};

// The last command of one channel, as sampled at model time t_sample.
struct ChannelCommand {
  double current = 0.0;   // [A]
  double rate = 0.0;      // [A/s]
  double t_sample = 0.0;  // model time the command applies from [s]
};

struct ServoOutput {
  double i_ref = 0.0;     // after the limit [A]
  double di_ref = 0.0;    // [A/s]
  double voltage = 0.0;   // output [V]
  uint32_t flags = 0;     // kFaultCurrentLimit / kFaultVoltageSaturation (the trip bit is the thermal state's)
};

// Servo output at model time t with coil current i and active current limit `limit`. Allocation-free.
inline ServoOutput servo(const AmplifierChannel& a, const ChannelCommand& c, bool enabled, double limit, double t,
                         double i) {
  ServoOutput o;
  double ref = 0.0, dref = 0.0;
  if (enabled) {
    double age = t - c.t_sample;
    if (age < 0.0) age = 0.0;
    if (age < kMaxCommandExtrapolation) {
      ref = c.current + c.rate * age;
      dref = c.rate;
    } else {
      ref = c.current + c.rate * kMaxCommandExtrapolation;  // then held
    }
  }
  if (ref > limit || ref < -limit) {
    ref = ref > 0 ? limit : -limit;
    dref = 0.0;
    o.flags |= kFaultCurrentLimit;
  }
  double v = a.kp * (ref - i) + a.resistance * ref + a.inductance * dref;
  if (v > a.supply_voltage || v < -a.supply_voltage) {
    v = v > 0 ? a.supply_voltage : -a.supply_voltage;
    o.flags |= kFaultVoltageSaturation;
  }
  o.i_ref = ref;
  o.di_ref = dref;
  o.voltage = v;
  return o;
}

// RL load, L di/dt = V - R i.
inline double coilCurrentRate(const AmplifierChannel& a, double voltage, double i) {
  return (voltage - a.resistance * i) / a.inductance;
}

// Mutable i^2 t state of one channel: E' = i^2 - I_cont^2 (E >= 0). When E reaches the budget the limit folds
// back to the continuous current until E has decayed to zero again (current below the continuous rating).
struct I2tState {
  double accumulated = 0.0;  // E [A^2 s]
  bool folded = false;

  double limit(const AmplifierChannel& a) const { return folded ? a.continuous_current : a.peak_current; }
  // Trapezoidal update over a step of length dt with the coil current at both ends.
  void update(const AmplifierChannel& a, double i_start, double i_end, double dt);
};

}  // namespace rotamag::plant

#pragma once
// Phase (lag) dynamics of a friction-dominated device driven by a magnet spinning at constant speed, at any
// pose (seed ch.4 sec. II-B, eqs 17-20, and sec. II-C eq 22 / fig.3). The device rotates about the local
// field axis w_h (forward map, eq 6) with its moment in the field's plane of rotation:
//   c dphi/dt = ((m_d x B) · w_h),   lag = field angle - device angle (both about w_h).
// Fixed-step RK4; no allocation.
#include "rotamag/util/types.h"

namespace rotamag::magnet {

struct ConstantSpinSetup {
  Vec3 p = Vec3::UnitZ();    // device position relative to the magnet [m]
  Vec3 w_a = Vec3::UnitX();  // actuator spin axis (right-handed), unit
  double m_a_norm = 12.7;    // actuator moment [A m^2]
  double m_d_norm = 0.1;     // device moment [A m^2]
  double c = 1e-3;           // rotational drag [N m s]
};

struct ConstantSpinResult {
  double final_lag = 0.0;       // [rad] (unwrapped)
  double min_lag = 0.0;         // [rad]
  double max_lag = 0.0;         // [rad]
  bool stepped_out = false;     // the lag drifted more than a full turn from its initial value
  Vec3 mean_force = Vec3::Zero();  // time-averaged force [N] over the last average_revolutions
  double mean_device_rate = 0.0;   // time-averaged device rate [rad/s] over the same window
};

// Simulate `revolutions` actuator revolutions at constant actuator_speed [rad/s] (> 0), steps_per_rev RK4
// steps each (raised automatically so that RK4 resolves the device relaxation rate); the device starts with the given lag behind the field; forces averaged over the last
// average_revolutions (<= revolutions). The magnet's moment starts along w_a.unitOrthogonal().
ConstantSpinResult simulateConstantSpin(const ConstantSpinSetup& s, double actuator_speed, int revolutions,
                                        int steps_per_rev = 512, int average_revolutions = 1,
                                        double initial_lag = 0.0);

// True step-out actuator speed [rad/s] for constant spin: the largest speed for which the lag map over one
// revolution has a fixed point (eq 17 for the field rate, eq 14 for |h|), by bisection to rel_tol.
// Equals maxSyncActuatorSpeed (eq 20) at axial positions, exceeds it elsewhere.
double constantSpinStepOutSpeed(const ConstantSpinSetup& s, double rel_tol = 1e-6, int steps_per_rev = 512);

}  // namespace rotamag::magnet

#pragma once
// Closed-form step of the three amplifier channels on their Helmholtz pairs (amplifier.h, seed ch.2 sec.4.1) while
// no servo output can touch its supply rail. With the tracking error e = i - i_ref the servo law on the RL load,
//   L di/dt = Kp (i_ref - i) + R i_ref + L di_ref/dt - R i,
// is L de/dt = -(Kp + R) e for any differentiable reference, so over an output step [t0, t1] with the inputs held
//   i(t) = i_ref(t) + e0 exp(-(t - t0) (Kp + R) / L),   e0 = i(t0) - i_ref(t0)
// exactly: a new command jumps i_ref and e at t0, never i. The reference's kinks inside a step (the end of a plain
// command's 5 ms extrapolation, the clamp to the current limit, the samples of a streamed schedule's cubic Hermite,
// its safe ramp) keep i_ref continuous with di_ref its derivative, so the formula holds across them.
// Off the rails: |V(t)| = |-Kp e + R i_ref + L di_ref| <= Kp |e0| + R max|i_ref| + L max|di_ref| < V_supply on
// [t0, t1], with the maxima bounded from above (plain command: i_ref is monotone; schedule: the Bezier control
// polygon of each Hermite segment and of its derivative). Otherwise the step is left to CVODE on the full state.
#include <array>
#include <optional>

#include "rotamag/plant/plant_model.h"

namespace rotamag::plant {

struct CircuitStep {
  double t0 = 0.0;
  bool enabled = true;                                  // the servos' enable over the step (watchdog state fixed)
  std::array<double, CoilSystem::kChannels> e0{};       // i - i_ref at t0 [A]
  std::array<double, CoilSystem::kChannels> decay{};    // (Kp + R) / L [1/s]
};

// The limited references i_ref, di_ref of every channel at t (servo() without its voltage), servos enabled or not.
std::array<ServoOutput, CoilSystem::kChannels> servoReferences(const PlantModel& model, const PlantInputs& in,
                                                               bool enabled, double t);

// The closed-form step over [t0, t1] from the coil currents i0 at t0, or nullopt if the bound above does not rule
// out a servo at its rail somewhere in the step. `in` must hold over the step (the watchdog does not trip inside).
std::optional<CircuitStep> closedFormCircuitStep(const PlantModel& model, const PlantInputs& in, double t0, double t1,
                                                 const Vec3& i0);

// The coil currents at t in [t0, t1] of the step.
Vec3 circuitCurrents(const CircuitStep& step, const PlantModel& model, const PlantInputs& in, double t);

}  // namespace rotamag::plant

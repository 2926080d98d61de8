#include "rotamag/plant/circuit_step.h"

#include <algorithm>
#include <cmath>

namespace rotamag::plant {
namespace {

// Upper bounds of |i_ref| and |di_ref/dt| (before the limit's clamp, which only lowers both) over [t0, t1].
struct ReferenceBound {
  double value = 0.0;
  double rate = 0.0;
};

// A streamed schedule: each cubic Hermite segment [p0, m0; p1, m1] over h is the Bezier curve with control points
// p0, p0 + h m0 / 3, p1 - h m1 / 3, p1 (the curve stays in their hull) and its derivative the quadratic Bezier with
// control points 3 (P[k+1] - P[k]) / h; past the end the safe ramp v (1 - age / T) to 0.
ReferenceBound scheduleBound(const CoilSchedule& cs, int c, double t0, double t1) {
  const drive::OutputSchedule& s = cs.schedule;
  ReferenceBound b;
  const drive::OutputFrame& first = s.samples[0];
  b.value = std::abs(first.value[c]);
  b.rate = std::abs(first.rate[c]);
  if (s.count >= 2) {
    const double h = s.period;
    const int j0 = std::clamp(static_cast<int>(std::floor((t0 - s.start) / h)), 0, s.count - 2);
    const int j1 = std::clamp(static_cast<int>(std::floor((t1 - s.start) / h)), 0, s.count - 2);
    for (int j = j0; j <= j1; ++j) {
      const drive::OutputFrame& a = s.samples[j];
      const drive::OutputFrame& e = s.samples[j + 1];
      const double p[4] = {a.value[c], a.value[c] + h * a.rate[c] / 3.0, e.value[c] - h * e.rate[c] / 3.0,
                           e.value[c]};
      for (double v : p) b.value = std::max(b.value, std::abs(v));
      for (int k = 0; k < 3; ++k) b.rate = std::max(b.rate, std::abs(3.0 * (p[k + 1] - p[k]) / h));
    }
  }
  if (t1 > s.end()) {
    const drive::OutputFrame& last = s.samples[s.count - 1];
    const drive::SafeMotion& m = cs.safe.motion[c];
    b.value = std::max(b.value, std::abs(last.value[c]));
    if (m.kind == drive::SafeMotion::Kind::kRampToZero)
      b.rate = std::max(b.rate, std::abs(last.value[c]) / m.time);
    else
      b.rate = std::max(b.rate, std::abs(last.rate[c]));  // not used for coils; a safe bound anyway
  }
  return b;
}

}  // namespace

std::array<ServoOutput, CoilSystem::kChannels> servoReferences(const PlantModel& model, const PlantInputs& in,
                                                               bool enabled, double t) {
  std::array<ChannelCommand, CoilSystem::kChannels> played;
  const std::array<ChannelCommand, CoilSystem::kChannels>* command = &in.command;
  if (in.schedule.active) {
    playCoilSchedule(in.schedule, t, played);
    command = &played;
  }
  std::array<ServoOutput, CoilSystem::kChannels> r{};
  for (int c = 0; c < CoilSystem::kChannels; ++c)
    r[c] = servo(model.amplifier(c), (*command)[c], enabled, in.current_limit[c], t, 0.0);
  return r;
}

std::optional<CircuitStep> closedFormCircuitStep(const PlantModel& model, const PlantInputs& in, double t0, double t1,
                                                 const Vec3& i0) {
  CircuitStep step;
  step.t0 = t0;
  step.enabled = in.enabled && !model.amplifierWatchdogTripped(in, 0.5 * (t0 + t1));
  const auto r0 = servoReferences(model, in, step.enabled, t0);
  const auto r1 = servoReferences(model, in, step.enabled, t1);
  for (int c = 0; c < CoilSystem::kChannels; ++c) {
    const AmplifierChannel& a = model.amplifier(c);
    step.e0[c] = i0[c] - r0[c].i_ref;
    step.decay[c] = (a.kp + a.resistance) / a.inductance;
    ReferenceBound b;
    if (!step.enabled) {
      // i_ref = 0: nothing to add
    } else if (in.schedule.active) {
      b = scheduleBound(in.schedule, c, t0, t1);
    } else {
      // a + rate (t - t_s) for at most kMaxCommandExtrapolation, then held, clamped: monotone in t.
      b.value = std::max(std::abs(r0[c].i_ref), std::abs(r1[c].i_ref));
      b.rate = std::abs(in.command[c].rate);
    }
    b.value = std::min(b.value, in.current_limit[c]);  // the clamp
    const double v_max = a.kp * std::abs(step.e0[c]) + a.resistance * b.value + a.inductance * b.rate;
    if (!(v_max < a.supply_voltage)) return std::nullopt;
  }
  return step;
}

Vec3 circuitCurrents(const CircuitStep& step, const PlantModel& model, const PlantInputs& in, double t) {
  const auto r = servoReferences(model, in, step.enabled, t);
  Vec3 i;
  for (int c = 0; c < CoilSystem::kChannels; ++c)
    i[c] = r[c].i_ref + step.e0[c] * std::exp(-step.decay[c] * (t - step.t0));
  return i;
}

}  // namespace rotamag::plant

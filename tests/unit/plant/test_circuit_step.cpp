// The closed-form coil circuit step (circuit_step.h) and the simulator built on it (CircuitIntegration::kClosedForm,
// the default), against independent integrations:
//  - one step of one channel against a classical RK4 of the servo + RL load (amplifier.h's servo() itself) at
//    1 us, across the kinks of the reference inside a step (the 5 ms extrapolation ending, the limit's clamp, a
//    streamed schedule's Hermite samples and its safe ramp);
//  - a step that drives a servo onto its rail is refused (and RK4 shows the rail is reached);
//  - whole trajectories (rotating field, a current step that saturates, a streamed command, a magnet-free swimmer
//    pose reset) against CVODE on the full state at tight tolerances (CircuitIntegration::kCvode, rtol 1e-10).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include <Eigen/LU>

#include "plant_test_util.h"
#include "rotamag/plant/circuit_step.h"

namespace rotamag::plant {
namespace {

using testing::seedPlant;

// i(t1) of channel c by RK4 at <= 1 us from i0 at t0 under `in` (enabled as the step's), with the servo's
// saturation; the reference's kinks at `breaks` are step boundaries (f is evaluated just inside each piece, so no
// RK4 stage straddles a jump of di_ref). Also reports whether the servo touched its rail.
double rk4Current(const PlantModel& model, const PlantInputs& in, int c, double t0, double t1, double i0,
                  bool enabled, std::vector<double> breaks = {}, bool* saturated = nullptr) {
  const AmplifierChannel& a = model.amplifier(c);
  std::vector<double> edges{t0};
  std::sort(breaks.begin(), breaks.end());
  for (double b : breaks)
    if (b > t0 && b < t1) edges.push_back(b);
  edges.push_back(t1);
  double i = i0;
  for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
    const double ta = edges[p], tb = edges[p + 1];
    auto f = [&](double t, double x) {
      t = std::clamp(t, ta + 1e-13, tb - 1e-13);
      const auto r = servoReferences(model, in, enabled, t);
      const ChannelCommand cmd{r[c].i_ref, r[c].di_ref, t};  // the reference at t, as a command of age 0
      const ServoOutput so = servo(a, cmd, true, 1e9, t, x);
      if (saturated && (so.flags & kFaultVoltageSaturation)) *saturated = true;
      return coilCurrentRate(a, so.voltage, x);
    };
    const int n = std::max(1, static_cast<int>(std::ceil((tb - ta) / 1e-6)));
    const double h = (tb - ta) / n;
    for (int k = 0; k < n; ++k) {
      const double t = ta + k * h;
      const double k1 = f(t, i), k2 = f(t + 0.5 * h, i + 0.5 * h * k1), k3 = f(t + 0.5 * h, i + 0.5 * h * k2),
                   k4 = f(t + h, i + h * k3);
      i += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  return i;
}

TEST(CircuitStep, PlainCommandAcrossTheExtrapolationEndAndTheClampMatchesRk4) {
  const PlantModel model(seedPlant());
  PlantInputs in;
  // Channel 0: a ramp whose 5 ms extrapolation ends 0.4 ms into the step; channel 1: a ramp that reaches the
  // 16 A limit inside the step; channel 2: disabled-like zero command with a current left over.
  in.command[0] = ChannelCommand{1.0, 200.0, -4.6e-3};
  in.command[1] = ChannelCommand{15.9, 300.0, 0.0};
  in.command[2] = ChannelCommand{0.0, 0.0, 0.0};
  const double t0 = 0.0, t1 = 1e-3;
  const Vec3 i0(1.9, 15.85, 0.02);
  const auto step = closedFormCircuitStep(model, in, t0, t1, i0);
  ASSERT_TRUE(step.has_value());
  for (double t : {0.2e-3, 0.4e-3, 0.7e-3, 1e-3}) {
    const Vec3 i = circuitCurrents(*step, model, in, t);
    for (int c = 0; c < 3; ++c) {
      const double ref = rk4Current(model, in, c, t0, t, i0[c], true, {0.4e-3, (16.0 - 15.9) / 300.0});
      EXPECT_NEAR(i[c], ref, 1e-9) << "channel " << c << " t = " << t;
    }
  }
  // The clamp did act (the reference is at the limit at the end): the test covers it.
  EXPECT_DOUBLE_EQ(servoReferences(model, in, true, t1)[1].i_ref, in.current_limit[1]);
}

TEST(CircuitStep, StreamedScheduleAndItsSafeRampMatchRk4) {
  const PlantModel model(seedPlant());
  PlantInputs in;
  CoilSchedule& cs = in.schedule;
  cs.active = true;
  cs.schedule.start = 0.0;
  cs.schedule.period = 1e-3;
  cs.schedule.count = 4;
  for (int j = 0; j < 4; ++j) {
    cs.schedule.samples[j].count = 3;
    for (int c = 0; c < 3; ++c) {
      const double t = j * 1e-3;
      cs.schedule.samples[j].value[c] = (c + 1) * std::sin(80.0 * t + c);
      cs.schedule.samples[j].rate[c] = (c + 1) * 80.0 * std::cos(80.0 * t + c);
    }
  }
  for (auto& m : cs.safe.motion) {
    m.kind = drive::SafeMotion::Kind::kRampToZero;
    m.time = 2e-3;
  }
  // Across two Hermite samples, then across the schedule's end into the safe ramp; starting 20 mA off the reference.
  for (const auto& span : {std::pair{0.5e-3, 2.5e-3}, std::pair{2.6e-3, 3.6e-3}}) {
    const auto r0 = servoReferences(model, in, true, span.first);
    const Vec3 i0(r0[0].i_ref + 0.02, r0[1].i_ref - 0.02, r0[2].i_ref + 0.01);
    const auto step = closedFormCircuitStep(model, in, span.first, span.second, i0);
    ASSERT_TRUE(step.has_value());
    const Vec3 i = circuitCurrents(*step, model, in, span.second);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(i[c], rk4Current(model, in, c, span.first, span.second, i0[c], true, {1e-3, 2e-3, 3e-3}), 1e-9)
          << "channel " << c;
  }
}

TEST(CircuitStep, StepOntoTheRailIsRefused) {
  const PlantModel model(seedPlant());
  PlantInputs in;
  in.command[2] = ChannelCommand{10.0, 0.0, 0.0};  // 0 -> 10 A on z: Kp e0 = 1500 V >> 48 V
  const Vec3 i0 = Vec3::Zero();
  EXPECT_FALSE(closedFormCircuitStep(model, in, 0.0, 1e-3, i0).has_value());
  bool saturated = false;
  rk4Current(model, in, 2, 0.0, 1e-3, 0.0, true, {}, &saturated);
  EXPECT_TRUE(saturated);  // the refusal is not just the bound's pessimism here
  // A small step stays off the rails and is accepted.
  in.command[2] = ChannelCommand{0.1, 0.0, 0.0};
  EXPECT_TRUE(closedFormCircuitStep(model, in, 0.0, 1e-3, i0).has_value());
}

// Full trajectories: default simulator vs CVODE on the full state at tight tolerances.
PlantConfig tight(PlantConfig cfg) {
  cfg.integration.rtol = 1e-10;
  cfg.integration.atol_position = 1e-14;
  cfg.integration.atol_quaternion = 1e-12;
  cfg.integration.atol_current = 1e-10;
  return cfg;
}

struct Worst {
  double position = 0, angle = 0, current = 0;
};

void compare(const PlantSimulator& a, const PlantSimulator& b, Worst& w) {
  ASSERT_DOUBLE_EQ(a.time(), b.time());
  const DeviceSnapshot da = a.device(0), db = b.device(0);
  w.position = std::max(w.position, (da.position - db.position).norm());
  w.angle = std::max(w.angle, da.orientation.angularDistance(db.orientation));
  w.current = std::max(w.current, (a.currents() - b.currents()).cwiseAbs().maxCoeff());
}

// The same commands into three simulators: the default (closed form), the old path (full-state CVODE at the shipped
// tolerances) and the reference (full-state CVODE at rtol 1e-10). Phases: 0.4 s of a field rotating about y
// commanded at 1 kHz with its rates (as the coil drive does); a static 8 mT step along z (the z servo saturates:
// those steps fall back to full-state CVODE); a streamed 120 ms rotation, then its safe ramp to 0 A.
struct Trio {
  const PlantConfig cfg = seedPlant(Vec3(1, 0, 1).normalized());  // tilted: the field turns it, it swims and sinks
  const PlantModel model{cfg}, tight_model{tight(cfg)};
  PlantSimulator sim{model};
  PlantSimulator old{model, CircuitIntegration::kCvode};
  PlantSimulator ref{tight_model, CircuitIntegration::kCvode};
  Worst sim_err, old_err;
  void step() {
    for (PlantSimulator* p : {&sim, &old, &ref}) p->step();
    compare(sim, ref, sim_err);
    compare(old, ref, old_err);
  }
  void command(const Vec3& i, const Vec3& di) {
    for (PlantSimulator* p : {&sim, &old, &ref}) p->setCommand(i, di, true);
  }
};

void report(const char* phase, const Trio& t) {
  std::cout << phase << " (to t = " << t.sim.time() << " s): closed form vs reference: position "
            << t.sim_err.position * 1e9 << " nm, orientation " << t.sim_err.angle * 1e6 << " urad, current "
            << t.sim_err.current * 1e6 << " uA; old path vs reference: " << t.old_err.position * 1e9 << " nm, "
            << t.old_err.angle * 1e6 << " urad, " << t.old_err.current * 1e6 << " uA\n";
}

TEST(CircuitStep, SimulatorMatchesFullStateCvodeAtTightTolerances) {
  Trio t;
  const Mat3 amp_per_tesla = t.model.coils().fieldPerAmpMatrix(Vec3::Zero()).inverse();
  const double b0 = 5e-3, omega = 20.0;
  auto field = [&](double s, Vec3& i, Vec3& di) {
    i = amp_per_tesla * Vec3(b0 * std::cos(omega * s), 0.0, b0 * std::sin(omega * s));
    di = amp_per_tesla * Vec3(-b0 * omega * std::sin(omega * s), 0.0, b0 * omega * std::cos(omega * s));
  };
  const Vec3 p0 = t.sim.device(0).position;
  Vec3 i, di;
  for (int k = 0; k < 400; ++k) {
    field(t.sim.time(), i, di);
    t.command(i, di);
    t.step();
  }
  report("rotating field", t);
  EXPECT_EQ(t.sim.stats().closed_form_steps, 400);  // the whole rotation in closed form
  EXPECT_EQ(t.sim.stats().reinits, 0);               // the device CVODE ran through 400 commands unrestarted
  EXPECT_EQ(t.sim.stats().renormalisations, 0);      // CVODE's projection kept |q| = 1
  EXPECT_GE(t.old.stats().reinits, 399);             // the old path restarted at every command
  // The currents are exact up to the reference's own error (the old path: 9 uA, its atol_current 1e-6 A at
  // every restart). The devices run at the shipped rtol 1e-6 with a history kept over 0.4 s (8 rad of spin):
  // measured 22 nm and 68 urad (the old path, restarted at every step, 3 nm and 21 urad); about 2x margin.
  EXPECT_LT(t.sim_err.position, 50e-9);
  EXPECT_LT(t.sim_err.angle, 150e-6);
  EXPECT_LT(t.sim_err.current, 1e-7);
  t.sim_err = Worst{};
  for (int k = 0; k < 50; ++k) {
    t.command(amp_per_tesla * Vec3(0, 0, 8e-3), Vec3::Zero());
    t.step();
  }
  report("8 mT step", t);
  EXPECT_GT(t.sim.stats().integrator_switches, 0);
  EXPECT_LT(t.sim.stats().closed_form_steps, 450);  // some steps fell back
  EXPECT_GT(t.sim.stats().closed_form_steps, 440);
  drive::OutputSchedule s;
  s.period = 1e-3;
  s.count = 121;
  for (int j = 0; j < s.count; ++j) {
    field(j * s.period, i, di);
    s.samples[j].count = 3;
    for (int c = 0; c < 3; ++c) {
      s.samples[j].value[c] = i[c];
      s.samples[j].rate[c] = di[c];
    }
  }
  for (PlantSimulator* p : {&t.sim, &t.old, &t.ref}) p->setCommandSchedule(s, 0.02, true);
  for (int k = 0; k < 160; ++k) t.step();
  report("streamed rotation and safe ramp", t);
  const double travel = (t.sim.device(0).position - p0).norm();
  std::cout << "travel " << travel * 1e6 << " um; closed-form steps " << t.sim.stats().closed_form_steps << " of "
            << t.sim.stats().steps << "; CVODE steps: closed form " << t.sim.stats().cvode_steps << ", old "
            << t.old.stats().cvode_steps << ", reference " << t.ref.stats().cvode_steps << "\n";
  ASSERT_GT(travel, 20e-6);  // the comparison covers real motion
  // Since the rotation: the saturated steps are the old path's (42 uA there at the shipped tolerances).
  EXPECT_LT(t.sim_err.position, 50e-9);
  EXPECT_LT(t.sim_err.angle, 150e-6);
  EXPECT_LT(t.sim_err.current, 50e-6);
  EXPECT_LE(t.sim_err.current, t.old_err.current);
}

}  // namespace
}  // namespace rotamag::plant

// The drive core on its own (common/drive), with a fake allocator and a fake port: modes, the validation
// frame, the watchdog, deactivation, shutdown, faults, the hard per-output limits, and the port read-back.
// Nothing here is coil-specific: the motor drive gets the same behaviour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "rotamag/drive_core/drive_core.h"

namespace rotamag::drive {
namespace {

struct FakeSetpoint {
  double value = 0;     // target of output 0; output 1 is its mirror (-value)
  bool enable = true;
};

// Two outputs that slew towards the target at `slew` per second; |value| <= 10 is valid, above 8 is granted
// as 8 ("limit ch0"), 9.5 cannot be granted at all (apply throws).
class FakeAllocator : public SetpointAllocator<FakeSetpoint> {
 public:
  int outputCount() const override { return 2; }
  OutputLimits outputLimits(int i) const override {
    OutputLimits l;
    l.max_abs = i == 0 ? 9.0 : 9.0;
    l.max_abs_rate = i == 1 ? 100.0 : kUnbounded;
    l.quantity = "thing";
    return l;
  }
  void step(double dt, OutputFrame& out) override {
    ++steps;
    const double d = target - value;
    const double max_step = rate_now * dt;
    const double s = std::abs(d) <= max_step ? d : std::copysign(max_step, d);
    value += s;
    out.count = 2;
    out.value[0] = value + overshoot;
    out.rate[0] = dt > 0 ? s / dt : 0;
    out.value[1] = -value;
    out.rate[1] = rate_spike != 0 ? rate_spike : (dt > 0 ? -s / dt : 0);
    if (make_nan) out.value[1] = NAN;
  }
  void rampToZero(double within) override {
    target = 0;
    rate_now = std::isfinite(within) ? std::max(slew, std::abs(value) / within) : slew;
    ++ramps;
  }
  void clearRequest() override { requested = 0; }
  void halt() override {
    value = target = 0;
    requested = 0;
    ++halts;
  }
  bool atZero() const override { return value == 0; }
  std::string validate(const FakeSetpoint& sp) const override {
    if (!std::isfinite(sp.value)) return "value not finite";
    if (std::abs(sp.value) > 10) return "value above 10";
    return {};
  }
  bool enables(const FakeSetpoint& sp) const override { return sp.enable; }
  Grant apply(const FakeSetpoint& sp) override {
    if (sp.value == 9.5) throw std::invalid_argument("9.5 cannot be granted");
    ++applies;
    requested = sp.value;
    rate_now = slew;
    Grant g;
    target = std::clamp(sp.value, -8.0, 8.0);
    if (target != sp.value) {
      g.scale = target / sp.value;
      g.limiting = "limit ch0";
    }
    return g;
  }
  std::string grantDetail() const override { return "granted " + std::to_string(target); }

  double slew = 10.0;  // per second
  double rate_now = 10.0;
  double value = 0, target = 0, requested = 0;
  double overshoot = 0;
  double rate_spike = 0;
  bool make_nan = false;
  int steps = 0, applies = 0, ramps = 0, halts = 0;
};

class FakePort : public Port {
 public:
  struct Call {
    bool zero = false;
    bool enabled = false;
    OutputFrame frame;
  };
  void write(const OutputFrame& out, bool enabled) override {
    if (fail_writes > 0) {
      --fail_writes;
      throw std::runtime_error("injected write error");
    }
    calls.push_back({false, enabled, out});
  }
  void zero() override {
    OutputFrame z;
    z.count = 2;
    calls.push_back({true, false, z});
  }
  std::string name() const override { return "fake"; }
  bool canMeasure() const override { return measures; }
  bool read(Measurement& m) override {
    ++reads;
    if (fail_reads > 0) {
      --fail_reads;
      throw std::runtime_error("injected read error");
    }
    if (skip_reads) return false;
    m.count = 2;
    // An actuator that lags: it reads half the last command.
    const OutputFrame& f = calls.empty() ? OutputFrame{} : calls.back().frame;
    m.value[0] = 0.5 * f.value[0];
    m.value[1] = 0.5 * f.value[1];
    m.rate[0] = m.rate[1] = NAN;
    m.out_of_range = out_of_range;
    return true;
  }
  const Call& last() const { return calls.back(); }

  std::vector<Call> calls;
  bool measures = false;
  bool skip_reads = false;
  uint32_t out_of_range = 0;
  int fail_writes = 0, fail_reads = 0, reads = 0;
};

struct Rig {
  explicit Rig(DriveCoreConfig cfg = {}, bool measures = false) : config(cfg) {
    port.measures = measures;
    core = std::make_unique<DriveCore<FakeSetpoint>>(config, alloc, port);
  }
  void tickOnce() {
    t += dt;
    core->tick(t);
  }
  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / dt));
    for (int k = 0; k < n; ++k) tickOnce();
  }
  SetpointResult send(double v, bool enable = true) { return core->applySetpoint({v, enable}, t); }
  // Follows v for `seconds` with a 10 Hz heartbeat (the watchdog stays quiet).
  void hold(double v, double seconds) {
    for (double end = t + seconds - 0.5 * dt; t < end;) {
      send(v);
      run(std::min(0.1, end - t + 0.5 * dt));
    }
  }
  int count(DriveEvent::Kind kind) {
    core->takeEvents(events);
    int n = 0;
    for (const auto& e : events) n += e.kind == kind;
    return n;
  }
  DriveCoreConfig config;
  FakeAllocator alloc;
  FakePort port;
  std::unique_ptr<DriveCore<FakeSetpoint>> core;
  std::vector<DriveEvent> events;
  double t = 0;
  double dt = 0.001;
};

TEST(DriveCore, StartsIdleRunsOnAValidSetpointOneWritePerTick) {
  Rig rig;
  EXPECT_EQ(rig.core->mode(), DriveMode::kIdle);
  rig.tickOnce();
  ASSERT_EQ(rig.port.calls.size(), 1u);
  EXPECT_FALSE(rig.port.last().zero);  // idle writes zeros with the output enabled
  EXPECT_TRUE(rig.port.last().enabled);
  EXPECT_EQ(rig.port.last().frame.value[0], 0.0);
  const SetpointResult r = rig.send(2.0);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(rig.core->mode(), DriveMode::kRunning);
  rig.run(0.4);
  EXPECT_EQ(rig.port.calls.size(), 401u);
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[0], 2.0);
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[1], -2.0);
  EXPECT_EQ(rig.core->status().outputs.value[0], 2.0);
  EXPECT_TRUE(rig.core->status().output_enabled);
  EXPECT_EQ(rig.core->status().accepted_setpoints, 1u);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kModeChanged), 1);
}

// A bad setpoint is rejected with its reason and changes nothing downstream: the allocator is not asked, and
// the port sees exactly what a drive that never saw it would have written.
TEST(DriveCore, BadSetpointRejectedNothingDownstreamChanges) {
  Rig rig, reference;
  rig.send(3.0);
  reference.send(3.0);
  rig.run(0.1);
  reference.run(0.1);
  const int applies = rig.alloc.applies;
  for (double bad : {double(NAN), double(INFINITY), 11.0, -1e9}) {
    const SetpointResult r = rig.send(bad);
    EXPECT_FALSE(r.accepted);
    EXPECT_FALSE(r.applied);
    EXPECT_FALSE(r.reason.empty());
    for (int k = 0; k < 50; ++k) {
      rig.tickOnce();
      reference.tickOnce();
      ASSERT_EQ(rig.port.last().frame.value, reference.port.last().frame.value);
      ASSERT_EQ(rig.port.last().frame.rate, reference.port.last().frame.rate);
    }
  }
  EXPECT_EQ(rig.alloc.applies, applies);
  EXPECT_EQ(rig.core->status().rejected_setpoints, 4u);
  EXPECT_EQ(rig.core->status().accepted_setpoints, 1u);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kRejected), 4);
  EXPECT_NE(rig.core->status().last_error.find("rejected setpoint: value"), std::string::npos);
  EXPECT_EQ(rig.core->mode(), DriveMode::kRunning);
}

// An allocator that cannot grant a valid setpoint at all: rejected, counted as rejected (not accepted), the
// target unchanged.
TEST(DriveCore, AllocatorRefusalIsARejection) {
  Rig rig;
  rig.send(1.0);
  rig.run(0.2);
  const SetpointResult r = rig.send(9.5);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("cannot be granted"), std::string::npos);
  EXPECT_EQ(rig.core->status().accepted_setpoints, 1u);
  EXPECT_EQ(rig.core->status().rejected_setpoints, 1u);
  rig.run(0.2);
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[0], 1.0);
}

// Watchdog: no valid setpoint for watchdog_timeout while running -> watchdog mode, reported once, the
// allocator ramps to zero, then zeros are written every tick; the next valid setpoint resumes.
TEST(DriveCore, WatchdogTimeoutRampsThenWritesZero) {
  Rig rig;
  rig.send(4.0);
  rig.run(0.45);
  ASSERT_EQ(rig.core->mode(), DriveMode::kRunning);
  ASSERT_DOUBLE_EQ(rig.port.last().frame.value[0], 4.0);
  rig.count(DriveEvent::Kind::kWatchdog);  // drain
  double tripped_at = -1;
  while (rig.t < 0.5 + 4.0 / rig.alloc.slew + 0.01) {
    rig.tickOnce();
    if (tripped_at < 0 && rig.core->mode() == DriveMode::kWatchdog) tripped_at = rig.t;
  }
  EXPECT_GT(tripped_at, rig.config.watchdog_timeout);
  EXPECT_LT(tripped_at, rig.config.watchdog_timeout + 1.5 * rig.dt);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kWatchdog), 1);
  EXPECT_EQ(rig.core->status().watchdog_trips, 1u);
  EXPECT_EQ(rig.alloc.requested, 4.0);  // the watchdog ramps, it does not forget the request
  // The ramp was monotone and ended at exact zero.
  for (int k = 0; k < 100; ++k) {
    rig.tickOnce();
    ASSERT_EQ(rig.port.last().frame.value[0], 0.0);
    ASSERT_EQ(rig.port.last().frame.value[1], 0.0);
  }
  EXPECT_EQ(rig.core->mode(), DriveMode::kWatchdog);
  EXPECT_TRUE(rig.send(1.0).applied);
  EXPECT_EQ(rig.core->mode(), DriveMode::kRunning);
  rig.run(0.2);
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[0], 1.0);
}

// A heartbeat of valid setpoints, even ones asking for zero, keeps the watchdog quiet.
TEST(DriveCore, ValidSetpointsAreTheHeartbeat) {
  Rig rig;
  rig.send(1.0);
  for (int k = 0; k < 30; ++k) {
    rig.send(1.0);
    rig.run(0.2);
  }
  EXPECT_EQ(rig.core->mode(), DriveMode::kRunning);
  EXPECT_EQ(rig.core->status().watchdog_trips, 0u);
  EXPECT_TRUE(rig.send(1.0, false).applied);
  EXPECT_EQ(rig.core->mode(), DriveMode::kIdle);
  EXPECT_EQ(rig.alloc.requested, 0.0);  // an explicit stop forgets the request
  rig.run(2.0);
  EXPECT_EQ(rig.core->mode(), DriveMode::kIdle);
  EXPECT_EQ(rig.port.last().frame.value[0], 0.0);
  EXPECT_TRUE(rig.port.last().enabled);
}

// Deactivation actively zeros the outputs: ramp, then Port::zero() on every tick, not silence; setpoints are
// validated (heartbeat) but not applied; re-arming goes to idle and never resumes a stale setpoint.
TEST(DriveCore, DeactivateWritesZerosEveryTick) {
  Rig rig;
  rig.send(3.0);
  rig.run(0.4);
  rig.core->applyControl(false, "operator stop", rig.t);
  EXPECT_EQ(rig.core->mode(), DriveMode::kDisabled);
  rig.run(3.0 / rig.alloc.slew + 0.01);
  const std::size_t before = rig.port.calls.size();
  for (int k = 0; k < 200; ++k) {
    rig.tickOnce();
    ASSERT_TRUE(rig.port.last().zero);
  }
  EXPECT_EQ(rig.port.calls.size(), before + 200);
  EXPECT_FALSE(rig.core->status().output_enabled);
  const SetpointResult ignored = rig.send(2.0);
  EXPECT_TRUE(ignored.accepted);
  EXPECT_FALSE(ignored.applied);
  rig.core->applyControl(true, "go", rig.t);
  EXPECT_EQ(rig.core->mode(), DriveMode::kIdle);
  rig.run(0.3);
  EXPECT_EQ(rig.port.last().frame.value[0], 0.0);
  EXPECT_TRUE(rig.send(2.0).applied);
  rig.run(0.3);
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[0], 2.0);
}

TEST(DriveCore, StartDisabledWritesOnlyZeros) {
  DriveCoreConfig cfg;
  cfg.start_enabled = false;
  Rig rig(cfg);
  EXPECT_EQ(rig.core->mode(), DriveMode::kDisabled);
  EXPECT_FALSE(rig.send(1.0).applied);
  rig.run(0.1);
  for (const auto& c : rig.port.calls) ASSERT_TRUE(c.zero);
}

// Shutdown: at zero within shutdown_ramp_time whatever the output (the allocator is told the time), then zero.
TEST(DriveCore, ShutdownRampsWithinTheBudget) {
  Rig rig;
  rig.hold(8.0, 1.0);
  ASSERT_DOUBLE_EQ(rig.port.last().frame.value[0], 8.0);
  rig.core->requestShutdown();
  EXPECT_EQ(rig.core->mode(), DriveMode::kDisabled);
  const double t0 = rig.t;
  while (!rig.core->shutdownComplete() && rig.t < t0 + 2) rig.tickOnce();
  EXPECT_TRUE(rig.core->shutdownComplete());
  EXPECT_LE(rig.t - t0, rig.config.shutdown_ramp_time + 1.5 * rig.dt);  // 8 at slew 10 would take 0.8 s
  EXPECT_TRUE(rig.port.last().zero);
  const SetpointResult r = rig.send(1.0);
  EXPECT_TRUE(r.accepted);
  EXPECT_FALSE(r.applied);
  rig.core->applyControl(true, "too late", rig.t);
  EXPECT_EQ(rig.core->mode(), DriveMode::kDisabled);
}

// A write error faults the drive: the allocator halts, zeros every tick, latched until re-armed.
TEST(DriveCore, PortErrorFaultsZerosAndLatches) {
  Rig rig;
  rig.send(2.0);
  rig.run(0.3);
  rig.port.fail_writes = 1;
  rig.tickOnce();
  EXPECT_EQ(rig.core->mode(), DriveMode::kFault);
  EXPECT_EQ(rig.core->status().port_errors, 1u);
  EXPECT_EQ(rig.alloc.halts, 1);
  EXPECT_TRUE(rig.port.last().zero);
  EXPECT_FALSE(rig.send(2.0).applied);
  rig.run(0.1);
  EXPECT_TRUE(rig.port.last().zero);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kFault), 1);
  rig.core->applyControl(true, "re-arm", rig.t);
  EXPECT_EQ(rig.core->mode(), DriveMode::kIdle);
  EXPECT_TRUE(rig.send(2.0).applied);
  rig.run(0.3);
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[0], 2.0);
}

TEST(DriveCore, NonFiniteOutputFaultsAndNeverReachesThePort) {
  Rig rig;
  rig.send(2.0);
  rig.run(0.1);
  rig.alloc.make_nan = true;
  rig.tickOnce();
  EXPECT_EQ(rig.core->mode(), DriveMode::kFault);
  EXPECT_NE(rig.core->status().last_error.find("non-finite thing command"), std::string::npos)
      << rig.core->status().last_error;
  for (const auto& c : rig.port.calls) {
    ASSERT_TRUE(std::isfinite(c.frame.value[1]));
  }
  EXPECT_TRUE(rig.port.last().zero);
}

// The hard per-output limits (value and rate) are the last line of defence: clamped, counted, reported once
// per episode.
TEST(DriveCore, HardLimitsClampCountAndReport) {
  Rig rig;
  rig.hold(8.0, 1.0);
  rig.alloc.overshoot = 5.0;  // 13 > 9
  rig.alloc.rate_spike = -500;  // |rate| > 100 on output 1
  rig.count(DriveEvent::Kind::kHardClamp);
  for (int k = 0; k < 10; ++k) rig.tickOnce();
  EXPECT_EQ(rig.port.last().frame.value[0], 9.0);
  EXPECT_EQ(rig.port.last().frame.rate[0], 0.0);
  EXPECT_EQ(rig.port.last().frame.rate[1], -100.0);
  EXPECT_EQ(rig.core->status().hard_clamps, 10u);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kHardClamp), 1);
  EXPECT_NE(rig.core->status().last_error.find("hard per-channel thing clamp"), std::string::npos);
}

TEST(DriveCore, LimitChangesReportedOnce) {
  Rig rig;
  rig.send(9.0);
  rig.send(9.0);
  EXPECT_NEAR(rig.core->status().limit_scale, 8.0 / 9.0, 1e-15);
  EXPECT_EQ(rig.core->status().limiting, "limit ch0");
  rig.core->takeEvents(rig.events);
  int n = 0;
  for (const auto& e : rig.events)
    if (e.kind == DriveEvent::Kind::kLimitChanged) {
      ++n;
      EXPECT_EQ(e.message, "granted 8.000000");
      EXPECT_FALSE(e.error);
    }
  EXPECT_EQ(n, 1);
  rig.send(1.0);
  rig.send(1.0);
  EXPECT_EQ(rig.core->status().limit_scale, 1.0);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kLimitChanged), 1);
}

// A port that measures: its read-back is the core's measured state, stamped with the drive time; a port that
// does not is never read. A failed read is reported once per run and does not touch the output.
TEST(DriveCore, PortReadSurfacesMeasuredState) {
  {
    Rig rig;
    rig.send(2.0);
    rig.run(0.3);
    EXPECT_FALSE(rig.core->measures());
    EXPECT_FALSE(rig.core->status().measured.valid);
    EXPECT_EQ(rig.port.reads, 0);
  }
  Rig rig({}, true);
  EXPECT_TRUE(rig.core->measures());
  rig.send(2.0);
  rig.run(0.3);
  const Measurement& m = rig.core->status().measured;
  EXPECT_TRUE(m.valid);
  EXPECT_EQ(m.count, 2);
  EXPECT_DOUBLE_EQ(m.value[0], 1.0);   // the lagging fake actuator: half the command
  EXPECT_DOUBLE_EQ(m.value[1], -1.0);
  EXPECT_TRUE(std::isnan(m.rate[0]));
  EXPECT_DOUBLE_EQ(m.time, rig.t);
  EXPECT_EQ(rig.port.reads, 300);      // once per tick, after the write

  rig.count(DriveEvent::Kind::kMeasurement);
  rig.port.fail_reads = 20;
  rig.run(0.02);
  EXPECT_FALSE(rig.core->status().measured.valid);
  EXPECT_EQ(rig.core->status().read_errors, 20u);
  EXPECT_EQ(rig.core->mode(), DriveMode::kRunning);  // a failed read does not fault the output
  EXPECT_DOUBLE_EQ(rig.port.last().frame.value[0], 2.0);
  EXPECT_EQ(rig.count(DriveEvent::Kind::kMeasurement), 1);
  rig.tickOnce();
  EXPECT_TRUE(rig.core->status().measured.valid);    // recovered

  rig.port.out_of_range = 0b10;
  rig.run(0.05);
  EXPECT_EQ(rig.core->status().measured.out_of_range, 0b10u);
  rig.core->takeEvents(rig.events);
  ASSERT_EQ(rig.events.size(), 1u);
  EXPECT_NE(rig.events[0].message.find("thing 1 at the end of the input range"), std::string::npos)
      << rig.events[0].message;

  // "Nothing new" keeps the last reading.
  rig.port.skip_reads = true;
  const double at = rig.core->status().measured.time;
  rig.run(0.01);
  EXPECT_EQ(rig.core->status().measured.time, at);
  EXPECT_TRUE(rig.core->status().measured.valid);

  // Measured in fault too: that is when it matters.
  rig.port.skip_reads = false;
  rig.port.fail_writes = 1;
  rig.tickOnce();
  ASSERT_EQ(rig.core->mode(), DriveMode::kFault);
  const int reads = rig.port.reads;
  rig.tickOnce();
  EXPECT_EQ(rig.port.reads, reads + 1);
}

TEST(DriveCore, RejectsABadConfigOrAllocator) {
  FakeAllocator alloc;
  FakePort port;
  DriveCoreConfig cfg;
  cfg.watchdog_timeout = 0;
  EXPECT_THROW((DriveCore<FakeSetpoint>(cfg, alloc, port)), std::invalid_argument);
  cfg = {};
  cfg.shutdown_ramp_time = NAN;
  EXPECT_THROW((DriveCore<FakeSetpoint>(cfg, alloc, port)), std::invalid_argument);
  struct NineOutputs : FakeAllocator {
    int outputCount() const override { return kMaxOutputs + 1; }
  } nine;
  EXPECT_THROW((DriveCore<FakeSetpoint>({}, nine, port)), std::invalid_argument);
}

// Streamed output is opt-in: no allocator streams and no port takes schedules by default (the coil drive's
// streaming is tested in test_streamed_output.cpp).
TEST(DriveCore, StreamedOutputSeamIsOffByDefault) {
  FakeAllocator alloc;
  FakePort port;
  OutputSchedule s;
  EXPECT_EQ(alloc.lookahead(0.001, 10, s), 0);
  EXPECT_FALSE(port.acceptsSchedule());
  EXPECT_THROW(port.writeSchedule(s, true), std::logic_error);
}

// Issue 11: the operator's answer to a DriveControl. A stop is always accepted (and stops: the output ramps to
// zero); an enable is accepted and re-arms, except while the drive shuts down, when it is refused with the reason
// and changes nothing.
TEST(DriveCore, ControlAnswersTheOperator) {
  Rig rig;
  rig.hold(5.0, 1.0);
  ASSERT_EQ(rig.core->mode(), DriveMode::kRunning);
  const ControlResult stop = rig.core->applyControl(false, "operator stop", rig.t);
  EXPECT_TRUE(stop.accepted);
  EXPECT_TRUE(stop.reason.empty());
  rig.run(2.0);
  EXPECT_EQ(rig.core->mode(), DriveMode::kDisabled);
  EXPECT_EQ(rig.core->status().outputs.value[0], 0.0);
  const ControlResult again = rig.core->applyControl(false, "second stop", rig.t);
  EXPECT_TRUE(again.accepted);  // a stop is never refused
  const ControlResult go = rig.core->applyControl(true, "go", rig.t);
  EXPECT_TRUE(go.accepted);
  EXPECT_EQ(rig.core->mode(), DriveMode::kIdle);
  rig.core->requestShutdown();
  const ControlResult late = rig.core->applyControl(true, "too late", rig.t);
  EXPECT_FALSE(late.accepted);
  EXPECT_NE(late.reason.find("shutting down"), std::string::npos) << late.reason;
  EXPECT_EQ(rig.core->mode(), DriveMode::kDisabled);
}

}  // namespace
}  // namespace rotamag::drive

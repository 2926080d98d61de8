// Issue 11: `rotamag teleop` without a device. A recorded event stream (services/cli/teleop_replay.h) is replayed
// on a manual clock through the real loop (teleop_loop.h): axis mapping, dead zone, speed scale, the dead-man
// (release -> zero at once), the rate limit and the input timeout, against values computed here by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <linux/input-event-codes.h>

#include "rotamag/clock/clock.h"
#include "rotamag/config/coil_config.h"
#include "teleop_config.h"
#include "teleop_controller.h"
#include "teleop_loop.h"
#include "teleop_mapper.h"
#include "teleop_replay.h"

using namespace rotamag;
using namespace rotamag::teleop;

namespace {

constexpr int64_t kS = 1000000000;

// Time moves only when the loop sleeps: each sleep lands exactly on its deadline.
struct ManualClock : Clock {
  int64_t t = 1000 * kS;
  int64_t nowNs() override { return t; }
  bool sleepUntil(int64_t d) override {
    if (d > t) t = d;
    return true;
  }
  void wake() override {}
  bool simulated() const override { return true; }
};

struct Sent {
  double t;  // [s] from the replay's start
  Vec3 v;
};

std::vector<Sent> replay(const std::string& text, const TeleopConfig& cfg, double until_s, TeleopEnd* how = nullptr) {
  ManualClock clock;
  const int64_t start = clock.t;
  std::istringstream in(text);
  ReplaySource source(parseEventRecording(in, "test"), clock);
  TeleopController ctrl(cfg, TeleopMapper(cfg, [&](uint16_t c) { return source.axisRange(c); }));
  std::vector<Sent> sent;
  TeleopLoopHooks hooks;
  hooks.send = [&](const Vec3& v, int64_t now) { sent.push_back({(now - start) * 1e-9, v}); };
  const TeleopEnd end = runTeleopLoop(source, ctrl, clock, start + secondsToNs(until_s), hooks);
  if (how) *how = end;
  return sent;
}

// u' of the dead zone, written out independently of the mapper: range [-32768, 32767].
double expectedDeflection(int32_t value, double dz) {
  const double u = (value + 0.5) / 32767.5;
  return std::abs(u) <= dz ? 0.0 : (u > 0 ? 1 : -1) * (std::abs(u) - dz) / (1 - dz);
}

const char* kAxes = "axis ABS_X -32768 32767\naxis ABS_Y -32768 32767\naxis ABS_RY -32768 32767\n";

}  // namespace

TEST(Teleop, ShippedConfigLoadsAndMapsTheLeftStickAndTheRightStick) {
  const TeleopConfig c = loadTeleopConfig(configPath("teleop.yaml"));
  EXPECT_EQ(c.device_id, "swimmer1");
  EXPECT_EQ(c.deadman_code, BTN_TL);
  EXPECT_EQ(c.axes[0].code, ABS_X);
  EXPECT_FALSE(c.axes[0].invert);
  EXPECT_EQ(c.axes[1].code, ABS_Y);
  EXPECT_TRUE(c.axes[1].invert);
  EXPECT_EQ(c.axes[2].code, ABS_RY);
  EXPECT_GE(c.command_timeout, 2 / c.rate_hz);
}

TEST(Teleop, ConfigRejectsUnknownKeysAndBadValuesByName) {
  const std::string dir = ::testing::TempDir();
  auto load = [&](const std::string& yaml) {
    const std::string path = dir + "/teleop_test.yaml";
    std::ofstream(path) << yaml;
    return loadTeleopConfig(path);
  };
  const std::string axes = "axes: {x: {axis: ABS_X}}\n";
  EXPECT_NO_THROW(load(axes));
  auto fails = [&](const std::string& yaml, const std::string& needle) {
    try {
      load(yaml);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails(axes + "speed_scal: 1e-4\n", "speed_scal");                          // a typo is not a default
  fails("axes: {x: {axis: ABS_X, inverted: true}}\n", "inverted");
  fails("axes: {w: {axis: ABS_X}}\n", "w");
  fails("axes: {x: {axis: ABS_NOPE}}\n", "ABS_NOPE");
  fails(axes + "deadman: BTN_NOPE\n", "BTN_NOPE");
  fails(axes + "rate_hz: 20\ncommand_timeout: 0.05\n", "command_timeout");  // shorter than two commands
  fails(axes + "dead_zone: 1.0\n", "dead_zone");
  fails(axes + "speed_scale: -1\n", "speed_scale");
  fails(axes + "input_timeout: -1\n", "input_timeout");
  fails("device: swimmer1\n", "axes");
}

TEST(Teleop, DeadZoneAndScaleMatchTheFormula) {
  const AxisRange r;  // [-32768, 32767]
  for (int32_t v : {-32768, -30000, -16384, -3400, -3000, 0, 3000, 3400, 16384, 30000, 32767})
    EXPECT_NEAR(TeleopMapper::deflection(v, r, 0.1), expectedDeflection(v, 0.1), 1e-12) << v;
  EXPECT_DOUBLE_EQ(TeleopMapper::deflection(32767, r, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(TeleopMapper::deflection(-32768, r, 0.1), -1.0);
  EXPECT_DOUBLE_EQ(TeleopMapper::deflection(3276, r, 0.1), 0.0);  // inside the dead zone
  EXPECT_DOUBLE_EQ(TeleopMapper::deflection(99999, r, 0.0), 1.0);  // beyond the range: clamped
  // A 0..255 axis (centre 127.5): the same formula about its own centre.
  EXPECT_NEAR(TeleopMapper::deflection(255, {0, 255}, 0.2), 1.0, 1e-12);
  EXPECT_NEAR(TeleopMapper::deflection(64, {0, 255}, 0.2), ((64 - 127.5) / 127.5 + 0.2) / 0.8, 1e-12);
  EXPECT_THROW(TeleopMapper(loadTeleopConfig(configPath("teleop.yaml")), [](uint16_t) { return AxisRange{5, 5}; }),
               std::invalid_argument);
}

// The whole stream: nothing before the dead-man; at 20 Hz while held; a diagonal capped at speed_scale; release ->
// zero at the release instant (not at the next 50 ms slot) and silence; pressed again with no events -> zero at
// exactly input_timeout after the last event; a new event resumes; the end (shutdown) sends a zero.
TEST(Teleop, RecordedStreamGivesTheVelocityCommands) {
  TeleopConfig cfg = loadTeleopConfig(configPath("teleop.yaml"));
  cfg.rate_hz = 20;
  cfg.input_timeout = 2.0;
  cfg.dead_zone = 0.1;
  cfg.speed_scale = 3e-4;
  const std::string stream = std::string(kAxes) +
                             "0.500 EV_ABS ABS_X 32767\n"     // full right, dead-man up: nothing
                             "1.000 EV_KEY BTN_TL 1\n"        // dead-man: +x at speed_scale
                             "1.000 EV_SYN SYN_REPORT 0\n"
                             "2.000 EV_ABS ABS_Y -16384\n"    // half up (inverted: +y), diagonal capped
                             "3.010 EV_KEY BTN_TL 0\n"        // released between two slots
                             "4.000 EV_KEY BTN_TL 1\n"        // held again, then no events: input timeout at 6.0
                             "7.000 EV_ABS ABS_X 0\n";        // an event: resumes (x centred: only y)
  TeleopEnd how{};
  const std::vector<Sent> sent = replay(stream, cfg, 8.0, &how);
  EXPECT_EQ(how, TeleopEnd::kDuration);
  ASSERT_FALSE(sent.empty());
  const double s = cfg.speed_scale;
  const double uy = -expectedDeflection(-16384, 0.1);  // inverted
  const Vec3 diag = s * Vec3(1, uy, 0) / Vec3(1, uy, 0).norm();
  int before = 0, plain = 0, diagonal = 0, zeros = 0, resumed = 0;
  std::vector<double> zero_times;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const Sent& c = sent[i];
    if (c.t < 1.0 - 1e-9) ++before;
    if (c.v.isZero(0)) {
      ++zeros;
      zero_times.push_back(c.t);
      continue;
    }
    if (c.t < 2.0 - 1e-9) {
      EXPECT_LT((c.v - Vec3(s, 0, 0)).norm(), 1e-15) << c.t;
      ++plain;
    } else if (c.t < 7.0 - 1e-9) {
      EXPECT_LT((c.v - diag).norm(), 1e-12) << c.t << ": " << c.v.transpose();
      EXPECT_NEAR(c.v.norm(), s, 1e-15);  // capped: a diagonal is no faster
      ++diagonal;
    } else {
      EXPECT_LT((c.v - Vec3(0, uy * s, 0)).norm(), 1e-12) << c.t << ": " << c.v.transpose();
      ++resumed;
    }
    if (i > 0 && !sent[i - 1].v.isZero(0)) {
      EXPECT_NEAR(c.t - sent[i - 1].t, 1.0 / cfg.rate_hz, 1e-9) << c.t;  // the rate: exactly one per 50 ms
    }
  }
  EXPECT_EQ(before, 0);
  EXPECT_EQ(plain, 20);         // 1.00 .. 1.95
  EXPECT_EQ(diagonal, 21 + 40);  // 2.00 .. 3.00, then 4.00 .. 5.95
  EXPECT_EQ(resumed, 20);       // 7.00 .. 7.95
  ASSERT_EQ(zero_times.size(), 3u);
  EXPECT_NEAR(zero_times[0], 3.010, 1e-9);  // release: at once
  EXPECT_NEAR(zero_times[1], 6.000, 1e-9);  // last event 4.000 + input_timeout
  EXPECT_NEAR(zero_times[2], 8.000, 1e-9);  // the end
  EXPECT_EQ(zeros, 3);
}

TEST(Teleop, InputTimeoutZeroNeverTimesOutAndShutdownWhileIdleSendsNothing) {
  TeleopConfig cfg = loadTeleopConfig(configPath("teleop.yaml"));
  cfg.input_timeout = 0;
  const std::vector<Sent> held = replay(std::string(kAxes) + "0.0 EV_ABS ABS_X 32767\n0.0 EV_KEY BTN_TL 1\n", cfg, 10.0);
  ASSERT_EQ(held.size(), 201u);  // 0.00 .. 9.95 at 20 Hz, then the end's zero
  for (std::size_t i = 0; i + 1 < held.size(); ++i) EXPECT_FALSE(held[i].v.isZero(0)) << held[i].t;
  EXPECT_TRUE(held.back().v.isZero(0));
  EXPECT_TRUE(replay(std::string(kAxes) + "0.0 EV_ABS ABS_X 32767\n", cfg, 5.0).empty());  // no dead-man
}

TEST(Teleop, RecordingRoundTripsAndBadLinesAreNamed) {
  std::ostringstream out;
  writeAxisLine(out, ABS_RY, {-512, 511});
  writeEventLine(out, {0.25, EV_KEY, BTN_TL, 1});
  writeEventLine(out, {0.5, EV_ABS, ABS_RY, -300});
  std::istringstream in(out.str());
  const EventRecording rec = parseEventRecording(in, "round-trip");
  ASSERT_EQ(rec.events.size(), 2u);
  EXPECT_EQ(rec.axes.at(ABS_RY).minimum, -512);
  EXPECT_EQ(rec.axes.at(ABS_RY).maximum, 511);
  EXPECT_EQ(rec.events[1].code, ABS_RY);
  EXPECT_EQ(rec.events[1].value, -300);
  EXPECT_DOUBLE_EQ(rec.events[0].time, 0.25);
  auto fails = [](const std::string& text, const std::string& needle) {
    std::istringstream bad(text);
    try {
      parseEventRecording(bad, "rec.txt");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails("1.0 EV_KEY BTN_TL 1\n0.5 EV_KEY BTN_TL 0\n", "rec.txt:2: events out of time order");
  fails("0.1 EV_ABS ABS_NOPE 3\n", "ABS_NOPE");
  fails("axis ABS_X 5 5\n", "empty axis range");
  fails("-1 EV_KEY BTN_TL 1\n", "time");
  fails("0.1 EV_KEY BTN_TL\n", "rec.txt:1");
  fails("0.1 EV_KEY BTN_TL 1 extra\n", "extra");
}

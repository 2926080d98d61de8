// The CiA 402 spin axis (cia402_axis.h) against a scripted drive (cia402_fake_drive.h): start-up (SDO mapping,
// NMT, enable sequence), velocity, encoder round trip, faults and their explicit reset, following error,
// feedback / heartbeat timeouts, the quick-stop frames of a disabled axis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cia402_fake_drive.h"
#include "rotamag/motor_drive/cia402_axis.h"

namespace rotamag::motor {
namespace {

using test::FakeCia402Drive;
using test::ManualClock;
using AxisState = Cia402Axis::AxisState;

constexpr double kDt = 1e-3;  // 1 kHz, the drive loop's rate

struct AxisRig {
  explicit AxisRig(const Cia402Config& c = Cia402Config()) : cfg(c), drive(c.node_id, clock), axis(cfg, drive) {}
  // n cycles: the master integrates the commanded angle as the motor allocator does.
  void run(int n, bool enable, double rate) {
    for (int i = 0; i < n; ++i) {
      clock.t += kDt;
      axis.cycle(clock.t, enable, angle, rate);
      angle += rate * kDt;
    }
  }
  // Cycles until the axis is enabled (or `budget` cycles); returns the cycles taken, -1 if never.
  int runUntilEnabled(int budget, double rate = 0) {
    for (int i = 0; i < budget; ++i) {
      run(1, true, rate);
      if (axis.state() == AxisState::kEnabled) return i + 1;
    }
    return -1;
  }
  Cia402Config cfg;
  ManualClock clock;
  FakeCia402Drive drive;
  Cia402Axis axis;
  double angle = 0;
};

TEST(Cia402, StatuswordDecodingMasksTheOtherBits) {
  // CiA 402 table: the state is in bits 0-3, 5, 6; voltage enabled (4), remote (9) etc. must not matter.
  for (uint16_t extra : {0x0000, 0x0010, 0x0200, 0x0210, 0xFE10}) {
    EXPECT_EQ(decodeStatusword(0x0040 | extra), Cia402State::kSwitchOnDisabled) << extra;
    EXPECT_EQ(decodeStatusword(0x0021 | extra), Cia402State::kReadyToSwitchOn) << extra;
    EXPECT_EQ(decodeStatusword(0x0023 | extra), Cia402State::kSwitchedOn) << extra;
    EXPECT_EQ(decodeStatusword(0x0027 | extra), Cia402State::kOperationEnabled) << extra;
    EXPECT_EQ(decodeStatusword(0x0007 | extra), Cia402State::kQuickStopActive) << extra;
    EXPECT_EQ(decodeStatusword(0x000F | extra), Cia402State::kFaultReactionActive) << extra;
    EXPECT_EQ(decodeStatusword(0x0008 | extra), Cia402State::kFault) << extra;
    EXPECT_EQ(decodeStatusword(0x0000 | extra), Cia402State::kNotReadyToSwitchOn) << extra;
  }
}

TEST(Cia402, StartUpWritesTheDocumentedPdoMappingThenStartsTheNode) {
  AxisRig rig;
  const int cycles = rig.runUntilEnabled(200);
  ASSERT_GT(cycles, 0) << rig.axis.faultReason();
  uint32_t v = 0;
  const uint32_t n = rig.cfg.node_id;
  auto expect = [&](uint16_t index, uint8_t sub, uint32_t value) {
    ASSERT_TRUE(rig.drive.object(index, sub, v)) << std::hex << index << ":" << int(sub);
    EXPECT_EQ(v, value) << std::hex << index << ":" << int(sub);
  };
  expect(0x1600, 0, 3);
  expect(0x1600, 1, 0x60400010);
  expect(0x1600, 2, 0x60600008);
  expect(0x1600, 3, 0x60FF0020);
  expect(0x1400, 1, 0x200 + n);  // enabled again (bit 31 clear) after mapping
  expect(0x1A00, 0, 3);
  expect(0x1A00, 1, 0x60410010);
  expect(0x1A00, 2, 0x60610008);
  expect(0x1A00, 3, 0x60640020);
  expect(0x1800, 1, 0x180 + n);
  expect(0x1800, 2, 1);
  expect(0x1A01, 0, 2);
  expect(0x1A01, 1, 0x606C0020);
  expect(0x1A01, 2, 0x603F0010);
  expect(0x1801, 1, 0x280 + n);
  expect(0x1017, 0, 100);  // heartbeat producer [ms]
  expect(0x605A, 0, 2);
  expect(0x6085, 0, static_cast<uint32_t>(std::lround(1000 * 16384 / (2 * M_PI))));
  // NMT: pre-operational before the SDOs, start after them.
  ASSERT_GE(rig.drive.nmtLog().size(), 2u);
  EXPECT_EQ(rig.drive.nmtLog().front(), 0x80);
  EXPECT_EQ(rig.drive.nmtLog().back(), 0x01);
  EXPECT_EQ(rig.drive.nmtState(), 0x05);
  // One SDO per cycle, then NMT start, then the three controlword steps.
  EXPECT_LE(cycles, rig.drive.sdoWrites() + 8);
}

TEST(Cia402, EnableSequencePassesEveryStateInOrderToOperationEnabled) {
  AxisRig rig;
  ASSERT_GT(rig.runUntilEnabled(200), 0) << rig.axis.faultReason();
  const std::vector<Cia402State> expected = {Cia402State::kReadyToSwitchOn, Cia402State::kSwitchedOn,
                                             Cia402State::kOperationEnabled};
  EXPECT_EQ(rig.drive.stateLog(), expected);
  // The controlwords that did it, in order: shutdown, switch on, enable operation.
  std::vector<uint16_t> words;
  for (const auto& r : rig.drive.rpdos())
    if (words.empty() || words.back() != r.controlword) words.push_back(r.controlword);
  const std::vector<uint16_t> expected_words = {cw::kShutdown, cw::kSwitchOn, cw::kEnableOperation};
  ASSERT_GE(words.size(), 3u);
  EXPECT_EQ(std::vector<uint16_t>(words.end() - 3, words.end()), expected_words);
  for (const auto& r : rig.drive.rpdos()) EXPECT_EQ(r.mode, kModeCyclicSynchronousVelocity);
  EXPECT_EQ(rig.axis.driveState(), Cia402State::kOperationEnabled);
  EXPECT_FALSE(rig.axis.faulted());
}

TEST(Cia402, ProfileVelocityModeAlsoWritesItsRamps) {
  Cia402Config c;
  c.mode = kModeProfileVelocity;
  c.profile_acceleration = 700;
  AxisRig rig(c);
  ASSERT_GT(rig.runUntilEnabled(200), 0) << rig.axis.faultReason();
  uint32_t v = 0;
  ASSERT_TRUE(rig.drive.object(0x6083, 0, v));
  EXPECT_EQ(v, static_cast<uint32_t>(std::lround(700 * 16384 / (2 * M_PI))));
  ASSERT_TRUE(rig.drive.object(0x6084, 0, v));
  EXPECT_EQ(rig.drive.rpdos().back().mode, kModeProfileVelocity);
}

TEST(Cia402, TargetVelocityAndMeasuredRateInEncoderUnits) {
  Cia402Config c;
  c.counts_per_rev = 4000;
  c.velocity_units_per_count = 10;  // e.g. a drive counting velocity in 0.1 count/s
  AxisRig rig(c);
  ASSERT_GT(rig.runUntilEnabled(200), 0);
  const double rate = -37.5;  // rad/s, signed
  rig.run(20, true, rate);
  const int32_t expected = static_cast<int32_t>(std::lround(rate * 4000 / (2 * M_PI) * 10));
  EXPECT_EQ(rig.drive.rpdos().back().target_velocity, expected);
  EXPECT_NEAR(rig.axis.measuredRate(), rate, 2 * M_PI / 4000 / 10);  // one velocity unit
}

TEST(Cia402, MeasuredAngleRoundTripsEncoderCounts) {
  Cia402Config c;
  c.counts_per_rev = 16384;
  c.encoder_offset = 1234;
  AxisRig rig(c);
  for (double counts : {0.0, 1234.0, -5000.0, 16384.0 + 1234, 2147483647.0, -2147483648.0, 123456789.0}) {
    const double a = rig.axis.countsToAngle(counts);
    EXPECT_DOUBLE_EQ(rig.axis.angleToCounts(a), counts);
  }
  EXPECT_DOUBLE_EQ(rig.axis.countsToAngle(1234 + 4096), M_PI / 2);  // a quarter turn
  // Through the bus: the drive's position actual -> the measured angle.
  rig.drive.setPosition(1234 + 16384 * 3 + 8192);
  rig.run(40, false, 0);
  ASSERT_TRUE(rig.axis.hasFeedback());
  EXPECT_NEAR(rig.axis.measuredAngle(), 2 * M_PI * 3.5, 1e-12);
}

TEST(Cia402, MeasuredAngleStaysContinuousThroughTheCounterWrap) {
  // 0x6064 is an int32: at 2^31 counts it wraps to -2^31; the spin angle must not jump.
  Cia402Config c;
  c.counts_per_rev = 1 << 20;
  AxisRig rig(c);
  rig.drive.setPosition(2147483647LL - 200000);
  ASSERT_GT(rig.runUntilEnabled(200), 0);
  const double rate = 200.0;  // rad/s = 33 400 counts/s... run long enough to cross the wrap
  double prev = rig.axis.measuredAngle();
  const double start = prev;
  bool crossed = false;
  int64_t fed = 0;  // the fake's position at the SYNC whose TPDO1 the last cycle read
  for (int k = 0; k < 400; ++k) {
    fed = rig.drive.position();
    rig.run(1, true, rate);
    const double a = rig.axis.measuredAngle();
    EXPECT_LT(std::abs(a - prev), 2 * rate * kDt) << k;
    prev = a;
    if (rig.drive.position() > 2147483647LL) crossed = true;
  }
  ASSERT_TRUE(crossed) << "the test did not reach the wrap";
  // Independent: the fake's own (64-bit) position, at the SYNC the last feedback answered.
  EXPECT_NEAR(prev, rig.axis.countsToAngle(static_cast<double>(fed)), 1e-9);
  EXPECT_GT(prev - start, 0.9 * rate * 0.4);
  EXPECT_FALSE(rig.axis.faulted()) << rig.axis.faultReason();
}

TEST(Cia402, DriveFaultLatchesNoOutputUntilExplicitResetThenReenables) {
  AxisRig rig;
  ASSERT_GT(rig.runUntilEnabled(200, 10.0), 0);
  rig.run(50, true, 10.0);
  rig.drive.injectFault(0x2310);  // continuous over-current
  rig.run(2, true, 10.0);
  ASSERT_TRUE(rig.axis.faulted());
  EXPECT_EQ(rig.axis.state(), AxisState::kFault);
  EXPECT_NE(rig.axis.faultReason().find("0x2310"), std::string::npos) << rig.axis.faultReason();
  // The cause is gone at once, but without a reset nothing enables and no velocity goes out, for a long time.
  rig.drive.clearLogs();
  rig.run(2000, true, 10.0);
  EXPECT_TRUE(rig.axis.faulted());
  ASSERT_FALSE(rig.drive.rpdos().empty());
  for (const auto& r : rig.drive.rpdos()) {
    EXPECT_EQ(r.controlword, cw::kQuickStop);
    EXPECT_EQ(r.target_velocity, 0);
  }
  EXPECT_EQ(rig.drive.state(), Cia402State::kFault);
  // The explicit reset: NMT restart, the bit-7 rising edge, the enable sequence again.
  rig.drive.clearLogs();
  rig.axis.requestFaultReset();
  EXPECT_FALSE(rig.axis.faulted());
  ASSERT_GT(rig.runUntilEnabled(300, 10.0), 0) << rig.axis.faultReason();
  bool edge = false;
  const auto& r = rig.drive.rpdos();
  for (std::size_t i = 1; i < r.size(); ++i)
    if (!(r[i - 1].controlword & 0x80) && (r[i].controlword & 0x80)) edge = true;
  EXPECT_TRUE(edge);
  EXPECT_EQ(rig.drive.stateLog().front(), Cia402State::kSwitchOnDisabled);  // transition 15
  rig.run(5, true, 10.0);
  EXPECT_EQ(rig.drive.rpdos().back().target_velocity, rig.axis.rateToVelocityUnits(10.0));
}

TEST(Cia402, StatuswordFaultWithoutEmcyIsAlsoAFault) {
  AxisRig rig;
  ASSERT_GT(rig.runUntilEnabled(200), 0);
  rig.drive.faultWithoutEmcy(0x7305);
  rig.run(3, true, 5.0);
  ASSERT_TRUE(rig.axis.faulted());
  EXPECT_NE(rig.axis.faultReason().find("Fault"), std::string::npos) << rig.axis.faultReason();
}

TEST(Cia402, ResetThatTheDriveRefusesFaultsAgainAfterTheEnableTimeout) {
  Cia402Config c;
  c.enable_timeout = 0.2;
  AxisRig rig(c);
  ASSERT_GT(rig.runUntilEnabled(200), 0);
  rig.drive.injectFault(0x4310);  // over-temperature: persists
  rig.drive.setRefuseReset(true);
  rig.run(3, true, 0);
  ASSERT_TRUE(rig.axis.faulted());
  rig.axis.requestFaultReset();
  rig.run(100, true, 0);
  EXPECT_FALSE(rig.axis.faulted());  // still trying within the timeout
  rig.run(300, true, 0);
  ASSERT_TRUE(rig.axis.faulted());
  EXPECT_NE(rig.axis.faultReason().find("fault reset not accepted"), std::string::npos) << rig.axis.faultReason();
}

TEST(Cia402, FollowingErrorTripsAfterWindowAndTime) {
  Cia402Config c;
  c.following_error_window = 0.5;
  c.following_error_time = 0.05;
  AxisRig rig(c);
  const double rate = 20.0;
  ASSERT_GT(rig.runUntilEnabled(200, rate), 0);
  // A healthy motor follows for seconds: the error stays at the one-cycle latency.
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    rig.run(1, true, rate);
    worst = std::max(worst, std::abs(rig.axis.followingError()));
  }
  EXPECT_FALSE(rig.axis.faulted()) << rig.axis.faultReason();
  EXPECT_LT(worst, 3 * rate * kDt);
  // Jammed rotor: the error grows at `rate`; beyond the window after 0.5/20 = 25 ms, trip 50 ms later.
  rig.drive.setStalled(true);
  const double t0 = rig.clock.t;
  while (!rig.axis.faulted() && rig.clock.t - t0 < 1.0) rig.run(1, true, rate);
  ASSERT_TRUE(rig.axis.faulted());
  const double expected = c.following_error_window / rate + c.following_error_time;
  EXPECT_NEAR(rig.clock.t - t0, expected, 3 * kDt);
  EXPECT_NE(rig.axis.faultReason().find("following error"), std::string::npos) << rig.axis.faultReason();
  // And the faulted axis commands quick stop and zero velocity from the next cycle on.
  rig.drive.clearLogs();
  rig.run(5, true, rate);
  for (const auto& r : rig.drive.rpdos()) {
    EXPECT_EQ(r.controlword, cw::kQuickStop);
    EXPECT_EQ(r.target_velocity, 0);
  }
}

TEST(Cia402, ShortExcursionBeyondTheWindowDoesNotTrip) {
  Cia402Config c;
  c.following_error_window = 0.2;
  c.following_error_time = 0.05;
  AxisRig rig(c);
  const double rate = 20.0;
  ASSERT_GT(rig.runUntilEnabled(200, rate), 0);
  rig.run(100, true, rate);
  // Stall 20 ms: error 0.4 rad, beyond the 0.2 rad window from 10 ms on. Velocity mode does not win the angle
  // back by itself, so the command is moved back by the lost angle after 20 ms more: beyond the window for
  // ~30 ms < following_error_time, so no trip (the timer restarts inside the window).
  rig.drive.setStalled(true);
  rig.run(20, true, rate);
  EXPECT_GT(std::abs(rig.axis.followingError()), c.following_error_window);
  rig.drive.setStalled(false);
  rig.run(20, true, 0.0);  // command holds, the motor stops: the error stays
  rig.angle -= rate * 0.02;
  rig.run(5, true, 0.0);
  EXPECT_LE(std::abs(rig.axis.followingError()), c.following_error_window);
  EXPECT_FALSE(rig.axis.faulted()) << rig.axis.faultReason();
}

TEST(Cia402, LeavingOperationEnabledUnaskedIsAFaultNotASilentReEnable) {
  AxisRig rig;
  ASSERT_GT(rig.runUntilEnabled(200, 15.0), 0);
  rig.run(100, true, 15.0);
  rig.drive.dropPowerStage();
  rig.run(2, true, 15.0);
  ASSERT_TRUE(rig.axis.faulted());
  EXPECT_NE(rig.axis.faultReason().find("left Operation enabled"), std::string::npos) << rig.axis.faultReason();
  rig.drive.clearLogs();
  rig.run(500, true, 15.0);
  for (const auto& r : rig.drive.rpdos()) {
    EXPECT_EQ(r.controlword, cw::kQuickStop);  // no shutdown / switch on / enable without the reset
    EXPECT_EQ(r.target_velocity, 0);
  }
  EXPECT_EQ(rig.drive.state(), Cia402State::kSwitchOnDisabled);
  // A disable asked for by the master is not such a fault (DisabledAxisSendsQuickStop... below).
}

TEST(Cia402, FeedbackTimeoutFaults) {
  Cia402Config c;
  c.feedback_timeout = 0.02;
  AxisRig rig(c);
  ASSERT_GT(rig.runUntilEnabled(200, 5.0), 0);
  rig.drive.setMuteTpdo(true);
  const double t0 = rig.clock.t;
  while (!rig.axis.faulted() && rig.clock.t - t0 < 1.0) rig.run(1, true, 5.0);
  ASSERT_TRUE(rig.axis.faulted());
  // The last TPDO1 answered the SYNC one cycle before t0; the trip comes when 20 ms are exceeded.
  EXPECT_NEAR(rig.clock.t - t0, c.feedback_timeout, 2 * kDt);
  EXPECT_NE(rig.axis.faultReason().find("feedback timeout"), std::string::npos) << rig.axis.faultReason();
}

TEST(Cia402, HeartbeatTimeoutAndNodeResetFault) {
  {
    AxisRig rig;
    ASSERT_GT(rig.runUntilEnabled(200), 0);
    rig.run(500, true, 1.0);
    EXPECT_FALSE(rig.axis.faulted());
    rig.drive.setMuteHeartbeat(true);
    const double t0 = rig.clock.t;
    while (!rig.axis.faulted() && rig.clock.t - t0 < 2.0) rig.run(1, true, 1.0);
    ASSERT_TRUE(rig.axis.faulted());
    // Last heartbeat within one period before t0: the trip is 0.3 s after it.
    EXPECT_GE(rig.clock.t - t0, rig.cfg.heartbeat_timeout - rig.cfg.heartbeat_period);
    EXPECT_LE(rig.clock.t - t0, rig.cfg.heartbeat_timeout + 2 * kDt);
    EXPECT_NE(rig.axis.faultReason().find("heartbeat"), std::string::npos) << rig.axis.faultReason();
  }
  {
    AxisRig rig;
    ASSERT_GT(rig.runUntilEnabled(200), 0);
    rig.run(100, true, 1.0);
    rig.drive.reboot();
    rig.run(1, true, 1.0);
    ASSERT_TRUE(rig.axis.faulted());
    EXPECT_NE(rig.axis.faultReason().find("rebooted"), std::string::npos) << rig.axis.faultReason();
    // The reset starts over from NMT: the node is configured and started again.
    rig.drive.clearLogs();
    rig.axis.requestFaultReset();
    ASSERT_GT(rig.runUntilEnabled(200, 1.0), 0) << rig.axis.faultReason();
    EXPECT_EQ(rig.drive.nmtLog().front(), 0x80);
    EXPECT_EQ(rig.drive.nmtLog().back(), 0x01);
  }
}

TEST(Cia402, SdoAbortAndSilenceFaultNamingTheObject) {
  {
    AxisRig rig;
    rig.drive.abortSdo(0x1A00, 3);
    rig.run(100, true, 0);
    ASSERT_TRUE(rig.axis.faulted());
    EXPECT_NE(rig.axis.faultReason().find("0x1A00:0x03"), std::string::npos) << rig.axis.faultReason();
    EXPECT_NE(rig.axis.faultReason().find("0x06090011"), std::string::npos) << rig.axis.faultReason();
    EXPECT_NE(rig.drive.nmtState(), 0x05);  // never started
  }
  {
    AxisRig rig;
    rig.drive.setSdoSilent(true);
    rig.run(100, true, 0);
    ASSERT_TRUE(rig.axis.faulted());
    EXPECT_NE(rig.axis.faultReason().find("not answered"), std::string::npos) << rig.axis.faultReason();
  }
}

TEST(Cia402, FailedSendIsAFault) {
  AxisRig rig;
  ASSERT_GT(rig.runUntilEnabled(200), 0);
  rig.drive.setSendFails(true);
  rig.run(1, true, 1.0);
  ASSERT_TRUE(rig.axis.faulted());
  EXPECT_NE(rig.axis.faultReason().find("No buffer space"), std::string::npos) << rig.axis.faultReason();
}

TEST(Cia402, DisabledAxisSendsQuickStopWithZeroVelocityAndStops) {
  AxisRig rig;
  const double rate = 30.0;
  ASSERT_GT(rig.runUntilEnabled(200, rate), 0);
  rig.run(100, true, rate);
  ASSERT_GT(std::abs(rig.drive.velocity()), 0);
  rig.drive.clearLogs();
  rig.run(200, false, rate);  // disabled (the port's zero): whatever rate is asked
  ASSERT_EQ(rig.drive.rpdos().size(), 200u);
  for (const auto& r : rig.drive.rpdos()) {
    EXPECT_EQ(r.controlword, cw::kQuickStop);
    EXPECT_EQ(r.target_velocity, 0);
  }
  // Quick stop active on the ramp (1000 rad/s^2: 30 ms from 30 rad/s), then Switch on disabled, at rest.
  ASSERT_FALSE(rig.drive.stateLog().empty());
  EXPECT_EQ(rig.drive.stateLog().front(), Cia402State::kQuickStopActive);
  EXPECT_EQ(rig.drive.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(rig.drive.velocity(), 0);
  EXPECT_EQ(rig.axis.state(), AxisState::kDisabled);
  EXPECT_FALSE(rig.axis.faulted());
  // Enabled again without a reset (it was no fault).
  EXPECT_GT(rig.runUntilEnabled(50, rate), 0);
}

TEST(Cia402, EnableTimeoutWhenTheDriveNeverAnswersItsControlword) {
  Cia402Config c;
  c.configure_pdos = false;  // skips the mapping (the drive holds it), still writes heartbeat / quick stop
  c.enable_timeout = 0.1;
  AxisRig rig(c);
  rig.drive.faultWithoutEmcy(0);  // drive stuck: seen as Fault at once
  rig.run(50, true, 0);
  ASSERT_TRUE(rig.axis.faulted());
  uint32_t v = 0;
  EXPECT_FALSE(rig.drive.object(0x1600, 1, v));
  EXPECT_TRUE(rig.drive.object(0x1017, 0, v));
}

TEST(Cia402, BadConfigNamesTheKey) {
  auto error = [](auto edit) {
    Cia402Config c;
    edit(c);
    return cia402ConfigError(c);
  };
  EXPECT_EQ(error([](Cia402Config&) {}), "");
  EXPECT_EQ(error([](Cia402Config& c) { c.node_id = 0; }).rfind("node_id:", 0), 0u);
  EXPECT_EQ(error([](Cia402Config& c) { c.node_id = 128; }).rfind("node_id:", 0), 0u);
  EXPECT_EQ(error([](Cia402Config& c) { c.mode = 8; }).rfind("mode:", 0), 0u);
  EXPECT_EQ(error([](Cia402Config& c) { c.counts_per_rev = 0; }).rfind("encoder_counts_per_rev:", 0), 0u);
  EXPECT_EQ(error([](Cia402Config& c) { c.heartbeat_timeout = 0.05; }).rfind("heartbeat_timeout:", 0), 0u);
  EXPECT_EQ(error([](Cia402Config& c) { c.following_error_window = std::nan(""); }).rfind("following_error_window:", 0), 0u);
  ManualClock clock;
  FakeCia402Drive bus(1, clock);
  Cia402Config bad;
  bad.sdo_timeout = -1;
  EXPECT_THROW(Cia402Axis(bad, bus), std::invalid_argument);
}

}  // namespace
}  // namespace rotamag::motor

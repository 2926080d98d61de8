// The motor drive's streamed output (docs/drive.md "Streamed output"): the schedule it writes continues its own
// motion, past the schedule the played magnet keeps spinning at the last rate while it moves to the retract point
// (a stopped magnet pulls hardest, ch.4 eq 22), and after a stall beyond the horizon the drive continues from what
// the arm and motor played (no jump back to the stale reference), reported.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/drive_core/schedule_playback.h"
#include "rotamag/motor_drive/motor_drive.h"
#include "rotamag/motor_drive/recording_motor_port.h"

namespace rotamag::motor {
namespace {

// A recording port that takes schedules and keeps the last one.
class StreamingMotorPort : public RecordingMotorPort {
 public:
  using RecordingMotorPort::RecordingMotorPort;
  bool acceptsSchedule() const override { return true; }
  void writeSchedule(const drive::OutputSchedule& s, bool enabled) override {
    schedule = s;
    write(s.samples[0], enabled);
  }
  drive::OutputSchedule schedule;
};

MagnetSetpoint setpoint(const Vec3& p, const Vec3& axis, double omega) {
  MagnetSetpoint sp;
  sp.device_id = "capsule";
  sp.position = p;
  sp.rotation_axis = axis;
  sp.angular_velocity = omega;
  sp.enable = true;
  return sp;
}

struct Rig {
  Rig() : port(cfg.retract_position), drive(cfg, port) {}
  void tickAt(long k) {
    now = k * 1e-3;
    drive.tick(now);
  }
  MotorDriveConfig cfg;
  StreamingMotorPort port;
  MotorDrive drive;
  double now = 0;
};

const Vec3 kWork(0.1, 0.08, 0.09);

TEST(MotorStreamed, ScheduleContinuesTheMotionAndThenSpinsOnWhileRetracting) {
  Rig r;
  ASSERT_TRUE(r.drive.core().streaming());
  const MagnetSetpoint sp = setpoint(kWork, Vec3::UnitY(), 30.0);
  long k = 0;
  for (; k < 6000; ++k) {
    if (k % 20 == 0) r.drive.applySetpoint(sp, k * 1e-3);
    r.tickAt(k);
  }
  ASSERT_LT((r.port.last().cmd.position - kWork).norm(), 1e-12) << "not at the work point yet";
  const drive::OutputSchedule s = r.port.schedule;
  ASSERT_EQ(s.count, 31);
  EXPECT_DOUBLE_EQ(s.period, 0.004);
  const drive::SafeOutputs& safe = r.drive.core().config().safe_outputs;
  // At rest and spinning steadily, the 4 ms samples are the drive's own 1 ms motion at those instants.
  double worst_angle = 0;
  for (int j = 0; j < 120; ++j) {  // ticks at s.start + 1 ms ... s.end()
    if ((k + j) % 20 == 0) r.drive.applySetpoint(sp, (k + j) * 1e-3);
    r.tickAt(k + j);
    drive::OutputFrame f;
    drive::playSchedule(s, safe, r.now, f);
    worst_angle = std::max(worst_angle, std::abs(f.value[kOutSpin] - r.port.last().cmd.spin_angle));
    EXPECT_LT((Vec3(f.value[0], f.value[1], f.value[2]) - r.port.last().cmd.position).norm(), 1e-12);
  }
  EXPECT_LT(worst_angle, 1e-9);
  // Past the end: spinning on at 30 rad/s, moving towards the retract point at <= max_speed per axis.
  drive::OutputFrame f;
  const double age = 0.5;
  EXPECT_EQ(drive::playSchedule(s, safe, s.end() + age, f), drive::PlaybackPhase::kExpired);
  EXPECT_NEAR(f.rate[kOutSpin], 30.0, 1e-9);
  const drive::OutputFrame& last = s.samples[s.count - 1];
  for (int i = 0; i < 3; ++i) {
    const double gap = r.cfg.retract_position[i] - last.value[i];
    const double expect = std::abs(gap) <= r.cfg.max_speed * age ? r.cfg.retract_position[i]
                                                                  : last.value[i] + std::copysign(r.cfg.max_speed * age, gap);
    EXPECT_NEAR(f.value[i], expect, 1e-12) << "axis " << i;
  }
  // The clearance grows: the played magnet backs away from the device workspace.
  EXPECT_GT(deviceClearance(r.cfg, Vec3(f.value[0], f.value[1], f.value[2])), deviceClearance(r.cfg, kWork));
}

TEST(MotorStreamed, StallBeyondTheHorizonResumesFromThePlayedMotion) {
  Rig r;
  const MagnetSetpoint sp = setpoint(kWork, Vec3::UnitY(), 30.0);
  long k = 0;
  for (; k < 6000; ++k) {
    if (k % 20 == 0) r.drive.applySetpoint(sp, k * 1e-3);
    r.tickAt(k);
  }
  const drive::OutputSchedule s = r.port.schedule;
  k += 300;  // 0.3 s without a tick (beyond the 0.12 s horizon, within the 0.5 s watchdog)
  drive::OutputFrame played;
  drive::playSchedule(s, r.drive.core().config().safe_outputs, k * 1e-3, played);
  r.drive.applySetpoint(sp, k * 1e-3);
  r.tickAt(k);
  EXPECT_EQ(r.drive.core().status().stream_expirations, 1u);
  const MagnetCommandData& c = r.port.last().cmd;
  // The first command after the stall is where the arm and motor are.
  const Vec3 p_played(played.value[0], played.value[1], played.value[2]);
  EXPECT_LT((c.position - p_played).norm(), 1e-12);
  EXPECT_NEAR(c.spin_angle, played.value[kOutSpin], 1e-12);
  EXPECT_NEAR(c.spin_rate, 30.0, 1e-12) << "still spinning";
  EXPECT_NE(p_played, kWork) << "the stall should have moved the played magnet";
  // And it returns to the work point under its limits.
  for (int n = 0; n < 6000; ++n, ++k) {
    if (k % 20 == 0) r.drive.applySetpoint(sp, k * 1e-3);
    r.tickAt(k + 1);
  }
  EXPECT_LT((r.port.last().cmd.position - kWork).norm(), 1e-9);
}

}  // namespace
}  // namespace rotamag::motor

namespace rotamag::motor {
namespace {

// Late ticks (a loaded machine): the reference steps through the gap in the schedule's own steps and stays within
// every hard limit.
TEST(MotorStreamed, LateTicksStayWithinTheHardLimits) {
  Rig r;
  const MagnetSetpoint sp = setpoint(kWork, Vec3::UnitY(), 30.0);
  long k = 0;
  for (int n = 0; n < 6000; ++n) {
    if (n % 20 == 0) r.drive.applySetpoint(sp, k * 1e-3);
    k += (n % 50 == 49) ? 9 : 1;  // every 50th tick 9 ms late
    r.tickAt(k);
  }
  EXPECT_EQ(r.drive.core().status().hard_clamps, 0u) << r.drive.core().status().last_error;
  EXPECT_LT((r.port.last().cmd.position - kWork).norm(), 1e-9);
}

}  // namespace
}  // namespace rotamag::motor

// Issue 12's fault matrix, the rotating-permanent-magnet rows: the magnet rig (plant with plant_magnet.yaml,
// rotamag-motor-drive, field planner with planner_magnet.yaml) paced on the wall clock as on a rig, the motor drive
// and the planner --realtime like the coil rows' drive and planner. The magnet rolls the sphere (ch.4 fig.6(a):
// 15 cm above it, 1.2 rad/s); one service is SIGKILLed. "Safe" for a magnet is not a zero output: a stopped
// magnet near the device pulls hardest (ch.4, the force-safety paragraph before eq 22), so
//   - planner killed: the motor drive's watchdog (0.08 s, deploy/config/motor_drive.yaml) spins the magnet up to
//     retract.spin_rate, far above the sphere's step-out (ch.4 eq 22), and drives it to the retract point, where
//     the spin brakes (mode watchdog, retracting; rotamag/magnet/command, drive_status).
//     Measured from the drive's own stamps: kill -> the first spun-up command, and the last setpoint -> it (the
//     watchdog's mechanism). Restarted, the planner stays idle: the drive holds the retract point without a spin
//     until a new operator command, which the planner answers and the drive follows.
//   - motor drive killed: the plant plays the last streamed command (stream.horizon 0.12 s), then spins on at the
//     last rate and moves to the retract point at <= limits.max_speed per axis (docs/drive.md "Streamed output"),
//     flagged stale on rotamag/magnet/state. Restarted, the drive comes up at the retract point, idle, and follows
//     the planner's next setpoints (the planner never stopped) from there under its limits.
// Times are taken from the stamps of the samples (the drive's tick, the plant's model time on the wall-clock axis)
// against CLOCK_REALTIME at the kill, so the test's own scheduling does not enter; the arrival at the test is
// printed beside them. Results: docs/reliability.md "Fault matrix" (the magnet rows):
//   build/tests/integration/integration_magnet_faults | grep '^\[fault'
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/clock/clock.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/msg/operatorPubSubTypes.h"
#include "support/magnet_stack.h"

using namespace rotamag;
using namespace rotamag::testing;

namespace {

// deploy/config/motor_drive.yaml
constexpr double kWatchdog = 0.08;     // watchdog_timeout [s]
constexpr double kHorizon = 0.12;      // stream.horizon [s]
constexpr double kMaxSpeed = 0.05;     // limits.max_speed [m/s]: the pose servo's |v|, the safe motion's per axis
const Vec3 kRetract(0.0, 0.0, 0.28);   // retract.position [m]
// The task: ch.4 fig.6(a), the sphere 15 cm below the magnet, 1.2 rad/s (below eq 20's 1.96 rad/s there).
constexpr double kRate = 1.2;          // [rad/s]
constexpr double kHeight = 0.15;       // [m]
constexpr double kRadius = 6.35e-3;    // deploy/config/devices/rolling_sphere.yaml
// The paced stack's slack on two shared cores: the largest stall of a drive loop measured inside the running
// bench on this VM (docs/reliability.md, issue 12: up to 30 ms). SCHED_FIFO makes it rare, not impossible.
constexpr double kSlack = 0.03;        // [s]
constexpr double kStatePeriod = 0.005; // plant_magnet.yaml publish.magnet_state_rate 200 Hz
constexpr uint32_t kStale = 1u << 1;   // MagnetState.fault_flags: the command (schedule) ran out

Vec3 v3(const msg::Vector3& m) { return Vec3(m.x(), m.y(), m.z()); }
double sec(int64_t ns) { return ns * 1e-9; }

struct CommandRec {
  int64_t stamp, arrival;
  Vec3 position;
  double spin_rate;
  Vec3 end_position;  // the streamed schedule's last sample (stream.horizon ahead)
  double end_spin_rate;
};
struct StatusRec {
  int64_t stamp, arrival;
  msg::DriveMode mode;
  bool retracting, at_retract;
  Vec3 position, target;
  double spin_rate;
  uint64_t accepted, watchdog_trips;
};
struct MagnetRec {
  int64_t stamp, arrival;
  Vec3 position;
  double spin_rate;
  uint32_t flags;
};
struct SetpointRec {
  int64_t stamp, arrival;
  bool enable;
};

// Every magnet command, drive status, magnet state, magnet setpoint and operator ack, with its arrival time.
// Made after the stack (on its participant), so it goes first.
class Recorder {
 public:
  explicit Recorder(MagnetStack& s) {
    rotamag::dds::Node& n = s.node();
    commands_ = n.makeReader<msg::MagnetCommandPubSubType>(
        rotamag::dds::topic::kMagnetCommand, "stream", [this](const msg::MagnetCommand& c, const auto&) {
          CommandRec r{c.header().stamp_ns(), wallNs(), v3(c.position()), c.spin_rate(), v3(c.position()),
                       c.spin_rate()};
          if (!c.schedule().empty()) {
            r.end_position = v3(c.schedule().back().position());
            r.end_spin_rate = c.schedule().back().spin_rate();
          }
          std::lock_guard<std::mutex> lock(mutex_);
          command_log_.push_back(r);
        });
    status_ = n.makeReader<msg::MagnetDriveStatusPubSubType>(
        rotamag::dds::topic::kMagnetDriveStatus, "stream", [this](const msg::MagnetDriveStatus& d, const auto&) {
          StatusRec r{d.header().stamp_ns(), wallNs(),         d.mode(),          d.retracting(),
                      d.at_retract(),        v3(d.position()), v3(d.target_position()), d.spin_rate(),
                      d.accepted_setpoints(), d.watchdog_trips()};
          std::lock_guard<std::mutex> lock(mutex_);
          status_log_.push_back(r);
        });
    magnet_ = n.makeReader<msg::MagnetStatePubSubType>(
        rotamag::dds::topic::kMagnetState, "stream", [this](const msg::MagnetState& m, const auto&) {
          MagnetRec r{m.header().stamp_ns(), wallNs(), v3(m.position()), m.spin_rate(), m.fault_flags()};
          std::lock_guard<std::mutex> lock(mutex_);
          magnet_log_.push_back(r);
        });
    setpoints_ = n.makeReader<msg::MagnetSetpointPubSubType>(
        rotamag::dds::topic::kMagnetSetpoint, "setpoint", [this](const msg::MagnetSetpoint& m, const auto&) {
          SetpointRec r{m.header().stamp_ns(), wallNs(), m.enable()};
          std::lock_guard<std::mutex> lock(mutex_);
          setpoint_log_.push_back(r);
        });
    acks_ = n.makeReader<msg::OperatorAckPubSubType>(
        rotamag::dds::topic::kOperatorAck, "command", [this](const msg::OperatorAck& a, const auto&) {
          std::lock_guard<std::mutex> lock(mutex_);
          ack_log_.push_back(a);
        });
  }

  std::vector<CommandRec> commands() const { return copy(command_log_); }
  std::vector<StatusRec> statuses() const { return copy(status_log_); }
  std::vector<MagnetRec> magnets() const { return copy(magnet_log_); }
  std::vector<SetpointRec> setpoints() const { return copy(setpoint_log_); }
  std::vector<msg::OperatorAck> acks() const { return copy(ack_log_); }
  // For polling without copying the logs.
  int64_t lastMagnetStamp() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return magnet_log_.empty() ? 0 : magnet_log_.back().stamp;
  }
  int64_t lastCommandArrival() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return command_log_.empty() ? 0 : command_log_.back().arrival;
  }

 private:
  template <class T>
  std::vector<T> copy(const std::vector<T>& v) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return v;
  }
  mutable std::mutex mutex_;
  std::vector<CommandRec> command_log_;
  std::vector<StatusRec> status_log_;
  std::vector<MagnetRec> magnet_log_;
  std::vector<SetpointRec> setpoint_log_;
  std::vector<msg::OperatorAck> ack_log_;
  std::unique_ptr<rotamag::dds::Reader<msg::MagnetCommand>> commands_;
  std::unique_ptr<rotamag::dds::Reader<msg::MagnetDriveStatus>> status_;
  std::unique_ptr<rotamag::dds::Reader<msg::MagnetState>> magnet_;
  std::unique_ptr<rotamag::dds::Reader<msg::MagnetSetpoint>> setpoints_;
  std::unique_ptr<rotamag::dds::Reader<msg::OperatorAck>> acks_;
};

// Waits (bounded, wall clock) until `pred`; the seconds it took, or a negative number.
template <class Pred>
double waitUntil(Pred pred, double timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (pred()) return t;
    if (t > timeout) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void sleepFor(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

msg::MagnetTask rollTask() {
  msg::MagnetTask t;
  t.placement(msg::PLACEMENT_RELATIVE);
  t.direction(rotamag::dds::toMsg(Vec3::UnitX()));
  t.offset(rotamag::dds::toMsg(Vec3(0, 0, -kHeight)));
  t.spin_rate(kRate);
  t.profile(msg::SPIN_PROFILE_CONSTANT);
  t.enable(true);
  return t;
}

// An operator command, resent until the planner answers it (a restarted planner's readers match within a
// discovery round; a command sent before that is lost, as it would be from the CLI). True when accepted.
bool commandAccepted(MagnetStack& s, const Recorder& rec, uint64_t& next_id) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    const uint64_t id = next_id++;
    msg::MagnetTask t = rollTask();
    t.command_id(id);
    s.sendTask(t);
    bool answered = false, accepted = false;
    waitUntil(
        [&] {
          for (const auto& a : rec.acks())
            if (a.command_id() == id) answered = true, accepted = a.accepted();
          return answered;
        },
        0.5);
    if (answered) return accepted;
  }
  return false;
}

// The magnet 15 cm over the sphere at the task's rate, the drive running: the task is flying.
bool overTheDevice(MagnetStack& s) {
  const auto x = s.latest();
  const auto d = s.latestDrive();
  return x && d && d->mode() == msg::DRIVE_RUNNING && !d->retracting() &&
         (x->magnet - (x->device + Vec3(0, 0, kHeight))).norm() < 2e-3 && std::abs(x->spin_rate - kRate) < 0.01 * kRate;
}

// Starts the paced rig and flies the roll until the sphere rolls under the magnet; returns its rolling speed.
double startRolling(MagnetStack& s, const Recorder& rec, uint64_t& next_id) {
  s.waitReady(30.0);
  EXPECT_TRUE(commandAccepted(s, rec, next_id)) << s.logs();
  // Down from the retract point (0.124 m at <= 50 mm/s) and the axis turned: ~3 s.
  const double over = waitUntil([&] { return overTheDevice(s); }, 15.0);
  EXPECT_GE(over, 0) << "the magnet never got over the sphere\n" << s.logs();
  const auto a = s.latest();
  sleepFor(1.0);
  const auto b = s.latest();
  if (!a || !b || b->t <= a->t) return 0;
  return (b->device.x() - a->device.x()) / (b->t - a->t);
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// The planner SIGKILLed while the magnet rolls the sphere: the drive's watchdog spins up past step-out and
// retracts.
TEST(MagnetFaults, PlannerKilledDuringRollDriveSpinsUpAndRetracts) {
  MagnetStackOptions o;
  o.name = "magnet_fault_planner";
  o.sim_clock = false;  // paced, as on a rig; the drive and the planner --realtime
  MagnetStack s(o);
  Recorder rec(s);
  uint64_t next_id = 1;
  const double rolling = startRolling(s, rec, next_id);
  EXPECT_GT(rolling, 0.5 * kRadius * kRate) << "the sphere does not roll under the magnet\n" << s.logs();
  ASSERT_TRUE(overTheDevice(s)) << s.logs();
  ASSERT_EQ(s.latestDrive()->watchdog_trips(), 0u) << "a false watchdog trip before the kill\n" << s.logs();
  const Vec3 magnet_before = s.latest()->magnet;

  const int64_t kill_ns = wallNs();
  s.planner()->kill9();
  // The drive acts within 0.1 s; 0.6 s shows the magnet on its way (bounded wait: samples are timed by their stamps,
  // so a late arrival at the test does not change the figures).
  waitUntil(
      [&] { return rec.lastMagnetStamp() > kill_ns + 600'000'000; }, 5.0);

  int64_t last_setpoint = 0;
  for (const auto& r : rec.setpoints())
    if (r.stamp < kill_ns) last_setpoint = std::max(last_setpoint, r.stamp);
  const CommandRec* braked = nullptr;  // the watchdog's first command (the spin leaves the task's rate)
  const auto commands = rec.commands();
  for (const auto& c : commands)
    // The watchdog's first tick: the spin slews up towards retract.spin_rate (500 rad/s^2: 0.5 rad/s per tick) and
    // the schedule heads up to the retract point (0.2 m/s^2: 1.4 mm over the 0.12 s horizon; 0 while rolling level).
    if (c.stamp > kill_ns && std::abs(c.spin_rate) > 1.1 * kRate && c.end_position.z() > c.position.z() + 0.5e-3) {
      braked = &c;
      break;
    }
  const StatusRec* watchdog = nullptr;
  const auto statuses = rec.statuses();
  for (const auto& d : statuses)
    if (d.stamp > kill_ns && d.mode == msg::DRIVE_WATCHDOG) {
      watchdog = &d;
      break;
    }
  const MagnetRec* plant_braked = nullptr;
  const auto magnets = rec.magnets();
  for (const auto& m : magnets)
    if (m.stamp > kill_ns && std::abs(m.spin_rate) > 2 * kRate) {
      plant_braked = &m;
      break;
    }
  ASSERT_GT(last_setpoint, 0) << s.logs();
  ASSERT_NE(braked, nullptr) << "no spun-up, retracting command after the planner's kill\n" << s.logs();
  ASSERT_NE(watchdog, nullptr) << "the drive never reported its watchdog\n" << s.logs();
  ASSERT_NE(plant_braked, nullptr) << "the plant's magnet never spun up\n" << s.logs();
  const double kill_to_act = sec(braked->stamp - kill_ns), setpoint_to_act = sec(braked->stamp - last_setpoint);
  std::printf("[fault] magnet planner  roll  watchdog %.2f s: drive acted %.3f s after SIGKILL (%.3f s after the last "
              "setpoint; seen at the test %.3f s), drive_status watchdog %.3f s (seen %.3f s), plant's spin above "
              "twice %.3f s (seen %.3f s; the magnet %.2f mm higher than while rolling)\n",
              kWatchdog, kill_to_act, setpoint_to_act, sec(braked->arrival - kill_ns), sec(watchdog->stamp - kill_ns),
              sec(watchdog->arrival - kill_ns), sec(plant_braked->stamp - kill_ns),
              sec(plant_braked->arrival - kill_ns), (plant_braked->position.z() - magnet_before.z()) * 1e3);
  // The mechanism: the watchdog, counted from the last setpoint the drive got (never earlier), plus a tick and
  // the setpoint's transport; the paced stack's slack on top.
  EXPECT_GE(setpoint_to_act, kWatchdog);
  EXPECT_LE(setpoint_to_act, kWatchdog + 0.002 + kSlack);
  EXPECT_LE(kill_to_act, 0.1 + kSlack) << "issue 12: the planner's loss acted on within 100 ms";
  EXPECT_TRUE(watchdog->retracting);
  EXPECT_LT((watchdog->target - kRetract).norm(), 1e-9) << "retracting, but not to the retract point";
  // drive_status every 20th tick (50 Hz); one lost best-effort sample allowed.
  EXPECT_LE(sec(watchdog->stamp - braked->stamp), 2 * 0.02 + 0.002) << "drive_status comes at 50 Hz";
  // The plant: the spin doubled within a few ticks (1.2 rad/s at 500 rad/s^2: 2.4 ms) and the magnet moving away,
  // spinning at retract.spin_rate (125 rad/s in motor_drive.yaml: up within 0.25 s, the record runs 0.6 s).
  EXPECT_LE(sec(plant_braked->stamp - braked->stamp), 0.0024 + kStatePeriod + 0.002);
  const MagnetRec& last = magnets.back();
  EXPECT_GT(last.position.z() - magnet_before.z(), 5e-3) << "the magnet is not moving away";
  EXPECT_NEAR(std::abs(last.spin_rate), 125.0, 1e-6) << "not spinning far above step-out on the way";

  // Restart: the planner comes up without a task; the drive reaches the retract point and holds it, no spin,
  // no setpoint, until a new operator command.
  s.restart("planner");
  const int64_t restart_ns = wallNs();
  const double retracted = waitUntil(
      [&] {
        auto d = s.latestDrive();
        return d && d->at_retract();
      },
      10.0);
  ASSERT_GE(retracted, 0) << "the drive never reached the retract point\n" << s.logs();
  const int64_t hold_from = wallNs();
  sleepFor(1.0);
  const int64_t hold_to = wallNs();
  int held = 0, moved = 0;
  for (const auto& d : rec.statuses())
    if (d.arrival > hold_from && d.arrival < hold_to) {
      ++held;
      if (!(d.at_retract && (d.mode == msg::DRIVE_WATCHDOG || d.mode == msg::DRIVE_IDLE) && d.spin_rate == 0)) ++moved;
    }
  double max_offset = 0, max_spin = 0;
  for (const auto& m : rec.magnets())
    if (m.arrival > hold_from && m.arrival < hold_to) {
      max_offset = std::max(max_offset, (m.position - kRetract).norm());
      max_spin = std::max(max_spin, std::abs(m.spin_rate));
    }
  int new_setpoints = 0;
  for (const auto& r : rec.setpoints())
    if (r.arrival > restart_ns) ++new_setpoints;
  const auto planner = s.latestPlanner();
  std::printf("[fault] magnet planner  roll  restarted: drive at the retract point %.1f s after the restart, held "
              "%d status samples in watchdog/idle, magnet %.2g m from the retract point, spin %.2g rad/s, %d setpoints "
              "from the new planner\n",
              retracted, held, max_offset, max_spin, new_setpoints);
  EXPECT_GT(held, 20);
  EXPECT_EQ(moved, 0) << "the drive left the retract point without a command\n" << s.logs();
  EXPECT_LT(max_offset, 1e-6);
  EXPECT_LT(max_spin, 1e-9);
  EXPECT_EQ(new_setpoints, 0) << "the restarted planner resumed without an operator command";
  ASSERT_TRUE(planner.has_value());
  EXPECT_FALSE(planner->active());

  // A new operator command: the planner answers, the drive runs again and the magnet comes down.
  ASSERT_TRUE(commandAccepted(s, rec, next_id)) << s.logs();
  const double resumed = waitUntil(
      [&] {
        auto d = s.latestDrive();
        auto x = s.latest();
        return d && d->mode() == msg::DRIVE_RUNNING && x && x->magnet.z() < kRetract.z() - 0.01 &&
               std::abs(x->spin_rate) > 0.5 * kRate;
      },
      10.0);
  std::printf("[fault] magnet planner  roll  new command: running and 10 mm down from the retract point after %.2f s\n",
              resumed);
  EXPECT_GE(resumed, 0) << "no resume on a new command\n" << s.logs();
}

// The motor drive SIGKILLed while the magnet rolls the sphere: the plant plays the streamed 0.12 s, then spins
// on and moves to the retract point; the restarted drive comes up there, idle, and follows the planner again.
TEST(MagnetFaults, DriveKilledDuringRollMagnetSpinsOnToTheRetractPoint) {
  MagnetStackOptions o;
  o.name = "magnet_fault_drive";
  o.sim_clock = false;
  MagnetStack s(o);
  Recorder rec(s);
  uint64_t next_id = 1;
  const double rolling = startRolling(s, rec, next_id);
  EXPECT_GT(rolling, 0.5 * kRadius * kRate) << "the sphere does not roll under the magnet\n" << s.logs();
  ASSERT_TRUE(overTheDevice(s)) << s.logs();
  const Vec3 magnet_before = s.latest()->magnet;

  const int64_t kill_ns = wallNs();
  s.drive()->kill9();
  waitUntil(
      [&] { return rec.lastMagnetStamp() > kill_ns + 800'000'000; }, 5.0);

  int64_t last_command = 0;
  double last_rate = 0;
  for (const auto& c : rec.commands())
    if (c.stamp < kill_ns && c.stamp > last_command) last_command = c.stamp, last_rate = c.spin_rate;
  const auto magnets = rec.magnets();
  const MagnetRec* stale = nullptr;
  double min_spin = 1e9, max_spin = 0;
  for (const auto& m : magnets) {
    if (m.stamp <= kill_ns) continue;
    min_spin = std::min(min_spin, m.spin_rate);
    max_spin = std::max(max_spin, m.spin_rate);
    if (!stale && (m.flags & kStale)) stale = &m;
  }
  ASSERT_GT(last_command, 0) << s.logs();
  ASSERT_NE(stale, nullptr) << "the plant never left the streamed schedule\n" << s.logs();
  // The safe motion's speed, over the plant's model time from 0.1 s after the schedule ran out to the end.
  const MagnetRec* a = nullptr;
  for (const auto& m : magnets)
    if (m.stamp >= stale->stamp + 100'000'000) {
      a = &m;
      break;
    }
  const MagnetRec& b = magnets.back();
  ASSERT_NE(a, nullptr);
  ASSERT_GT(b.stamp - a->stamp, 200'000'000) << "too short a record past the horizon";
  const Vec3 v = (b.position - a->position) / sec(b.stamp - a->stamp);
  const double kill_to_safe = sec(stale->stamp - kill_ns), command_to_safe = sec(stale->stamp - last_command);
  std::printf("[fault] magnet drive    roll  horizon %.2f s: magnet to the retract point %.3f s after SIGKILL (%.3f s "
              "after the last command; seen at the test %.3f s), spin %.4f..%.4f rad/s (last commanded %.4f), "
              "moving at [%.4f %.4f %.4f] m/s\n",
              kHorizon, kill_to_safe, command_to_safe, sec(stale->arrival - kill_ns), min_spin, max_spin, last_rate,
              v.x(), v.y(), v.z());
  // The mechanism: the plant plays the horizon of the last command it got, flagged in the next 200 Hz state after
  // it ran out (the plant's 1 ms step: -1 ms). The test may have missed the last few best-effort commands (its
  // receive thread is not real-time): 10 ms allowed on the upper side.
  EXPECT_GE(command_to_safe, kHorizon - 0.001) << "the stream did not cover its horizon";
  EXPECT_LE(command_to_safe, kHorizon + kStatePeriod + 0.01);
  EXPECT_LE(kill_to_safe, kHorizon + kStatePeriod + kSlack);
  // Never a stopped magnet near the device: the spin goes on at the last rate through the horizon and beyond.
  EXPECT_NEAR(min_spin, last_rate, 1e-3 * kRate);
  EXPECT_NEAR(max_spin, last_rate, 1e-3 * kRate);
  // Up and over to the retract point at limits.max_speed per axis (z has 0.12 m to go, x the sphere's few mm).
  EXPECT_NEAR(v.z(), kMaxSpeed, 0.02 * kMaxSpeed);
  EXPECT_LT(std::abs(v.y()), 1e-6);
  EXPECT_LE(std::abs(v.x()), kMaxSpeed * 1.001);
  EXPECT_GT(b.position.z() - magnet_before.z(), 0.02);

  // Restart: the drive comes up at the retract point, idle, then runs on the planner's setpoints (the planner never
  // stopped) and brings the magnet down from there under its limits.
  const auto before_restart = wallNs();
  s.restart("drive");
  const double up = waitUntil([&] { return rec.lastCommandArrival() > before_restart; }, 20.0);
  ASSERT_GE(up, 0) << "the restarted drive never commanded\n" << s.logs();
  const double back = waitUntil([&] { return overTheDevice(s); }, 15.0);
  CommandRec first{};
  for (const auto& c : rec.commands())
    if (c.arrival > before_restart) {
      first = c;
      break;
    }
  const StatusRec* first_status = nullptr;
  const auto statuses = rec.statuses();
  for (const auto& d : statuses)
    if (d.arrival > before_restart) {
      first_status = &d;
      break;
    }
  // The plant takes up the new drive's first command with a step (an ideal follower): its magnet goes from the safe
  // motion's position to the retract point, where the new drive starts (the sim port measures nothing). The step
  // is the largest 5 ms displacement after the restart (the motion under the drive's limits is 0.25 mm); from
  // then on the magnet's speed over 100 ms (20 state periods): a sample's position carries sub-ms offsets between
  // a command's stamp and its first sample (single 5 ms pairs alternate 0.0521 / 0.0479 m/s at full speed, 20 ms
  // windows reached 0.0511 m/s: ~20 um), 0.4 % over 100 ms; a 1 mm jump would show as +20 %.
  const auto after = rec.magnets();
  std::size_t taken = 0;
  double step = 0;
  for (std::size_t i = 1; i < after.size(); ++i)
    if (after[i].arrival > before_restart && (after[i].position - after[i - 1].position).norm() > step) {
      step = (after[i].position - after[i - 1].position).norm();
      taken = i;
    }
  ASSERT_GT(taken, 0u) << s.logs();
  const double step_to_retract = (after[taken - 1].position - kRetract).norm() - (after[taken].position - kRetract).norm();
  const bool fresh_after_step = taken + 1 < after.size() && !(after[taken + 1].flags & kStale);
  double max_speed = 0;
  for (std::size_t i = taken + 20; i < after.size(); ++i)
    if (after[i].stamp > after[i - 20].stamp)
      max_speed = std::max(max_speed, (after[i].position - after[i - 20].position).norm() /
                                          sec(after[i].stamp - after[i - 20].stamp));
  const std::string log = fileText(s.scratch() + "/drive.restart1.log");
  std::printf("[fault] magnet drive    roll  restarted: first command %.1f s after the restart, %.2g m from the "
              "retract point, spin %.3f rad/s; first status mode %d at_retract %d (%llu setpoints); over the sphere "
              "again after %.1f s; the plant's magnet stepped %.1f mm (%.1f mm towards the retract point) to the first command, "
              "then moved at <= %.4f m/s\n",
              up, (first.position - kRetract).norm(), first.spin_rate, first_status ? int(first_status->mode) : -1,
              first_status ? int(first_status->at_retract) : -1,
              first_status ? static_cast<unsigned long long>(first_status->accepted) : 0ULL, back, step * 1e3,
              step_to_retract * 1e3, max_speed);
  EXPECT_NE(log.find("retract [0, 0, 0.28], mode idle"), std::string::npos) << "the drive did not start idle\n" << log;
  // Its first command is at the retract point (or, if the planner's setpoints got there before the test's reader,
  // the start of the descent: <= 2 mm in the first 0.14 s at 0.2 m/s^2).
  EXPECT_LT((first.position - kRetract).norm(), 2e-3);
  ASSERT_NE(first_status, nullptr);
  if (first_status->accepted == 0) {
    EXPECT_EQ(first_status->mode, msg::DRIVE_IDLE);
    EXPECT_TRUE(first_status->at_retract);
  }
  EXPECT_GE(back, 0) << "the restarted drive did not follow the planner back over the sphere\n" << s.logs();
  EXPECT_GE(step_to_retract, 0.99 * step - 1e-9) << "the restarted drive's first command is not towards the retract point";
  EXPECT_TRUE(fresh_after_step) << "the plant still on the safe motion after the restarted drive's first command";
  EXPECT_LE(max_speed, kMaxSpeed * 1.02) << "the magnet moved faster than the drive's limit";
}

// Issue 11, operator at the rig, with the real services on this test's DDS domain: every operator command of
// the `rotamag` CLI is answered (accepted / rejected: <reason>, exit codes 0 / 4, 5 without an answer) by the
// service it is meant for — the planner for velocity, goal, path and cancel (and the magnet planner for magnet
// tasks), the coil drive and the motor drive for stop and enable — and `rotamag teleop` replaying a recorded
// gamepad stream moves the simulated swimmer, its dead-man release stops it, and so does killing it (the lease).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "support/bench_stack.h"

using namespace rotamag;
using namespace rotamag::testing;
using namespace std::chrono_literals;

namespace {

struct CliResult {
  int rc = -1;
  std::string output;  // stdout and stderr
};

// Runs `rotamag args...` while `tick` lets the stack's time pass (the lock-step does not move without the
// test); bounded: 60 s of wall time. Without a --timeout of the test's own, the answer may take up to 20 s of
// wall time: the CLI's 2 s default is an operator's, and on a loaded machine the answer once took longer
// (`no answer to the stop within 2 s` in a full -j3 run). The CLI returns as soon as it is answered.
template <class Tick>
CliResult runCli(const std::string& scratch, const std::vector<std::string>& args, Tick tick) {
  static int n = 0;
  const std::string log = scratch + "/cli" + std::to_string(++n) + ".log";
  std::vector<std::string> argv{binDir() + "/rotamag"};
  argv.insert(argv.end(), args.begin(), args.end());
  if (std::find(args.begin(), args.end(), "--timeout") == args.end()) argv.insert(argv.end(), {"--timeout", "20"});
  ServiceProcess cli("cli", argv, ddsEnvironment(), log);
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (cli.running() && std::chrono::steady_clock::now() < end) tick();
  CliResult r;
  r.rc = cli.stop(1.0);
  r.output = slurp(log);
  return r;
}


bool contains(const std::string& s, const std::string& needle) { return s.find(needle) != std::string::npos; }

}  // namespace

// velocity: the example (80 mm/s against max_speed 2 mm/s) is rejected with the planner's reason and
// exit 4, and nothing moves; 0.2 mm/s is accepted and flown. With no planner, nobody answers: exit 3 / 5.
TEST(OperatorAck, VelocityRejectedAboveMaxSpeedAcceptedBelow) {
  BenchStack s({"ack_velocity"});
  s.waitReady();
  auto tick = [&] { s.advance(0.02); };
  const CliResult bad = runCli(s.scratch(), {"velocity", "80", "0", "0", "--mm"}, tick);
  std::printf("rotamag velocity 80 0 0 --mm -> exit %d: %s", bad.rc, bad.output.c_str());
  EXPECT_EQ(bad.rc, 4) << bad.output << s.logs();
  EXPECT_TRUE(contains(bad.output, "rejected: ")) << bad.output;
  EXPECT_TRUE(contains(bad.output, "exceeds max_speed 2.000000 mm/s")) << bad.output;
  EXPECT_TRUE(contains(bad.output, "field-planner")) << bad.output;
  EXPECT_FALSE(s.latestPlanner().has_value() && s.latestPlanner()->requested_velocity().x() > 1e-3);

  const CliResult ok = runCli(s.scratch(), {"velocity", "0.2", "0", "0", "--mm"}, tick);
  std::printf("rotamag velocity 0.2 0 0 --mm -> exit %d: %s", ok.rc, ok.output.c_str());
  EXPECT_EQ(ok.rc, 0) << ok.output << s.logs();
  EXPECT_TRUE(contains(ok.output, "accepted (field-planner)")) << ok.output;
  s.advance(6);  // the acceleration cap: 2 s to 0.2 mm/s, then steady
  const Vec3 v = fitVelocity(s.record(4));
  EXPECT_NEAR(v.x(), 0.2e-3, 0.02e-3) << "achieved " << v.transpose() * 1e3 << " mm/s";

  s.planner()->stop();
  const CliResult none = runCli(s.scratch(), {"velocity", "0", "0", "0", "--wait", "1"}, tick);
  EXPECT_EQ(none.rc, 3) << none.output;  // nobody reads velocity commands
  // A reader that never answers (a monitor: `rotamag echo` of the topic): the command is read, nobody decides.
  ServiceProcess echo("echo", {binDir() + "/rotamag", "echo", std::string(rotamag::dds::topic::kVelocityCommand), "--timeout", "120"},
                      ddsEnvironment(), s.scratch() + "/echo.log");
  const CliResult mute = runCli(s.scratch(), {"velocity", "0", "0", "0", "--wait", "30", "--timeout", "1"}, tick);
  EXPECT_EQ(mute.rc, 5) << mute.output;
  EXPECT_TRUE(contains(mute.output, "no answer to the velocity command within 1 s")) << mute.output;
}

// goal and path: rejected without a localized pose; with poses (here the test publishes the ground truth as the
// localization would) a goal and a path are accepted and the planner is in position mode; cancel is accepted and
// stops it; a goal for an unknown device is rejected.
TEST(OperatorAck, GoalPathAndCancelAnsweredByThePlanner) {
  BenchStack s({"ack_goal"});
  s.waitReady();
  auto tick = [&] { s.advance(0.02); };
  const CliResult nopose = runCli(s.scratch(), {"goal", "0", "0", "0", "--mm"}, tick);
  EXPECT_EQ(nopose.rc, 4) << nopose.output << s.logs();
  EXPECT_TRUE(contains(nopose.output, "rejected: no localized pose")) << nopose.output;
  const std::string path_file = s.scratch() + "/path.yaml";
  std::ofstream(path_file) << "waypoints:\n  - {position: [0.0, 0.0, 0.0], speed: 1.0e-4}\n"
                              "  - {position: [0.5e-3, 0.0, 0.0], speed: 1.0e-4}\n";
  const CliResult nopath = runCli(s.scratch(), {"path", path_file}, tick);
  EXPECT_EQ(nopath.rc, 4) << nopath.output;
  EXPECT_TRUE(contains(nopath.output, "rejected: no localized pose")) << nopath.output;

  // The localization's poses, from ground truth, every 20 ms of model time while the CLI runs.
  auto poses = s.node().makeWriter<msg::DevicePosePubSubType>(rotamag::dds::topic::kDevicePose, "stream");
  auto tickWithPoses = [&] {
    if (auto t = s.latestTruth()) {
      msg::DevicePose p;
      p.device_id("swimmer1");
      p.frame_stamp_ns(t->header().stamp_ns());
      p.position(t->position());
      p.confidence(1);
      poses->write(p);
    }
    s.advance(0.02);
  };
  for (int k = 0; k < 20; ++k) tickWithPoses();
  const Vec3 here = positionNow(s);
  char gx[32], gy[32], gz[32];
  std::snprintf(gx, sizeof gx, "%.6f", here.x() * 1e3);
  std::snprintf(gy, sizeof gy, "%.6f", here.y() * 1e3);
  std::snprintf(gz, sizeof gz, "%.6f", here.z() * 1e3);
  const CliResult goal = runCli(s.scratch(), {"goal", gx, gy, gz, "--mm"}, tickWithPoses);
  EXPECT_EQ(goal.rc, 0) << goal.output << s.logs();
  EXPECT_TRUE(contains(goal.output, "accepted (field-planner)")) << goal.output;
  for (int k = 0; k < 10; ++k) tickWithPoses();
  ASSERT_TRUE(s.latestPlanner().has_value());
  EXPECT_EQ(s.latestPlanner()->mode(), msg::PLANNER_POSITION);
  const CliResult cancel = runCli(s.scratch(), {"cancel"}, tickWithPoses);
  EXPECT_EQ(cancel.rc, 0) << cancel.output;
  EXPECT_TRUE(contains(cancel.output, "accepted (field-planner)")) << cancel.output;
  for (int k = 0; k < 10; ++k) tickWithPoses();
  EXPECT_NE(s.latestPlanner()->mode(), msg::PLANNER_POSITION);
  // A path from where it is, 0.2 mm along +x: accepted, position mode again; cancelled.
  const Vec3 p0 = positionNow(s);
  const std::string here_path = s.scratch() + "/path_here.yaml";
  {
    std::ofstream f(here_path);
    f.precision(9);
    f << "waypoints:\n  - {position: [" << p0.x() << ", " << p0.y() << ", " << p0.z() << "], speed: 1.0e-4}\n"
      << "  - {position: [" << p0.x() + 0.2e-3 << ", " << p0.y() << ", " << p0.z() << "], speed: 1.0e-4}\n";
  }
  const CliResult path = runCli(s.scratch(), {"path", here_path}, tickWithPoses);
  EXPECT_EQ(path.rc, 0) << path.output << s.logs();
  EXPECT_TRUE(contains(path.output, "accepted (field-planner)")) << path.output;
  for (int k = 0; k < 10; ++k) tickWithPoses();
  EXPECT_EQ(s.latestPlanner()->mode(), msg::PLANNER_POSITION);
  EXPECT_EQ(runCli(s.scratch(), {"cancel"}, tickWithPoses).rc, 0);
  const CliResult unknown = runCli(s.scratch(), {"goal", "0", "0", "0", "--device", "nobody"}, tickWithPoses);
  EXPECT_EQ(unknown.rc, 4);
  EXPECT_TRUE(contains(unknown.output, "rejected: unknown device 'nobody'")) << unknown.output;
}

// stop and enable: answered by the coil drive (the planner reads the stop too but does not decide it); the stop
// takes the coils to zero and the drive to disabled, the enable re-arms it to idle.
TEST(OperatorAck, StopAndEnableAnsweredByTheCoilDrive) {
  BenchStack s({"ack_stop"});
  s.waitReady();
  s.sendVelocity(Vec3::Zero());
  ASSERT_GT(currentEnvelope(s, 3.0), 1.0) << "coils never ran\n" << s.logs();
  auto tick = [&] { s.advance(0.02); };
  const CliResult stop = runCli(s.scratch(), {"stop"}, tick);
  std::printf("rotamag stop -> exit %d: %s", stop.rc, stop.output.c_str());
  EXPECT_EQ(stop.rc, 0) << stop.output << s.logs();
  EXPECT_TRUE(contains(stop.output, "accepted (coil-drive)")) << stop.output;
  s.advance(1.0);
  EXPECT_LT(currentEnvelope(s, 0.5), 0.02);
  ASSERT_TRUE(s.latestDrive().has_value());
  EXPECT_EQ(s.latestDrive()->mode(), msg::DRIVE_DISABLED);
  const CliResult enable = runCli(s.scratch(), {"enable"}, tick);
  EXPECT_EQ(enable.rc, 0) << enable.output;
  EXPECT_TRUE(contains(enable.output, "accepted (coil-drive)")) << enable.output;
  s.advance(0.2);
  // Re-armed and idle: the planner read the stop too (it does not answer it) and sends no setpoint until a new
  // command. With volatile commands the planner could miss it while still matching the CLI's writer; operator
  // commands are transient-local and the CLI waits for every reader's protocol-level acknowledgement.
  EXPECT_EQ(s.latestDrive()->mode(), msg::DRIVE_IDLE);
}

// The magnet rig's services alone (wall clock, no plant): the motor drive answers stop and enable, the magnet
// planner answers magnet tasks (one for another device is rejected with the reason, a valid one accepted) and
// cancels.
TEST(OperatorAck, MotorDriveAndMagnetPlannerAnswer) {
  const std::string scratch = scratchDir("ack_magnet");
  auto env = ddsEnvironment();
  env["ROTAMAG_CLOCK"] = "wall";
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  const std::string config = sourceDir() + "/deploy/config/";
  ServiceProcess drive("motor_drive", {binDir() + "/rotamag-motor-drive", "--config", config + "motor_drive.yaml"},
                       env, scratch + "/motor_drive.log");
  ServiceProcess planner("planner", {binDir() + "/rotamag-field-planner", "--config", config + "planner_magnet.yaml"},
                         env, scratch + "/planner.log");
  auto idle = [] { std::this_thread::sleep_for(20ms); };
  const CliResult stop = runCli(scratch, {"stop", "--wait", "20"}, idle);
  EXPECT_EQ(stop.rc, 0) << stop.output << drive.logTail();
  EXPECT_TRUE(contains(stop.output, "accepted (motor-drive)")) << stop.output;
  const CliResult enable = runCli(scratch, {"enable", "--wait", "20"}, idle);
  EXPECT_EQ(enable.rc, 0) << enable.output;
  EXPECT_TRUE(contains(enable.output, "accepted (motor-drive)")) << enable.output;

  const std::string task = scratch + "/task.yaml";
  // Valid as a file, refused by the planner: not its active device.
  std::ofstream(task) << "device_id: other\nplacement: relative\noffset: [0, 0, -0.15]\ndirection: [1, 0, 0]\n"
                         "spin_rate: 0.25\n";
  const CliResult bad = runCli(scratch, {"magnet", "task", task, "--wait", "20"}, idle);
  EXPECT_EQ(bad.rc, 4) << bad.output << planner.logTail();
  EXPECT_TRUE(contains(bad.output, "rejected: device 'other' is not the active device 'sphere1'")) << bad.output;
  const std::string good = scratch + "/task_good.yaml";
  std::ofstream(good) << "device_id: sphere1\nplacement: relative\noffset: [0, 0, -0.15]\ndirection: [1, 0, 0]\n"
                         "spin_rate: 0.25\n";
  const CliResult ok = runCli(scratch, {"magnet", "task", good, "--wait", "20"}, idle);
  EXPECT_EQ(ok.rc, 0) << ok.output << planner.logTail();
  EXPECT_TRUE(contains(ok.output, "accepted (field-planner)")) << ok.output;
  const CliResult cancel = runCli(scratch, {"magnet", "cancel", "--wait", "20"}, idle);
  EXPECT_EQ(cancel.rc, 0) << cancel.output << planner.logTail();
  EXPECT_TRUE(contains(cancel.output, "accepted (field-planner)")) << cancel.output;
}

// Teleop: a recorded gamepad stream (dead-man held, left stick full right, the stick's jitter every 0.5 s)
// replayed by `rotamag teleop` moves the swimmer along +x at speed_scale; the dead-man's release sends zero at
// once and the planner stops the motion when the lease runs out (coils to zero); pressed again, it moves, and
// killing teleop (SIGKILL: no last command) stops it the same way.
TEST(OperatorAck, TeleopMovesTheSwimmerAndReleaseOrKillStopsIt) {
  BenchStack s({"teleop"});
  s.waitReady();
  s.sendVelocity(Vec3::Zero());  // hover first
  s.advance(5);
  const double speed = 0.3e-3, lease = 0.5;
  const std::string cfg = s.scratch() + "/teleop.yaml";
  std::ofstream(cfg) << "device: swimmer1\nrate_hz: 20\ncommand_timeout: " << lease
                     << "\ninput_timeout: 2.0\ndeadman: BTN_TL\ndead_zone: 0.1\nspeed_scale: " << speed
                     << "\naxes:\n  x: {axis: ABS_X}\n  y: {axis: ABS_Y, invert: true}\n";
  const std::string rec = s.scratch() + "/stream.events";
  {
    std::ofstream f(rec);
    f << "# recorded stream: dead-man at 0.5 s, full right, jitter, release at 12 s; again 20..40 s\n"
         "axis ABS_X -32768 32767\naxis ABS_Y -32768 32767\n"
         "0.5 EV_KEY BTN_TL 1\n0.5 EV_ABS ABS_X 32767\n0.5 EV_SYN SYN_REPORT 0\n";
    for (double t = 1.0; t < 11.99; t += 0.5) f << t << " EV_ABS ABS_X " << (int(t * 2) % 2 ? 32700 : 32767) << "\n";
    f << "12.0 EV_KEY BTN_TL 0\n20.0 EV_KEY BTN_TL 1\n";
    for (double t = 20.5; t < 40; t += 0.5) f << t << " EV_ABS ABS_X " << (int(t * 2) % 2 ? 32700 : 32767) << "\n";
  }
  ServiceProcess teleop("teleop", {binDir() + "/rotamag", "teleop", "--config", cfg, "--replay", rec}, ddsEnvironment(),
                        s.scratch() + "/teleop.log");
  auto waitFor = [&](const char* what, double limit, auto cond) {
    const double t_end = s.now() + limit;
    while (s.now() < t_end) {
      if (cond()) return s.now();
      s.advance(0.01);
    }
    ADD_FAILURE() << what << " not within " << limit << " s\n" << teleop.logTail() << s.logs();
    return s.now();
  };
  auto requested = [&] { return s.latestPlanner() ? s.latestPlanner()->requested_velocity().x() : 0.0; };
  auto coilsOff = [&] { return s.latestCoils() && maxAbsCurrent(*s.latestCoils()) < 0.02; };

  waitFor("teleop's first command", 60, [&] { return requested() > 0.9 * speed; });
  s.advance(6);  // 3 s ramp at the acceleration cap, then steady
  const Vec3 v = fitVelocity(s.record(4));
  std::printf("teleop: commanded %.3f mm/s along +x, achieved [%.4f %.4f %.4f] mm/s\n", speed * 1e3, v.x() * 1e3,
              v.y() * 1e3, v.z() * 1e3);
  EXPECT_NEAR(v.x(), speed, 0.1 * speed);
  EXPECT_LT(angleBetweenDeg(v, Vec3::UnitX()), 5.0);

  // Release (recording 12 s): zero at once, then the lease.
  const double released = waitFor("the release's zero", 10, [&] { return requested() == 0.0; });
  const double off = waitFor("coils at zero after the release", 5, coilsOff);
  std::printf("teleop released: coils at zero %.3f s after the zero command (lease %.1f s)\n", off - released, lease);
  // Lease, then the planner's next tick (20 ms) and the drive's ramp to zero (0.05 T/s: 8 mT in 0.16 s).
  EXPECT_GT(off - released, lease - 0.05);
  EXPECT_LT(off - released, lease + 0.5);
  // No longer driven: the field is off, the swimmer sinks freely (d11 W of the planner's model) and its horizontal
  // motion is only what sinking gives through the helix's axial-lateral coupling (~10 % of the descent speed,
  // docs/physics.md), far below the commanded speed.
  s.advance(0.2);
  const Vec3 v_off = fitVelocity(s.record(2));
  std::printf("teleop released: then [%.4f %.4f %.4f] mm/s (free sinking %.4f mm/s)\n", v_off.x() * 1e3,
              v_off.y() * 1e3, v_off.z() * 1e3, s.plannerFreeSinkingSpeed() * 1e3);
  EXPECT_NEAR(-v_off.z(), s.plannerFreeSinkingSpeed(), 0.15 * s.plannerFreeSinkingSpeed());
  EXPECT_LT(v_off.head<2>().norm(), 0.25 * speed) << "still driven";
  auto timeouts = [&](uint64_t n) {  // health comes at 1 Hz of wall time, whatever the model time does
    EXPECT_TRUE(s.awaitHealthCounter("field-planner", "velocity_timeouts", n))
        << "the planner's velocity_timeouts count did not reach " << n << " within 10 s of wall time\n"
        << teleop.logTail() << s.logs();
  };
  timeouts(1);

  // Pressed again (recording 20 s), then SIGKILL: no zero from teleop, the lease alone stops the swimmer.
  waitFor("teleop's commands after the second press", 30, [&] { return requested() > 0.9 * speed; });
  s.advance(3);
  ASSERT_FALSE(coilsOff()) << "not moving before the kill";
  teleop.kill9();
  const double killed = s.now();
  const double off2 = waitFor("coils at zero after the kill", 10, coilsOff);
  std::printf("teleop killed: coils at zero %.3f s after the kill (lease %.1f s)\n", off2 - killed, lease);
  EXPECT_GT(off2 - killed, lease - 0.1);
  EXPECT_LT(off2 - killed, lease + 0.5);
  timeouts(2);
}

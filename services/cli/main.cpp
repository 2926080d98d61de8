// rotamag: the operator CLI. Velocity commands, stop/enable, a live view of device and drive state,
// the seed ch.2 sec.4.3 swimmer calibration, the ch.4 dipole calibration, and scriptable calculators
// (`rotamag solve ...`, docs/cli.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "ack_command.h"
#include "axis_response.h"
#include "calibrate_swimmer.h"
#include "dds_experiment.h"
#include "dipole_calibration.h"
#include "magnet_solve.h"
#include "model_calibration.h"
#include "monitor_commands.h"
#include "record_commands.h"
#include "stats_command.h"
#include "rotamag/config/coil_config.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/healthPubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "magnet_task_file.h"
#include "rotamag/config/device_calibration.h"
#include "rotamag/camera/camera_calibration.h"
#include "solve_commands.h"
#include "stepout_solve.h"
#include "teleop_command.h"
#include "waypoints_file.h"

namespace rotamag {
namespace {

using dds::toMsg;

// JSON on stdin -> JSON on stdout; on any error a message on stderr, nothing on stdout, exit 2.
int runSolve(const std::string& what, nlohmann::json (*solve)(const nlohmann::json&)) {
  try {
    nlohmann::json in = nlohmann::json::parse(std::cin);
    nlohmann::json out = solve(in);
    std::cout << out.dump(2) << std::endl;
    return 0;
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "rotamag solve " << what << ": invalid JSON on stdin: " << e.what() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "rotamag solve " << what << ": " << e.what() << std::endl;
  }
  return 2;
}

// Publishes one command sample reliably (waits, bounded, for a subscriber first) and waits for its answer:
// "accepted" / "rejected: <reason>" (issue 11, ack_command.h).
template <class PubSubT, class T>
int sendCommand(const char* topic, T& sample, const std::string& what, msg::AckResponder decides, double wait_s,
                double timeout_s, bool no_ack) {
  cli::AckWait w;
  w.match_timeout = wait_s;
  w.timeout = timeout_s;
  w.answer = !no_ack;
  return cli::sendAcknowledged<PubSubT>(topic, sample, what, decides, w);
}

std::string vec(const msg::Vector3& v, double scale, int prec = 3) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%+.*f %+.*f %+.*f]", prec, v.x() * scale, prec, v.y() * scale, prec, v.z() * scale);
  return buf;
}

int runStatus(double duration, int count) {
  dds::shutdown::install();
  dds::Node node("rotamag-cli-status");
  dds::ServiceClock clock(node);  // a follower on a simulated bench: --duration counts model time
  std::mutex m;
  std::map<std::string, msg::DeviceState> truth;
  std::map<std::string, msg::DevicePose> poses;
  std::map<std::string, msg::PlannerStatus> planner;
  std::map<std::string, msg::Health> health;
  auto r1 = node.makeReader<msg::DeviceStatePubSubType>(dds::topic::kGroundTruth, "stream",
      [&](const msg::DeviceState& s, const auto&) { std::lock_guard<std::mutex> l(m); truth[s.device_id().to_string()] = s; });
  auto r2 = node.makeReader<msg::DevicePosePubSubType>(dds::topic::kDevicePose, "stream",
      [&](const msg::DevicePose& s, const auto&) { std::lock_guard<std::mutex> l(m); poses[s.device_id().to_string()] = s; });
  auto r3 = node.makeReader<msg::PlannerStatusPubSubType>(dds::topic::kPlannerStatus, "stream",
      [&](const msg::PlannerStatus& s, const auto&) { std::lock_guard<std::mutex> l(m); planner[s.device_id().to_string()] = s; });
  auto r4 = node.makeReader<msg::HealthPubSubType>(dds::topic::kHealth, "state",
      [&](const msg::Health& s, const auto&) { std::lock_guard<std::mutex> l(m); health[s.service().to_string()] = s; });
  auto drive = node.makeReader<msg::DriveStatusPubSubType>(dds::topic::kDriveStatus, "stream");
  auto coils = node.makeReader<msg::CoilStatePubSubType>(dds::topic::kCoilState, "stream");

  const bool tty = isatty(STDOUT_FILENO);
  Clock& clk = clock.get();
  if (clock.sim() && !clock.sim()->waitStarted(std::chrono::seconds(10)))
    std::cerr << "rotamag: no simulated clock tick yet (ROTAMAG_CLOCK=sim) - is the plant running?" << std::endl;
  const int64_t start = clk.nowNs();
  static const char* kDriveModes[] = {"disabled", "idle", "running", "watchdog", "fault"};
  static const char* kHealthStates[] = {"starting", "ok", "degraded", "error", "stopping"};
  for (int i = 0; (count <= 0 || i < count) && !dds::shutdown::requested(); ++i) {
    if (i > 0) clk.sleepUntil(clk.nowNs() + 500'000'000);
    if (duration > 0 && (clk.nowNs() - start) * 1e-9 > duration) break;
    std::lock_guard<std::mutex> l(m);
    if (tty) std::cout << "\033[2J\033[H";
    std::cout << "rotamag status — domain " << node.domain() << "\n";
    for (const auto& [id, s] : truth)
      std::cout << "device " << id << " (ground truth)  t=" << s.sim_time() << " s  pos " << vec(s.position(), 1e3)
                << " mm  vel " << vec(s.velocity(), 1e3) << " mm/s\n";
    for (const auto& [id, s] : poses)
      std::cout << "device " << id << " (localized)     pos " << vec(s.position(), 1e3) << " mm  latency "
                << s.processing_latency() * 1e3 << " ms\n";
    static const char* kPlannerModes[] = {"idle", "velocity", "position", "stopped"};
    for (const auto& [id, s] : planner) {
      std::cout << "planner " << id << "  " << kPlannerModes[std::min<int>(s.mode(), 3)] << "  v_cmd "
                << vec(s.commanded_velocity(), 1e3) << " mm/s  axis " << vec(s.axis(), 1.0) << "  Omega " << s.omega()
                << " rad/s" << (s.step_out_limited() ? " (step-out limited)" : "");
      if (s.mode() == msg::PLANNER_POSITION) {  // closed loop: the error the operator watches shrink
        std::cout << "  |error| " << dds::fromMsg(s.position_error()).norm() * 1e6 << " um";
      }
      std::cout << "\n";
    }
    if (auto d = drive->latest())
      std::cout << "drive  mode " << kDriveModes[std::min<int>(d->mode(), 4)] << "  |B| " << d->magnitude() * 1e3
                << " mT (limit scale " << d->limit_scale() << ")  axis " << vec(d->axis(), 1.0) << "  Omega "
                << d->angular_velocity() << " rad/s  rejected " << d->rejected_setpoints() << "\n";
    if (auto c = coils->latest())
      std::cout << "coils  I [" << c->current()[0] << " " << c->current()[1] << " " << c->current()[2] << "] A  V ["
                << c->voltage()[0] << " " << c->voltage()[1] << " " << c->voltage()[2] << "] V  faults " << c->fault_flags() << "\n";
    for (const auto& [name, h] : health)
      std::cout << "health " << name << " (pid " << h.pid() << "): " << kHealthStates[std::min<int>(h.state(), 4)]
                << (h.last_error().size() == 0 ? std::string() : "  last error: " + h.last_error().to_string()) << "\n";
    std::cout << std::flush;
  }
  return 0;
}

}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"rotamag operator CLI (domain from ROTAMAG_DOMAIN_ID)"};
  app.require_subcommand(1);

  // solve
  auto* solve = app.add_subcommand("solve", "calculators: JSON on stdin, JSON on stdout");
  solve->require_subcommand(1);
  auto* solve_hv = solve->add_subcommand("helical-velocity", "seed ch.2 sec.3: velocity -> rotation axis and speed");
  auto* solve_sr = solve->add_subcommand("swimmer-resistance", "seed ch.2 sec.2: helix (+head) 6-DOF resistance");
  std::vector<std::pair<CLI::App*, const MagnetCalculator*>> solve_magnet;
  for (const MagnetCalculator& c : magnetCalculators()) solve_magnet.emplace_back(solve->add_subcommand(c.name, c.help), &c);
  for (const MagnetCalculator& c : stepOutCalculators()) solve_magnet.emplace_back(solve->add_subcommand(c.name, c.help), &c);

  // velocity
  auto* velocity = app.add_subcommand("velocity", "command a world-frame velocity to a device");
  std::vector<double> v;
  std::string device = "swimmer1";
  bool mm = false;
  double wait_s = 5.0;
  velocity->add_option("velocity", v, "vx vy vz (m/s, or mm/s with --mm)")->expected(3)->required();
  velocity->add_flag("--mm", mm, "velocity given in mm/s");
  velocity->add_option("--device", device, "device id");
  velocity->add_option("--wait", wait_s, "seconds to wait for the planner");

  // position goals and paths (closed loop on localized poses)
  auto* goal = app.add_subcommand("goal", "closed loop: go to a position and hold it");
  std::vector<double> gpos;
  double goal_speed = 0;
  goal->add_option("position", gpos, "x y z (m, or mm with --mm)")->expected(3)->required();
  goal->add_flag("--mm", mm, "position (and --speed) in mm, mm/s");
  goal->add_option("--speed", goal_speed, "approach speed (m/s, or mm/s with --mm; 0 = planner default)");
  goal->add_option("--device", device, "device id");
  auto* path = app.add_subcommand("path", "closed loop: follow a waypoint path from a YAML file");
  std::string path_file;
  path->add_option("file", path_file, "YAML: waypoints: [{position: [x,y,z], speed: s}, ...] (SI)")->required();
  path->add_option("--device", device, "device id");
  double goal_tolerance = 0;  // [m]; 0 = the planner's configured tolerance
  bool no_hold = false;
  for (auto* sub : {goal, path}) {
    sub->add_option("--tolerance", goal_tolerance,
                    "the last waypoint counts as reached within this distance (m, or mm with --mm; 0 = planner default)")
        ->check(CLI::NonNegativeNumber);
    sub->add_flag("--no-hold", no_hold, "once reached, stop commanding motion instead of holding the position");
  }
  path->add_flag("--mm", mm, "--tolerance in mm (the file stays in SI)");
  auto* cancel = app.add_subcommand("cancel", "cancel a goal or path: the planner stops commanding motion");
  cancel->add_option("--device", device, "device id");

  auto* stop = app.add_subcommand("stop", "stop everything: the drive ramps the coils to zero, the planner stops");
  auto* enable = app.add_subcommand("enable", "re-enable the coil drive after a stop");
  stop->add_option("--wait", wait_s, "seconds to wait for the drive");
  enable->add_option("--wait", wait_s, "seconds to wait for the drive");
  double ack_timeout = 2.0;  // issue 11: every command waits this long for its answer on rotamag/operator/ack
  bool no_ack = false;
  for (auto* sub : {velocity, goal, path, cancel, stop, enable}) {
    sub->add_option("--timeout", ack_timeout, "seconds to wait for the answer (accepted / rejected)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--no-ack", no_ack, "send without waiting for an answer (exit 0 once delivered)");
  }

  // teleop (issue 11): gamepad -> velocity commands with a dead-man button (docs/cli.md "Teleop")
  auto* teleop = app.add_subcommand("teleop", "drive a device with a gamepad (dead-man button, deploy/config/teleop.yaml)");
  teleop::TeleopRun teleop_run;
  teleop_run.config_path = configPath("teleop.yaml");
  teleop->add_option("--config", teleop_run.config_path, "teleop YAML")->check(CLI::ExistingFile);
  teleop->add_option("--input", teleop_run.input, "input device (overrides the config's input)");
  teleop->add_option("--replay", teleop_run.replay, "replay a recorded event stream instead of a device")
      ->check(CLI::ExistingFile);
  teleop->add_option("--record", teleop_run.record, "also write the events read to this file (for --replay)");
  teleop->add_option("--duration", teleop_run.duration, "stop after this many seconds")->check(CLI::NonNegativeNumber);
  teleop->add_option("--wait", teleop_run.wait, "seconds to wait for the planner");

  auto* status = app.add_subcommand("status", "live view of devices, planner, drive, coils and health");
  double duration = 0;
  int count = 0;
  status->add_option("--duration", duration, "stop after this many seconds");
  status->add_option("--count", count, "print this many updates and exit");

  // calibrate
  // magnet rig (seed ch.4-5): tasks for the field planner's magnet mode (docs/magnet.md)
  auto* magnet = app.add_subcommand("magnet", "permanent-magnet rig: send a magnet task, or cancel it");
  magnet->require_subcommand(1);
  std::string magnet_task_file;
  auto* magnet_task = magnet->add_subcommand("task", "send a magnet task from a YAML file (placement, axis, spin)");
  magnet_task->add_option("file", magnet_task_file, "task YAML (docs/magnet.md)")->required()->check(CLI::ExistingFile);
  auto* magnet_cancel = magnet->add_subcommand("cancel", "cancel the magnet task: the motor drive retracts");
  std::string magnet_device;
  magnet_cancel->add_option("--device", magnet_device, "device id (default: whatever task runs)");
  for (auto* sub : {magnet_task, magnet_cancel}) {
    sub->add_option("--wait", wait_s, "seconds to wait for the planner");
    sub->add_option("--timeout", ack_timeout, "seconds to wait for the answer (accepted / rejected)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--no-ack", no_ack, "send without waiting for an answer (exit 0 once delivered)");
  }

  auto* calibrate = app.add_subcommand("calibrate", "calibration routines");
  calibrate->require_subcommand(1);
  auto* cal_swimmer = calibrate->add_subcommand("swimmer",
      "seed ch.2 sec.4.3 against the running bench or rig: sink vertical, sink horizontal, find hover speed");
  SwimmerCalibrationSettings cs;
  DdsExperimentSettings es;
  std::string out_path;
  cal_swimmer->add_option("--device", cs.device_id, "device id");
  cal_swimmer->add_option("--weight", cs.weight, "net weight [N] (gravity less buoyancy)")->required();
  cal_swimmer->add_option("--step-out", cs.step_out_frequency, "step-out frequency to record [rad/s]")->required();
  cal_swimmer->add_option("--field", cs.field_magnitude, "field magnitude [T]");
  cal_swimmer->add_option("--probe-omega", cs.probe_omega, "first rotation speed of the hover search [rad/s]");
  cal_swimmer->add_option("--settle", es.settle_time, "settling time per measurement [s]");
  cal_swimmer->add_option("--measure", es.measure_time, "measurement window [s]");
  cal_swimmer->add_option("--align", es.align_time, "alignment time per measurement [s]");
  cal_swimmer->add_flag("--poses", es.use_poses, "measure with localized poses instead of ground truth");
  cal_swimmer->add_option("--out", out_path, "calibration YAML to write")->required();

  auto* cal_model = calibrate->add_subcommand("model",
      "compute d11, d22, e11, weight and step-out from a plant device model (RFT, seed ch.2 eqs 15-41)");
  std::string plant_path = configPath("plant.yaml");
  std::string model_device;
  double model_field = 0.008;
  cal_model->add_option("--plant", plant_path, "plant YAML (its fluid and devices)");
  cal_model->add_option("--device", model_device, "device id (default: the first device)");
  cal_model->add_option("--field", model_field, "field magnitude the planner will use [T]");
  cal_model->add_option("--out", out_path, "calibration YAML to write")->required();

  auto* cal_axis = calibrate->add_subcommand("axis-response",
      "against the running bench or rig: hover at the calibration's Omega, step x~, measure how fast x_h follows; "
      "adds axis_response to the calibration file (the planner derives its gains from it)");
  AxisResponseSettings as;
  std::string axis_cal_path, axis_device = "swimmer1";
  bool axis_poses = false;
  double axis_step_deg = as.step_angle * 180 / kPi;
  cal_axis->add_option("--calibration", axis_cal_path, "device calibration YAML to read and update")->required()
      ->check(CLI::ExistingFile);
  cal_axis->add_option("--device", axis_device, "device id on the bench (default swimmer1)");
  cal_axis->add_option("--step", axis_step_deg, "step of x~ [deg]");
  cal_axis->add_option("--settle", as.settle_time, "hover before the step [s]");
  cal_axis->add_option("--record", as.record_time, "record after the step [s]");
  cal_axis->add_flag("--poses", axis_poses, "measure x_h with localized poses instead of ground truth");
  cal_axis->add_option("--out", out_path, "write here instead of updating --calibration");

  auto* cal_dipole = calibrate->add_subcommand("dipole",
      "seed ch.4 sec. III: least-squares point-dipole moment of the actuator magnet from field samples (CSV)");
  std::string dipole_samples, dipole_line = "axial";
  std::vector<double> dipole_direction;
  cal_dipole->add_option("--samples", dipole_samples,
                         "CSV with header x,y,z,bx,by,bz (position rel. to the magnet centre [m], B [T]) or r,b "
                         "(distance [m], |B| [T] on one line)")
      ->required()->check(CLI::ExistingFile);
  cal_dipole->add_option("--out", out_path, "YAML to write: moment, moment_direction (a rotating_dipole entry)");
  cal_dipole->add_option("--direction", dipole_direction,
                         "known moment direction x,y,z: fit |m| along it (x,y,z samples) or write it (r,b samples)")
      ->expected(3)->delimiter(',');
  cal_dipole->add_option("--line", dipole_line,
                         "r,b samples: 'axial' (on the spin axis, across the moment: the seed's protocol) or "
                         "'along-moment'")
      ->check(CLI::IsMember({"axial", "along-moment"}));

  // calibrate-camera: OpenCV checkerboard calibration -> the camera YAML the localization reads.
  auto* cal_camera = app.add_subcommand("calibrate-camera",
      "calibrate a camera from checkerboard images (cv::calibrateCamera) and write its YAML");
  std::vector<std::string> images;
  int board_cols = 9, board_rows = 6;
  double square = 0.001;
  std::string camera_out;
  cal_camera->add_option("images", images, "checkerboard images (PNG, JPEG, ...)")->required()->check(CLI::ExistingFile);
  cal_camera->add_option("--cols", board_cols, "inner corners per row");
  cal_camera->add_option("--rows", board_rows, "inner corners per column");
  cal_camera->add_option("--square", square, "square size [m]");
  cal_camera->add_option("--out", camera_out, "camera YAML to write (camera id = file name)")->required();

  cli::MonitorCommands monitor(app);  // topics, echo, hz (docs/cli.md "Monitoring")
  cli::RecordCommands recording(app, argc, argv);  // record, replay, export (docs/recording.md)
  cli::StatsCommand stats(app);       // Fast DDS statistics (docs/cli.md "stats")
  CLI11_PARSE(app, argc, argv);

  try {
    if (auto rc = monitor.run()) return *rc;
    if (auto rc = recording.run()) return *rc;
    if (auto rc = stats.run()) return *rc;
    if (*solve_hv) return runSolve("helical-velocity", solveHelicalVelocityJson);
    if (*solve_sr) return runSolve("swimmer-resistance", solveSwimmerResistanceJson);
    for (const auto& [sub, calc] : solve_magnet)
      if (*sub) return runSolve(calc->name, calc->solve);
    if (*cal_dipole) {
      DipoleCalibrationOptions o;
      if (!dipole_direction.empty()) o.direction = Vec3(dipole_direction[0], dipole_direction[1], dipole_direction[2]);
      o.line = dipole_line == "along-moment" ? DipoleLine::kAlongMoment : DipoleLine::kAcrossMoment;
      const DipoleCalibration c = calibrateDipole(loadDipoleSamplesCsv(dipole_samples), o);
      std::cout << dipoleCalibrationReport(c);
      if (!out_path.empty()) {
        saveDipoleCalibration(c, out_path, dipole_samples);
        std::cout << "wrote " << out_path << std::endl;
      }
      return 0;
    }
    if (*velocity) {
      Vec3 vel(v[0], v[1], v[2]);
      if (mm) vel *= 1e-3;
      if (!vel.allFinite()) {
        std::cerr << "rotamag velocity: not a finite velocity" << std::endl;
        return 2;
      }
      msg::VelocityCommand cmd;
      cmd.device_id(device);
      cmd.velocity(toMsg(vel));
      return sendCommand<msg::VelocityCommandPubSubType>(dds::topic::kVelocityCommand, cmd, "velocity command",
                                                        msg::RESPONDER_PLANNER, wait_s, ack_timeout, no_ack);
    }
    if (*goal || *path || *cancel) {
      msg::PositionGoal g;
      g.device_id(device);
      g.tolerance(mm ? goal_tolerance * 1e-3 : goal_tolerance);
      g.hold_last(!no_hold);
      if (*goal) {
        Vec3 p(gpos[0], gpos[1], gpos[2]);
        double sp = goal_speed;
        if (mm) {
          p *= 1e-3;
          sp *= 1e-3;
        }
        msg::Waypoint w;
        w.position(toMsg(p));
        w.speed(sp);
        g.waypoints().push_back(w);
      } else if (*path) {
        for (const PathWaypoint& pw : loadWaypoints(path_file)) {
          msg::Waypoint w;
          w.position(toMsg(pw.position));
          w.speed(pw.speed);
          g.waypoints().push_back(w);
        }
      }
      return sendCommand<msg::PositionGoalPubSubType>(dds::topic::kPositionGoal, g,
                                                      *cancel ? "cancel" : *path ? "path" : "position goal",
                                                      msg::RESPONDER_PLANNER, wait_s, ack_timeout, no_ack);
    }
    if (*magnet_task || *magnet_cancel) {
      msg::MagnetTask t;
      if (*magnet_task) {
        const MagnetTaskSpec spec = loadMagnetTask(magnet_task_file);
        t.device_id(spec.device_id);
        t.placement(static_cast<msg::MagnetPlacement>(spec.placement));
        t.field_axis(toMsg(spec.field_axis));
        t.direction(toMsg(spec.direction));
        for (const Vec3& p : spec.path) t.path().push_back(toMsg(p));
        t.offset(toMsg(spec.offset));
        for (const auto& [p, speed] : spec.trajectory) {
          msg::MagnetWaypoint w;
          w.position(toMsg(p));
          w.speed(speed);
          t.trajectory().push_back(w);
        }
        t.actuator_axis(toMsg(spec.actuator_axis));
        t.distance(spec.distance);
        t.spin_rate(spec.spin_rate);
        t.profile(static_cast<msg::SpinProfile>(spec.profile));
        t.allow_step_out(spec.allow_step_out);
        t.duration(spec.duration);
        t.enable(true);
      } else {
        t.device_id(magnet_device);
        t.enable(false);
      }
      return sendCommand<msg::MagnetTaskPubSubType>(dds::topic::kMagnetTask, t,
                                                    *magnet_task ? "magnet task" : "magnet cancel",
                                                    msg::RESPONDER_PLANNER, wait_s, ack_timeout, no_ack);
    }
    if (*stop || *enable) {
      msg::DriveControl c;
      c.enable(bool(*enable));
      c.reason(*stop ? "operator stop (rotamag stop)" : "operator enable (rotamag enable)");
      return sendCommand<msg::DriveControlPubSubType>(dds::topic::kDriveControl, c, *stop ? "stop" : "enable",
                                                      msg::RESPONDER_DRIVE, wait_s, ack_timeout, no_ack);
    }
    if (*status) return runStatus(duration, count);
    if (*teleop) return teleop::runTeleop(teleop_run);
    if (*cal_swimmer) {
      dds::shutdown::install();
      dds::Node node("rotamag-calibrate");
      es.device_id = cs.device_id;
      es.field_magnitude = cs.field_magnitude;
      es.align_omega = cs.probe_omega;
      DdsSwimmerExperiment exp(node, es);
      const SwimmerCalibrationResult r = calibrateHelicalSwimmer(exp, cs);
      std::cout << r.report;
      saveDeviceCalibration(r.calibration, out_path, r.report);
      std::cout << "wrote " << out_path << std::endl;
      return 0;
    }
    if (*cal_axis) {
      DeviceCalibration c = loadDeviceCalibration(axis_cal_path);
      as.step_angle = axis_step_deg * kPi / 180;
      dds::shutdown::install();
      dds::Node node("rotamag-calibrate");
      DdsExperimentSettings xs;
      xs.device_id = axis_device;
      xs.use_poses = axis_poses;
      xs.field_magnitude = c.field_magnitude;
      DdsSwimmerExperiment exp(node, xs);
      const AxisResponseResult r = measureAxisResponse(exp, c, as);
      std::cout << r.report;
      c.axis_response = r.response;
      const std::string out = out_path.empty() ? axis_cal_path : out_path;
      saveDeviceCalibration(c, out, c.source + "\naxis response: " + r.report);
      std::cout << "wrote " << out << std::endl;
      return 0;
    }
    if (*cal_camera) {
      const double rms = camera::calibrateCameraFromImages(images, cv::Size(board_cols, board_rows), square, camera_out);
      std::cout << "wrote " << camera_out << ": RMS reprojection error " << rms << " px over " << images.size()
                << " images" << std::endl;
      return 0;
    }
    if (*cal_model) {
      const DeviceCalibration c = calibrationFromPlantModel(plant_path, model_device, model_field);
      saveDeviceCalibration(c, out_path, "computed from the plant model " + plant_path);
      std::cout << "wrote " << out_path << ": d11=" << c.mobility.d11 << " d22=" << c.mobility.d22
                << " e11=" << c.mobility.e11 << " W=" << c.weight << " N step-out=" << c.step_out_frequency
                << " rad/s" << std::endl;
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "rotamag: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}

}  // namespace rotamag

int main(int argc, char** argv) { return rotamag::run(argc, argv); }

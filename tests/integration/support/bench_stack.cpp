#include "bench_stack.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "model_calibration.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/planner/device_calibration.h"
#include "rotamag/util/velocity_fit.h"

namespace rotamag::testing {
namespace fs = std::filesystem;

namespace {

std::string absoluteFrom(const fs::path& base, const std::string& p) {
  fs::path q(p);
  return (q.is_relative() ? base / q : q).lexically_normal().string();
}

void writeYaml(const YAML::Node& n, const std::string& path) {
  std::ofstream f(path);
  f << n;
  if (!f) throw std::runtime_error("cannot write " + path);
}

using dds::toMsg;

}  // namespace

BenchStack::BenchStack(StackOptions options) : opt_(std::move(options)) {
  scratch_ = scratchDir(opt_.name);
  const fs::path config_dir = fs::path(sourceDir()) / "deploy" / "config";

  // Plant: the shipped model, optionally with a viscosity the planner does not know.
  YAML::Node plant = YAML::LoadFile((config_dir / "plant.yaml").string());
  if (plant["coils"]) plant["coils"] = absoluteFrom(config_dir, plant["coils"].as<std::string>());
  for (auto d : plant["devices"]) d["file"] = absoluteFrom(config_dir, d["file"].as<std::string>());
  if (opt_.start_localization && plant["cameras"]) {
    plant["cameras"] = absoluteFrom(config_dir, plant["cameras"].as<std::string>());
    if (opt_.camera_frame_rate > 0) {  // a copy of the rig at another frame rate (exposures kept)
      const std::string rig_path = plant["cameras"].as<std::string>();
      const fs::path rig_dir = fs::path(rig_path).parent_path();
      YAML::Node rig = YAML::LoadFile(rig_path);
      rig["frame_rate"] = opt_.camera_frame_rate;
      for (auto c : rig["cameras"]) c["calibration"] = absoluteFrom(rig_dir, c["calibration"].as<std::string>());
      plant["cameras"] = scratch_ + "/cameras.yaml";
      writeYaml(rig, plant["cameras"].as<std::string>());
    }
  } else {
    plant.remove("cameras");  // no rendering when nothing looks
  }
  const double eta = plant["fluid"] && plant["fluid"]["viscosity"] ? plant["fluid"]["viscosity"].as<double>() : 2.5;
  plant["fluid"]["viscosity"] = eta * opt_.plant_viscosity_scale;
  const std::string plant_yaml = scratch_ + "/plant.yaml";
  writeYaml(plant, plant_yaml);

  // Planner: calibrated on the shipped (unscaled) model.
  const DeviceCalibration cal = calibrationFromPlantModel((config_dir / "plant.yaml").string(), "", opt_.field_magnitude);
  weight_ = cal.weight;
  const std::string cal_yaml = scratch_ + "/swimmer1.yaml";
  saveDeviceCalibration(cal, cal_yaml, "integration test: from the plant model");
  YAML::Node planner = YAML::LoadFile((config_dir / "planner.yaml").string());
  planner["devices"] = YAML::Node(YAML::NodeType::Sequence);
  YAML::Node dev;
  dev["calibration"] = cal_yaml;
  planner["devices"].push_back(dev);
  const std::string planner_yaml = scratch_ + "/planner.yaml";
  writeYaml(planner, planner_yaml);

  YAML::Node drive = YAML::LoadFile((config_dir / "drive.yaml").string());
  drive["watchdog_timeout"] = opt_.drive_watchdog_timeout;
  drive["port"] = "sim";
  const std::string drive_yaml = scratch_ + "/drive.yaml";
  writeYaml(drive, drive_yaml);

  std::string localization_yaml;
  if (opt_.start_localization) {
    YAML::Node loc = YAML::LoadFile((config_dir / "localization.yaml").string());
    if (loc["cameras_file"]) loc["cameras_file"] = absoluteFrom(config_dir, loc["cameras_file"].as<std::string>());
    for (auto d : loc["devices"])
      if (d["geometry"]) d["geometry"] = absoluteFrom(config_dir, d["geometry"].as<std::string>());
    loc["source"] = "dds";
    localization_yaml = scratch_ + "/localization.yaml";
    writeYaml(loc, localization_yaml);
  }

  const auto env = ddsEnvironment();
  const std::string bin = binDir();
  plant_ = std::make_unique<ServiceProcess>("plant", std::vector<std::string>{bin + "/rotamag-plant-sim", "--config", plant_yaml},
                                            env, scratch_ + "/plant.log");
  drive_ = std::make_unique<ServiceProcess>(
      "drive",
      // --realtime: SCHED_FIFO for the 1 kHz loop where permitted (else normal scheduling, logged). A starved
      // drive holds its output and the swimmer stops being propelled: with the test machine's other work on the
      // same two cores, that, not the code, decided the hover tests (docs/decisions.md "Tests").
      std::vector<std::string>{bin + "/rotamag-coil-drive", "--config", drive_yaml, "--coils",
                               (config_dir / "coils.yaml").string(), "--realtime"},
      env, scratch_ + "/drive.log");
  if (opt_.start_planner)
    planner_ = std::make_unique<ServiceProcess>(
        "planner", std::vector<std::string>{bin + "/rotamag-field-planner", "--config", planner_yaml}, env,
        scratch_ + "/planner.log");

  if (opt_.start_localization)
    localization_ = std::make_unique<ServiceProcess>(
        "localization", std::vector<std::string>{bin + "/rotamag-localization", "--config", localization_yaml}, env,
        scratch_ + "/localization.log");

  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  node_ = std::make_unique<dds::Node>("integration-test");
  velocity_ = node_->makeWriter<msg::VelocityCommandPubSubType>(dds::topic::kVelocityCommand, "command");
  setpoint_ = node_->makeWriter<msg::RotatingFieldSetpointPubSubType>(dds::topic::kFieldSetpoint, "setpoint");
  truth_ = node_->makeReader<msg::DeviceStatePubSubType>(
      dds::topic::kGroundTruth, "stream", [this](const msg::DeviceState& s, const auto&) {
        if (s.device_id().to_string() != "swimmer1") return;
        std::lock_guard<std::mutex> lock(mutex_);
        if (recording_)
          samples_.push_back({s.sim_time(), Vec3(s.position().x(), s.position().y(), s.position().z()), s.header().stamp_ns()});
      });
  coils_ = node_->makeReader<msg::CoilStatePubSubType>(dds::topic::kCoilState, "stream");
  commands_ = node_->makeReader<msg::CoilCommandPubSubType>(dds::topic::kCoilCommand, "stream");
  goal_ = node_->makeWriter<msg::PositionGoalPubSubType>(dds::topic::kPositionGoal, "command");
  pose_ = node_->makeReader<msg::DevicePosePubSubType>(
      dds::topic::kDevicePose, "stream", [this](const msg::DevicePose& m, const auto&) {
        if (m.device_id().to_string() != "swimmer1") return;
        std::lock_guard<std::mutex> lock(mutex_);
        if (recording_)
          pose_samples_.push_back({m.frame_stamp_ns() * 1e-9, Vec3(m.position().x(), m.position().y(), m.position().z()),
                                   m.frame_stamp_ns()});
      });
  planner_status_ = node_->makeReader<msg::PlannerStatusPubSubType>(dds::topic::kPlannerStatus, "stream");
  drive_status_ = node_->makeReader<msg::DriveStatusPubSubType>(dds::topic::kDriveStatus, "stream");
  health_ = node_->makeReader<msg::HealthPubSubType>(dds::topic::kHealth, "state",
                                                    [this](const msg::Health& h, const auto&) {
                                                      std::lock_guard<std::mutex> lock(mutex_);
                                                      health_samples_.push_back(h);
                                                    });
}

BenchStack::~BenchStack() {
  node_.reset();
  if (localization_) localization_->stop();
  if (planner_) planner_->stop();
  if (drive_) drive_->stop();
  if (plant_) plant_->stop();
}

void BenchStack::waitReady(double timeout_s) {
  const auto ms = std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  if (!truth_->waitForSample(ms)) throw std::runtime_error("no ground truth within timeout\n" + logs());
  if (!drive_status_->waitForSample(ms)) throw std::runtime_error("no drive status within timeout\n" + logs());
  if (planner_ && !velocity_->waitForMatch(ms)) throw std::runtime_error("planner did not subscribe\n" + logs());
  if (!setpoint_->waitForMatch(ms)) throw std::runtime_error("drive did not subscribe to setpoints\n" + logs());
  if (localization_ && !pose_->waitForSample(ms)) throw std::runtime_error("no localized pose within timeout\n" + logs());
}

void BenchStack::sendPath(const std::vector<std::pair<Vec3, double>>& waypoints, double tolerance, bool hold_last) {
  msg::PositionGoal g;
  g.device_id("swimmer1");
  g.tolerance(tolerance);
  g.hold_last(hold_last);
  for (const auto& [p, speed] : waypoints) {
    msg::Waypoint w;
    w.position(toMsg(p));
    w.speed(speed);
    g.waypoints().push_back(w);
  }
  if (!goal_->write(g)) throw std::runtime_error("position goal not written");
}

std::optional<msg::DevicePose> BenchStack::latestPose() const { return pose_->latest(); }
std::optional<msg::PlannerStatus> BenchStack::latestPlanner() const { return planner_status_->latest(); }

void BenchStack::sendVelocity(const Vec3& v, const std::string& device) {
  msg::VelocityCommand c;
  c.device_id(device);
  c.velocity(toMsg(v));
  if (!velocity_->write(c)) throw std::runtime_error("velocity command not written");
}

void BenchStack::sendSetpoint(const Vec3& axis, double omega, double magnitude, bool enable) {
  msg::RotatingFieldSetpoint sp;
  sp.device_id("swimmer1");
  sp.axis(toMsg(axis));
  sp.angular_velocity(omega);
  sp.magnitude(magnitude);
  sp.phase_reference(toMsg(Vec3::Zero()));
  sp.enable(enable);
  setpoint_->write(sp);
}

std::vector<TimedPosition> BenchStack::record(double seconds) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.clear();
    recording_ = true;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  std::lock_guard<std::mutex> lock(mutex_);
  recording_ = false;
  return samples_;
}

std::pair<std::vector<TimedPosition>, std::vector<TimedPosition>> BenchStack::recordWithPoses(double seconds) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pose_samples_.clear();
  }
  auto truth = record(seconds);
  std::lock_guard<std::mutex> lock(mutex_);
  return {truth, pose_samples_};
}

std::optional<msg::DeviceState> BenchStack::latestTruth() const { return truth_->latest(); }
std::optional<msg::CoilState> BenchStack::latestCoils() const { return coils_->latest(); }
std::optional<msg::DriveStatus> BenchStack::latestDrive() const { return drive_status_->latest(); }
std::optional<msg::CoilCommand> BenchStack::latestCommand() const { return commands_->latest(); }

std::vector<msg::Health> BenchStack::healthOf(const std::string& service) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<msg::Health> out;
  for (const auto& h : health_samples_)
    if (h.service().to_string() == service) out.push_back(h);
  return out;
}

std::string BenchStack::logs() const {
  std::string s;
  for (const ServiceProcess* p : {plant_.get(), drive_.get(), planner_.get(), localization_.get()})
    if (p) s += "---- " + p->logPath() + "\n" + p->logTail(3000) + "\n";
  return s;
}

Vec3 fitVelocity(const std::vector<TimedPosition>& samples) {
  const auto v = leastSquaresVelocity(samples.begin(), samples.end(), [](const TimedPosition& s) { return s.t; },
                                      [](const TimedPosition& s) { return s.p; });
  if (!v) throw std::runtime_error("fitVelocity: too few samples");
  return *v;
}

double angleBetweenDeg(const Vec3& a, const Vec3& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / kPi;
}

}  // namespace rotamag::testing

#include "bench_stack.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <array>
#include <algorithm>
#include <stdexcept>
#include <thread>

#include "rotamag/clock/clock.h"

#include <yaml-cpp/yaml.h>

#include "model_calibration.h"
#include "rotamag/dds/msg_convert.h"
#include "rotamag/config/device_calibration.h"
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

bool StackOptions::defaultSimClock() {
  const char* v = std::getenv("ROTAMAG_TEST_CLOCK");
  return v == nullptr || std::string(v) != "wall";
}

BenchStack::BenchStack(StackOptions options) : opt_(std::move(options)) {
  // Calibrate first, as a lab would: the same plant and drive without planner or cameras, `rotamag calibrate
  // axis-response` against it; its result goes into this stack's planner calibration.
  AxisResponse axis_response;
  if (opt_.measure_axis_response) {
    StackOptions c = opt_;
    c.name += "_axis";
    c.measure_axis_response = false;
    c.start_planner = false;
    c.start_localization = false;
    BenchStack calibration_bench(c);
    calibration_bench.waitReady(30.0);
    calibration_bench.runAxisResponseCalibration(600.0);
    axis_response = loadDeviceCalibration(calibration_bench.calibrationPath()).axis_response;
  }
  scratch_ = scratchDir(opt_.name);
  const fs::path config_dir = fs::path(sourceDir()) / "deploy" / "config";

  // Plant: the shipped model, optionally with a viscosity the planner does not know.
  YAML::Node plant = YAML::LoadFile((config_dir / "plant.yaml").string());
  if (plant["coils"]) plant["coils"] = absoluteFrom(config_dir, plant["coils"].as<std::string>());
  for (auto d : plant["devices"]) d["file"] = absoluteFrom(config_dir, d["file"].as<std::string>());
  std::string device_yaml = plant["devices"][0]["file"].as<std::string>();
  if (!opt_.device_file.empty()) {
    YAML::Node dev = YAML::LoadFile((config_dir / opt_.device_file).string());
    dev["device_id"] = "swimmer1";
    device_yaml = scratch_ + "/device.yaml";
    writeYaml(dev, device_yaml);
    plant["devices"][0]["file"] = device_yaml;
  }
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
  // The planner is calibrated on this plant at its nominal viscosity.
  const std::string nominal_plant_yaml = scratch_ + "/plant_nominal.yaml";
  writeYaml(plant, nominal_plant_yaml);
  const double eta = plant["fluid"] && plant["fluid"]["viscosity"] ? plant["fluid"]["viscosity"].as<double>() : 2.5;
  plant["fluid"]["viscosity"] = eta * opt_.plant_viscosity_scale;
  const std::string plant_yaml = scratch_ + "/plant.yaml";
  writeYaml(plant, plant_yaml);

  // Planner: calibrated on the shipped (unscaled) model.
  DeviceCalibration cal = calibrationFromPlantModel(nominal_plant_yaml, "", opt_.field_magnitude);
  cal.axis_response = axis_response;
  weight_ = cal.weight;
  free_sinking_ = cal.mobility.d11 * cal.weight;
  const std::string cal_yaml = scratch_ + "/swimmer1.yaml";
  cal_yaml_ = cal_yaml;
  saveDeviceCalibration(cal, cal_yaml, "integration test: from the plant model");
  YAML::Node planner = YAML::LoadFile((config_dir / "planner.yaml").string());
  planner["devices"] = YAML::Node(YAML::NodeType::Sequence);
  YAML::Node dev;
  dev["calibration"] = cal_yaml;
  planner["devices"].push_back(dev);
  if (opt_.planner_kp > 0) planner["closed_loop"]["kp"] = opt_.planner_kp;
  if (opt_.planner_ki > 0) planner["closed_loop"]["ki"] = opt_.planner_ki;
  if (opt_.planner_max_axis_rate > 0) planner["limits"]["max_axis_rate"] = opt_.planner_max_axis_rate;
  const std::string planner_yaml = scratch_ + "/planner.yaml";
  planner_yaml_ = planner_yaml;
  writeYaml(planner, planner_yaml);

  YAML::Node drive = YAML::LoadFile((config_dir / "drive.yaml").string());
  drive["watchdog_timeout"] = opt_.drive_watchdog_timeout;
  if (opt_.drive_stream_horizon >= 0) drive["stream"]["horizon"] = opt_.drive_stream_horizon;
  drive["port"] = "sim";
  const std::string drive_yaml = scratch_ + "/drive.yaml";
  writeYaml(drive, drive_yaml);

  std::string localization_yaml;
  if (opt_.start_localization) {
    YAML::Node loc = YAML::LoadFile((config_dir / "localization.yaml").string());
    if (loc["cameras_file"]) loc["cameras_file"] = absoluteFrom(config_dir, loc["cameras_file"].as<std::string>());
    for (auto d : loc["devices"])
      if (d["geometry"])
        d["geometry"] = opt_.device_file.empty() ? absoluteFrom(config_dir, d["geometry"].as<std::string>()) : device_yaml;
    loc["source"] = "dds";
    localization_yaml = scratch_ + "/localization.yaml";
    writeYaml(loc, localization_yaml);
  }

  auto env = ddsEnvironment();
  if (!opt_.dds_profile.empty()) env["ROTAMAG_DDS_PARTICIPANT_PROFILE"] = opt_.dds_profile;
  const std::string bin = binDir();
  std::vector<std::string> plant_argv{bin + "/rotamag-plant-sim", "--config", plant_yaml};
  if (opt_.sim_clock) {
    env["ROTAMAG_CLOCK"] = "sim";
    // The model stands still until the whole stack and this test take part.
    std::string wait = "coil-drive,integration-test";
    if (opt_.start_planner) wait += ",field-planner";
    if (opt_.start_localization) wait += ",localization";
    plant_argv.insert(plant_argv.end(), {"--lockstep-wait", wait});
  } else {
    env["ROTAMAG_CLOCK"] = "wall";
  }
  argv_["plant"] = plant_argv;
  // --realtime: SCHED_FIFO for the 1 kHz loop where permitted (else normal scheduling, logged). A starved
  // drive holds its output and the swimmer stops being propelled: with the test machine's other work on the
  // same two cores, that, not the code, decided the hover tests (docs/decisions.md "Tests").
  argv_["drive"] = {bin + "/rotamag-coil-drive", "--config", drive_yaml, "--coils", (config_dir / "coils.yaml").string(),
                    "--realtime"};
  env_ = env;
  plant_ = launch("plant", scratch_ + "/plant.log");
  drive_ = launch("drive", scratch_ + "/drive.log");
  if (opt_.start_planner) startPlanner();

  if (opt_.start_localization) {
    argv_["localization"] = {bin + "/rotamag-localization", "--config", localization_yaml};
    localization_ = launch("localization", scratch_ + "/localization.log");
  }

  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  for (const auto& [k, v] : opt_.service_env["test"]) setenv(k.c_str(), v.c_str(), 1);
  node_ = std::make_unique<dds::Node>("integration-test");
  clock_ = std::make_unique<dds::ServiceClock>(*node_);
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
  clock_.reset();  // leaves the lock-step: the services run their shutdown in model time without the test
  node_.reset();
  if (!opt_.dds_profile.empty()) unsetenv("ROTAMAG_DDS_PARTICIPANT_PROFILE");  // set for this process's node
  if (localization_) localization_->stop();
  if (standby_) standby_->stop();
  if (planner_) planner_->stop();
  if (drive_) drive_->stop();
  if (plant_) plant_->stop();
}

double BenchStack::now() {
  if (simulated()) return clock_->get().nowNs() * 1e-9;
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void BenchStack::advance(double seconds) {
  if (!simulated()) {
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, seconds)));
    return;
  }
  Clock& c = clock_->get();
  const int64_t until = c.nowNs() + secondsToNs(seconds);
  const auto wall_limit = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  // sleepUntil returns early on a wake-up; the simulated clock does not move while nothing answers, so a stop of
  // the whole stack is caught by the wall-clock limit (the plant re-sends each tick every 100 ms).
  while (!c.sleepUntil(until)) {
    if (std::chrono::steady_clock::now() > wall_limit)
      throw std::runtime_error("the simulated clock stood still for 60 s of wall time\n" + logs());
  }
}

void BenchStack::startPlanner() {
  argv_["planner"] = {binDir() + "/rotamag-field-planner", "--config", planner_yaml_, "--realtime"};
  planner_ = launch("planner", scratch_ + "/planner.log");
  if (opt_.standby_planner) {
    if (opt_.sim_clock) throw std::invalid_argument("BenchStack: a standby planner needs the wall clock");
    argv_["standby"] = {binDir() + "/rotamag-field-planner", "--config", planner_yaml_, "--realtime", "--standby"};
    standby_ = launch("standby", scratch_ + "/standby.log");
  }
}

std::unique_ptr<ServiceProcess> BenchStack::launch(const std::string& name, const std::string& log) {
  std::vector<std::string> argv = opt_.service_prefix[name];
  argv.insert(argv.end(), argv_[name].begin(), argv_[name].end());
  std::map<std::string, std::string> env = env_;
  for (const auto& [k, v] : opt_.service_env[name]) env[k] = v;
  return std::make_unique<ServiceProcess>(name, argv, env, log);
}

ServiceProcess* BenchStack::service(const std::string& name) {
  if (name == "plant") return plant_.get();
  if (name == "drive") return drive_.get();
  if (name == "planner") return planner_.get();
  if (name == "standby") return standby_.get();
  if (name == "localization") return localization_.get();
  throw std::invalid_argument("BenchStack: no service '" + name + "'");
}

void BenchStack::restart(const std::string& name) {
  std::unique_ptr<ServiceProcess>* slot = name == "plant"          ? &plant_
                                          : name == "drive"        ? &drive_
                                          : name == "planner"      ? &planner_
                                          : name == "standby"      ? &standby_
                                          : name == "localization" ? &localization_
                                                                   : nullptr;
  if (slot == nullptr || argv_.count(name) == 0) throw std::invalid_argument("BenchStack: cannot restart '" + name + "'");
  if (*slot) (*slot)->stop();
  const std::string log = scratch_ + "/" + name + ".restart" + std::to_string(++restarts_) + ".log";
  *slot = launch(name, log);
}

void BenchStack::runAxisResponseCalibration(double timeout_s) {
  ServiceProcess cli("calibrate",
                     std::vector<std::string>{binDir() + "/rotamag", "calibrate", "axis-response", "--calibration",
                                              cal_yaml_},
                     env_, scratch_ + "/calibrate_axis.log");
  // The CLI joins the lock-step; the test keeps advancing (bounded in model and in wall time).
  const auto wall_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (int i = 0; cli.running() && i < 1200; ++i) {
    if (simulated()) advance(0.1);
    else std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() > wall_end) break;
  }
  const int rc = cli.stop();
  if (rc != 0) throw std::runtime_error("rotamag calibrate axis-response failed (" + std::to_string(rc) + "):\n" +
                                       cli.logTail());
}

void BenchStack::waitReady(double timeout_s) {
  const auto ms = std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  double joined_at = 0;
  if (simulated()) {
    // Joining waits for the plant's first tick; the plant steps once every service has joined too.
    clock_->join();
    if (!clock_->sim()->joined()) throw std::runtime_error("could not join the simulated clock\n" + logs());
    joined_at = now();
  }
  if (simulated()) {
    // Holding the first tick: every stream this test watches is matched before model time moves.
    if (!truth_->waitForMatch(ms) || !coils_->waitForMatch(ms) || !drive_status_->waitForMatch(ms) ||
        !commands_->waitForMatch(ms) || (planner_ && !planner_status_->waitForMatch(ms)) ||
        (localization_ && !pose_->waitForMatch(ms)))
      throw std::runtime_error("services did not match the test's readers\n" + logs());
  }
  auto waitSample = [&](auto& reader) {
    if (!simulated()) return reader->waitForSample(ms).has_value();
    for (int i = 0; i < 2000 && !reader->latest(); ++i) advance(0.01);  // 20 s of model time at most
    return reader->latest().has_value();
  };
  if (!waitSample(truth_)) throw std::runtime_error("no ground truth within timeout\n" + logs());
  if (!waitSample(drive_status_)) throw std::runtime_error("no drive status within timeout\n" + logs());
  if (planner_ && !velocity_->waitForMatch(ms)) throw std::runtime_error("planner did not subscribe\n" + logs());
  if (!setpoint_->waitForMatch(ms)) throw std::runtime_error("drive did not subscribe to setpoints\n" + logs());
  if (localization_ && !waitSample(pose_)) throw std::runtime_error("no localized pose within timeout\n" + logs());
  if (simulated()) {
    // How many ticks readiness took depends on discovery (a sample written before a reader matched is never
    // seen); the test starts at the next whole second of model time, so runs are reproducible.
    const double t = now() - joined_at;
    advance(std::ceil(t + 1e-6) - t);
  }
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
  advance(seconds);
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

uint64_t BenchStack::healthCounter(const std::string& service, const std::string& counter) const {
  uint64_t v = 0;
  for (const msg::Health& h : healthOf(service))
    for (const auto& c : h.counters())
      if (c.name().to_string() == counter) v = std::max<uint64_t>(v, c.value());
  return v;
}

bool BenchStack::awaitHealthCounter(const std::string& service, const std::string& counter, uint64_t n,
                                    double wall_seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wall_seconds);
  while (healthCounter(service, counter) < n) {
    if (std::chrono::steady_clock::now() > end) return false;
    advance(0.01);
  }
  return true;
}

std::string BenchStack::logs() const {
  std::string s;
  for (const ServiceProcess* p : {plant_.get(), drive_.get(), planner_.get(), standby_.get(), localization_.get()})
    if (p) s += "---- " + p->logPath() + "\n" + p->logTail(3000) + "\n";
  return s;
}

Vec3 positionNow(const BenchStack& s) {
  auto t = s.latestTruth();
  if (!t) throw std::runtime_error("no ground truth");
  return Vec3(t->position().x(), t->position().y(), t->position().z());
}

void sendPathAccepted(BenchStack& s, const std::vector<std::pair<Vec3, double>>& path) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    s.sendPath(path);
    const double t0 = s.now();
    while (s.now() - t0 < 1.0) {
      auto st = s.latestPlanner();
      if (st && st->mode() == msg::PLANNER_POSITION) return;
      s.advance(0.02);
    }
  }
  throw std::runtime_error("planner never accepted the path\n" + s.logs());
}

namespace {
double maxAbs3(const std::array<double, 3>& c) { return std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2])}); }
}  // namespace

double maxAbsCurrent(const msg::CoilState& c) { return maxAbs3(c.current()); }
double maxAbsCurrent(const msg::CoilCommand& c) { return maxAbs3(c.current()); }

double currentEnvelope(BenchStack& s, double seconds) {
  double m = 0;
  const double end = s.now() + seconds;
  while (s.now() < end) {
    if (auto c = s.latestCoils()) m = std::max(m, maxAbsCurrent(*c));
    s.advance(0.005);
  }
  return m;
}

Vec3 holdWhereItIs(BenchStack& s, double hover_s) {
  s.sendVelocity(Vec3::Zero());
  s.advance(hover_s);
  const Vec3 p0 = positionNow(s);
  sendPathAccepted(s, {{p0, 0.0}});
  return p0;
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

#include "magnet_stack.h"

#include <sched.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "rotamag/dds/msg_convert.h"
#include "rotamag/magnet/axis_map.h"
#include "rotamag/util/realtime.h"

namespace rotamag::testing {

namespace {

Vec3 v3(const msg::Vector3& m) { return Vec3(m.x(), m.y(), m.z()); }

}  // namespace

MagnetStack::MagnetStack(MagnetStackOptions options) : opt_(std::move(options)) {
  scratch_ = scratchDir(opt_.name);
  const std::filesystem::path config_dir = std::filesystem::path(sourceDir()) / "deploy" / "config";
  const std::string plant_yaml = std::filesystem::path(opt_.plant_file).is_absolute()
                                     ? opt_.plant_file
                                     : (config_dir / opt_.plant_file).string();
  // The holder's spin axis (the plant's rotating_dipole) turns the magnet state's orientation into a world axis.
  const YAML::Node plant = YAML::LoadFile(plant_yaml);
  for (const auto& s : plant["field_sources"])
    if (s["type"] && s["type"].as<std::string>() == "rotating_dipole" && s["spin_axis"]) {
      const auto a = s["spin_axis"].as<std::vector<double>>();
      holder_spin_axis_ = Vec3(a.at(0), a.at(1), a.at(2)).normalized();
    }

  auto env = ddsEnvironment();
  const std::string bin = binDir();
  std::vector<std::string> plant_argv{bin + "/rotamag-plant-sim", "--config", plant_yaml};
  if (opt_.sim_clock) {
    env["ROTAMAG_CLOCK"] = "sim";
    std::string wait = "motor-drive,integration-test";
    if (opt_.start_planner) wait += ",field-planner";
    if (opt_.start_localization) wait += ",localization";
    plant_argv.insert(plant_argv.end(), {"--lockstep-wait", wait});
  } else {
    env["ROTAMAG_CLOCK"] = "wall";
  }
  // Paced: the motor drive and the planner --realtime (SCHED_FIFO where permitted), as the coil stack runs its
  // drive and planner, so a loaded machine does not trip the 80 ms watchdog falsely (docs/reliability.md).
  const std::vector<std::string> realtime =
      opt_.sim_clock ? std::vector<std::string>{} : std::vector<std::string>{"--realtime"};
  argv_["plant"] = plant_argv;
  argv_["drive"] = {bin + "/rotamag-motor-drive", "--config", (config_dir / "motor_drive.yaml").string()};
  argv_["drive"].insert(argv_["drive"].end(), realtime.begin(), realtime.end());
  argv_["planner"] = {bin + "/rotamag-field-planner", "--config",
                      std::filesystem::path(opt_.planner_file).is_absolute()
                          ? opt_.planner_file
                          : (config_dir / opt_.planner_file).string()};
  argv_["planner"].insert(argv_["planner"].end(), realtime.begin(), realtime.end());
  env_ = env;
  plant_ = std::make_unique<ServiceProcess>("plant", argv_["plant"], env, scratch_ + "/plant.log");
  drive_ = std::make_unique<ServiceProcess>("motor_drive", argv_["drive"], env, scratch_ + "/motor_drive.log");
  if (opt_.start_planner)
    planner_ = std::make_unique<ServiceProcess>("planner", argv_["planner"], env, scratch_ + "/planner.log");
  if (opt_.start_localization)
    localization_ = std::make_unique<ServiceProcess>(
        "localization",
        std::vector<std::string>{bin + "/rotamag-localization", "--config",
                                 (config_dir / "localization_magnet.yaml").string()},
        env, scratch_ + "/localization.log");

  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  // Paced, the test's participant is the measuring instrument: its receive threads (created with the participant,
  // inheriting the creating thread's policy) run SCHED_FIFO below the drive (80) and the planner (60) where
  // permitted, so a loaded machine does not starve the readers that time a fault (best-effort samples overwritten
  // unseen). This thread goes back to normal scheduling at once: the services it forks later must not inherit it.
  const bool observer_fifo = !opt_.sim_clock && [] {
    std::string why;
    return tryRealtime(40, why);
  }();
  node_ = std::make_unique<dds::Node>("integration-test");
  if (observer_fifo) {
    sched_param normal{};
    sched_setscheduler(0, SCHED_OTHER, &normal);
  }
  clock_ = std::make_unique<dds::ServiceClock>(*node_);
  task_ = node_->makeWriter<msg::MagnetTaskPubSubType>(dds::topic::kMagnetTask, "command");
  if (!opt_.start_localization)
    pose_relay_ = node_->makeWriter<msg::DevicePosePubSubType>(dds::topic::kDevicePose, "stream");
  magnet_ = node_->makeReader<msg::MagnetStatePubSubType>(
      dds::topic::kMagnetState, "stream", [this](const msg::MagnetState& m, const auto&) {
        std::lock_guard<std::mutex> lock(mutex_);
        have_magnet_ = true;
        current_.magnet = v3(m.position());
        const Quat q(m.orientation().w(), m.orientation().x(), m.orientation().y(), m.orientation().z());
        current_.spin_axis = (q.normalized() * holder_spin_axis_).normalized();
        current_.dipole = v3(m.dipole_moment());
        current_.spin_rate = m.spin_rate();
      });
  truth_ = node_->makeReader<msg::DeviceStatePubSubType>(
      dds::topic::kGroundTruth, "stream", [this](const msg::DeviceState& s, const auto&) {
        if (s.device_id().to_string() != opt_.device_id) return;
        std::lock_guard<std::mutex> lock(mutex_);
        current_.t = s.sim_time();
        current_.device = v3(s.position());
        current_.device_velocity = v3(s.velocity());
        current_.device_angular_velocity = v3(s.angular_velocity());
        current_.force = v3(s.magnetic_force());
        have_sample_ = have_magnet_;
        if (recording_ && have_magnet_) samples_.push_back(current_);
        if (pose_relay_) {
          msg::DevicePose p;
          p.header().stamp_ns(s.header().stamp_ns());
          p.frame_stamp_ns(s.header().stamp_ns());
          p.device_id(opt_.device_id);
          p.position(s.position());
          p.confidence(1.0);
          pose_relay_->write(p);
        }
      });
  planner_status_ = node_->makeReader<msg::MagnetPlannerStatusPubSubType>(dds::topic::kMagnetPlannerStatus, "stream");
  drive_status_ = node_->makeReader<msg::MagnetDriveStatusPubSubType>(dds::topic::kMagnetDriveStatus, "stream");
}

MagnetStack::~MagnetStack() {
  // The relay writes from the ground-truth callback: end it before the participant goes.
  truth_.reset();
  pose_relay_.reset();
  clock_.reset();  // leaves the lock-step: the services run their shutdown in model time without the test
  magnet_.reset();
  planner_status_.reset();
  drive_status_.reset();
  task_.reset();
  node_.reset();
  if (localization_) localization_->stop();
  if (planner_) planner_->stop();
  if (drive_) drive_->stop();
  if (plant_) plant_->stop();
}

void MagnetStack::restart(const std::string& name) {
  std::unique_ptr<ServiceProcess>* slot = name == "plant"     ? &plant_
                                          : name == "drive"   ? &drive_
                                          : name == "planner" ? &planner_
                                                              : nullptr;
  if (slot == nullptr || (name == "planner" && !opt_.start_planner))
    throw std::invalid_argument("MagnetStack: cannot restart '" + name + "'");
  if (*slot) (*slot)->stop();
  const std::string log = scratch_ + "/" + name + ".restart" + std::to_string(++restarts_) + ".log";
  *slot = std::make_unique<ServiceProcess>(name, argv_[name], env_, log);
}

double MagnetStack::now() {
  if (simulated()) return clock_->get().nowNs() * 1e-9;
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void MagnetStack::advance(double seconds) {
  if (!simulated()) {
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, seconds)));
    return;
  }
  Clock& c = clock_->get();
  const int64_t until = c.nowNs() + static_cast<int64_t>(seconds * 1e9);
  const auto wall_limit = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!c.sleepUntil(until)) {
    if (std::chrono::steady_clock::now() > wall_limit)
      throw std::runtime_error("the simulated clock stood still for 60 s of wall time\n" + logs());
  }
}

void MagnetStack::waitReady(double timeout_s) {
  const auto ms = std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
  double joined_at = 0;
  if (simulated()) {
    clock_->join();
    if (!clock_->sim()->joined()) throw std::runtime_error("could not join the simulated clock\n" + logs());
    joined_at = now();
    if (!truth_->waitForMatch(ms) || !magnet_->waitForMatch(ms) || !drive_status_->waitForMatch(ms) ||
        (planner_ && !planner_status_->waitForMatch(ms)))
      throw std::runtime_error("services did not match the test's readers\n" + logs());
  }
  auto waitSample = [&](auto& reader) {
    if (!simulated()) return reader->waitForSample(ms).has_value();
    for (int i = 0; i < 2000 && !reader->latest(); ++i) advance(0.01);
    return reader->latest().has_value();
  };
  if (!waitSample(truth_)) throw std::runtime_error("no ground truth within timeout\n" + logs());
  if (!waitSample(magnet_)) throw std::runtime_error("no magnet state within timeout\n" + logs());
  if (!waitSample(drive_status_)) throw std::runtime_error("no motor drive status within timeout\n" + logs());
  if (planner_ && !task_->waitForMatch(ms)) throw std::runtime_error("planner did not subscribe to tasks\n" + logs());
  if (simulated()) {
    const double t = now() - joined_at;
    advance(std::ceil(t + 1e-6) - t);
  }
}

void MagnetStack::sendTask(msg::MagnetTask task) {
  task.header().stamp_ns(dds::nowNs());
  if (task.device_id().size() == 0) task.device_id(opt_.device_id);
  task_->write(task);
}

std::vector<MagnetRigSample> MagnetStack::record(double seconds) {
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

std::optional<MagnetRigSample> MagnetStack::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_sample_) return std::nullopt;
  return current_;
}

std::optional<msg::MagnetPlannerStatus> MagnetStack::latestPlanner() const { return planner_status_->latest(); }
std::optional<msg::MagnetDriveStatus> MagnetStack::latestDrive() const { return drive_status_->latest(); }

std::string MagnetStack::logs() const {
  std::string out;
  for (const ServiceProcess* p : {plant_.get(), drive_.get(), planner_.get(), localization_.get()})
    if (p) out += p->logTail() + "\n";
  return out;
}

double fieldAxisErrorDeg(const MagnetRigSample& s, const Vec3& w_h) {
  const Vec3 w = magnet::fieldAxisFromActuatorAxis(s.spin_axis, s.device - s.magnet);  // ch.4 eq 6
  return std::acos(std::clamp(w.dot(w_h.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

}  // namespace rotamag::testing

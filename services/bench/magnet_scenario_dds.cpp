#include "magnet_scenario_dds.h"

#include "rotamag/dds/msg_convert.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"

namespace rotamag::bench {

namespace {
using dds::toMsg;
Vec3 v3(const msg::Vector3& m) { return dds::fromMsg(m); }
using Info = eprosima::fastdds::dds::SampleInfo;
// The relay marks its poses with this track_id (the localization numbers its tracks from 1), so poses from
// anyone else are told apart: they mean a localization is running.
constexpr uint32_t kRelayTrackId = 0xFFFFFFFFu;
}  // namespace

MagnetScenarioNode::MagnetScenarioNode(const std::string& device_id, const Vec3& holder_spin_axis)
    : device_id_(device_id), holder_axis_(holder_spin_axis.normalized()) {
  node_ = std::make_unique<dds::Node>("scenario");
  clock_ = std::make_unique<dds::ServiceClock>(*node_);
  task_ = node_->makeWriter<msg::MagnetTaskPubSubType>(dds::topic::kMagnetTask, "command");
  pose_ = node_->makeWriter<msg::DevicePosePubSubType>(dds::topic::kDevicePose, "stream");
  pose_reader_ = node_->makeReader<msg::DevicePosePubSubType>(
      dds::topic::kDevicePose, "stream", [this](const msg::DevicePose& m, const Info&) {
        // Our own relayed samples come back to us too: only another writer's count as the localization's.
        if (m.track_id() != kRelayTrackId) foreign_pose_ = true;
        if (m.device_id() != device_id_) return;
        if (!recording_) return;
        const double t = timeOf(m.header().stamp_ns());
        std::lock_guard<std::mutex> lock(mutex_);
        rec_.poses.emplace_back(t, v3(m.position()));
      });
  truth_ = node_->makeReader<msg::DeviceStatePubSubType>(
      dds::topic::kGroundTruth, "stream", [this](const msg::DeviceState& m, const Info&) {
        const std::string id = m.device_id().to_string();
        if (relay_) {  // every device the plant runs (a row may fly another than the scenario's)
          msg::DevicePose p;
          p.header().stamp_ns(m.header().stamp_ns());
          p.frame_stamp_ns(m.header().stamp_ns());
          p.device_id(m.device_id());
          p.position(m.position());
          p.track_id(kRelayTrackId);
          p.confidence(1.0);
          pose_->write(p);
        }
        std::lock_guard<std::mutex> lock(mutex_);
        latest_[id] = v3(m.position());
        if (!recording_) return;
        DeviceTruthSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.device_id = id;
        s.position = v3(m.position());
        s.velocity = v3(m.velocity());
        s.force = v3(m.magnetic_force());
        if (!rec_.truth.empty() && s.t < rec_.truth.back().t) return;  // keep time order
        rec_.truth.push_back(s);
      });
  magnet_ = node_->makeReader<msg::MagnetStatePubSubType>(
      dds::topic::kMagnetState, "stream", [this](const msg::MagnetState& m, const Info&) {
        if (!recording_) return;
        MagnetStateSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.position = v3(m.position());
        const Quat q(m.orientation().w(), m.orientation().x(), m.orientation().y(), m.orientation().z());
        s.spin_axis = (q.normalized() * holder_axis_).normalized();
        s.spin_rate = m.spin_rate();
        s.dipole = v3(m.dipole_moment());
        std::lock_guard<std::mutex> lock(mutex_);
        if (!rec_.magnet.empty() && s.t < rec_.magnet.back().t) return;
        rec_.magnet.push_back(s);
      });
  planner_ = node_->makeReader<msg::MagnetPlannerStatusPubSubType>(
      dds::topic::kMagnetPlannerStatus, "stream", [this](const msg::MagnetPlannerStatus& m, const Info&) {
        if (!recording_) return;
        MagnetStatusSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.active = m.active();
        s.field_axis = v3(m.field_axis());
        s.magnet_target = v3(m.magnet_target());
        s.spin_rate = m.spin_rate();
        s.sync_limit = m.sync_limit();
        s.step_outs = static_cast<int>(m.step_outs());
        s.note = m.note().to_string();
        std::lock_guard<std::mutex> lock(mutex_);
        if (!rec_.planner.empty() && s.t < rec_.planner.back().t) return;
        rec_.planner.push_back(s);
      });
  drive_ = node_->makeReader<msg::MagnetDriveStatusPubSubType>(
      dds::topic::kMagnetDriveStatus, "stream", [this](const msg::MagnetDriveStatus& m, const Info&) {
        if (!recording_) return;
        MagnetDriveSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.mode = static_cast<int>(m.mode());
        s.spin_rate = m.spin_rate();
        s.retracting = m.retracting();
        s.rejected_setpoints = m.rejected_setpoints();
        std::lock_guard<std::mutex> lock(mutex_);
        rec_.drive.push_back(s);
      });
  node_->setState(dds::HealthState::kOk);
}

MagnetScenarioNode::~MagnetScenarioNode() {
  // The relay writes from the ground-truth callback: end it before its writer and the participant go.
  relay_ = false;
  truth_.reset();
  pose_reader_.reset();
  pose_.reset();
  clock_.reset();
}

double MagnetScenarioNode::timeOf(int64_t stamp_ns) const {
  const int64_t stamp = stamp_ns != 0 ? stamp_ns : dds::nowNs();
  return static_cast<double>(stamp - start_ns_.load()) * 1e-9;
}

std::string MagnetScenarioNode::waitForPeers(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(1), std::chrono::duration_cast<std::chrono::milliseconds>(
                                                      deadline - std::chrono::steady_clock::now()));
  };
  std::string missing;
  if (!task_->waitForMatch(left())) missing += " field planner (reader of rotamag/magnet/task);";
  if (!planner_->waitForMatch(left())) missing += " field planner (writer of rotamag/magnet/planner_status);";
  if (!truth_->waitForMatch(left())) missing += " plant (writer of rotamag/device/ground_truth);";
  if (!magnet_->waitForMatch(left())) missing += " plant (writer of rotamag/magnet/state);";
  if (!drive_->waitForMatch(left())) missing += " motor drive (writer of rotamag/magnet/drive_status);";
  if (!missing.empty()) missing.pop_back();
  return missing;
}

void MagnetScenarioNode::startRecording(int64_t start_ns) {
  start_ns_ = start_ns;
  recording_ = true;
}

bool MagnetScenarioNode::sendTask(const MagnetTaskSpec& t, const std::string& device_id, const Vec3& start, int segment) {
  msg::MagnetTask m;
  m.device_id(device_id);
  m.placement(static_cast<msg::MagnetPlacement>(static_cast<int>(t.placement)));
  m.field_axis(toMsg(t.field_axis));
  m.direction(toMsg(t.direction));
  for (const auto& p : t.path) m.path().push_back(toMsg(Vec3(start + p)));
  m.offset(toMsg(t.offset));
  for (const auto& w : t.trajectory) {
    msg::MagnetWaypoint mw;
    mw.position(toMsg(Vec3(start + w.offset)));
    mw.speed(w.speed);
    m.trajectory().push_back(mw);
  }
  m.actuator_axis(toMsg(t.actuator_axis));
  m.distance(t.distance);
  m.spin_rate(t.spin_rate);
  m.profile(static_cast<msg::SpinProfile>(static_cast<int>(t.profile)));
  m.allow_step_out(t.allow_step_out);
  m.duration(0);  // the next segment's task (or the final cancel) replaces it
  m.enable(true);
  const int64_t stamp = dds::nowNs();
  m.header().stamp_ns(stamp);
  const bool ok = task_->write(m);
  TaskSample s;
  s.t = timeOf(stamp);
  s.segment = segment;
  s.device_start = start;
  std::lock_guard<std::mutex> lock(mutex_);
  rec_.tasks.push_back(s);
  return ok;
}

bool MagnetScenarioNode::sendCancel(const std::string& device_id, int segment) {
  msg::MagnetTask m;
  m.device_id(device_id);
  m.enable(false);
  const int64_t stamp = dds::nowNs();
  m.header().stamp_ns(stamp);
  const bool ok = task_->write(m);
  TaskSample s;
  s.t = timeOf(stamp);
  s.segment = segment;
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = latest_.find(device_id); it != latest_.end()) s.device_start = it->second;
  rec_.tasks.push_back(s);
  return ok;
}

std::optional<Vec3> MagnetScenarioNode::latestDevice(const std::string& device_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = latest_.find(device_id);
  if (it == latest_.end()) return std::nullopt;
  return it->second;
}

std::set<std::string> MagnetScenarioNode::devicesSeen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> out;
  for (const auto& [k, v] : latest_) out.insert(k);
  return out;
}

MagnetRecording MagnetScenarioNode::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rec_;
}

}  // namespace rotamag::bench

#include "scenario_dds.h"

#include "rotamag/dds/msg_convert.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"

namespace rotamag::bench {

namespace {
using dds::toMsg;
Vec3 v3(const msg::Vector3& m) { return dds::fromMsg(m); }
using Info = eprosima::fastdds::dds::SampleInfo;
}  // namespace

ScenarioNode::ScenarioNode(const std::string& device_id) : device_id_(device_id) {
  node_ = std::make_unique<dds::Node>("scenario");
  clock_ = std::make_unique<dds::ServiceClock>(*node_);
  velocity_ = node_->makeWriter<msg::VelocityCommandPubSubType>(dds::topic::kVelocityCommand, "command");
  goal_ = node_->makeWriter<msg::PositionGoalPubSubType>(dds::topic::kPositionGoal, "command");
  control_ = node_->makeWriter<msg::DriveControlPubSubType>(dds::topic::kDriveControl, "command");
  // Poses are watched from the start (the closed-loop part checks for them) and recorded once recording.
  pose_reader_ = node_->makeReader<msg::DevicePosePubSubType>(
      dds::topic::kDevicePose, "stream", [this](const msg::DevicePose& m, const Info&) {
        if (m.device_id() != device_id_) return;
        const Vec3 p = v3(m.position());
        if (!p.allFinite()) return;
        std::lock_guard<std::mutex> lock(mutex_);
        pose_ = p;
        pose_arrival_ns_ = dds::nowNs();
        if (!recording_) return;
        PoseSample s;
        s.t = timeOf(m.header().stamp_ns());
        s.frame_t = m.frame_stamp_ns() != 0 ? timeOf(m.frame_stamp_ns()) : s.t - m.processing_latency();
        if (s.t < 0) return;
        s.latency = m.processing_latency();
        s.track_id = m.track_id();
        s.position = p;
        s.confidence = m.confidence();
        rec_.poses.push_back(s);
      });
  // Recorded streams use best-effort readers: they match reliable and best-effort writers alike.
  ground_truth_ = node_->makeReader<msg::DeviceStatePubSubType>(
      dds::topic::kGroundTruth, "stream", [this](const msg::DeviceState& m, const Info&) {
        if (!recording_ || m.device_id() != device_id_) return;
        GroundTruthSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.sim_time = m.sim_time();
        s.position = v3(m.position());
        s.velocity = v3(m.velocity());
        s.orientation = Quat(m.orientation().w(), m.orientation().x(), m.orientation().y(), m.orientation().z());
        s.angular_velocity = v3(m.angular_velocity());
        std::lock_guard<std::mutex> lock(mutex_);
        if (!rec_.ground_truth.empty() && s.t < rec_.ground_truth.back().t) return;  // keep time order
        rec_.ground_truth.push_back(s);
      });
  planner_ = node_->makeReader<msg::PlannerStatusPubSubType>(
      dds::topic::kPlannerStatus, "stream", [this](const msg::PlannerStatus& m, const Info&) {
        if (!recording_ || m.device_id() != device_id_) return;
        PlannerSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.mode = static_cast<int>(m.mode());
        s.requested_velocity = v3(m.requested_velocity());
        s.commanded_velocity = v3(m.commanded_velocity());
        s.axis = v3(m.axis());
        s.omega = m.omega();
        s.omega_unlimited = m.omega_unlimited();
        s.step_out_limited = m.step_out_limited();
        std::lock_guard<std::mutex> lock(mutex_);
        planner_mode_ = s.mode;
        rec_.planner.push_back(s);
      });
  coil_ = node_->makeReader<msg::CoilStatePubSubType>(
      dds::topic::kCoilState, "stream", [this](const msg::CoilState& m, const Info&) {
        if (!recording_) return;
        CoilSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.sim_time = m.sim_time();
        for (int i = 0; i < 3; ++i) s.current[i] = m.current()[i], s.voltage[i] = m.voltage()[i];
        s.field = v3(m.field_at_center());
        s.fault_flags = m.fault_flags();
        std::lock_guard<std::mutex> lock(mutex_);
        rec_.coil.push_back(s);
      });
  drive_ = node_->makeReader<msg::DriveStatusPubSubType>(
      dds::topic::kDriveStatus, "stream", [this](const msg::DriveStatus& m, const Info&) {
        if (!recording_) return;
        DriveSample s;
        s.t = timeOf(m.header().stamp_ns());
        if (s.t < 0) return;
        s.mode = static_cast<int>(m.mode());
        s.axis = v3(m.axis());
        s.angular_velocity = m.angular_velocity();
        s.magnitude = m.magnitude();
        s.requested_magnitude = m.requested_magnitude();
        s.limit_scale = m.limit_scale();
        for (int i = 0; i < 3; ++i) s.current[i] = m.current()[i];
        s.rejected_setpoints = m.rejected_setpoints();
        std::lock_guard<std::mutex> lock(mutex_);
        rec_.drive.push_back(s);
      });
  node_->setState(dds::HealthState::kOk);
}

double ScenarioNode::timeOf(int64_t stamp_ns) const {
  // A sample without a source stamp is timed on arrival.
  const int64_t stamp = stamp_ns != 0 ? stamp_ns : dds::nowNs();
  return static_cast<double>(stamp - start_ns_.load()) * 1e-9;
}

std::string ScenarioNode::waitForPeers(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(1), std::chrono::duration_cast<std::chrono::milliseconds>(
                                                      deadline - std::chrono::steady_clock::now()));
  };
  std::string missing;
  if (!velocity_->waitForMatch(left())) missing += " field planner (reader of rotamag/device/velocity_command);";
  if (!ground_truth_->waitForMatch(left())) missing += " plant (writer of rotamag/device/ground_truth);";
  if (!planner_->waitForMatch(left())) missing += " field planner (writer of rotamag/planner/status);";
  if (!missing.empty()) missing.pop_back();
  return missing;
}

bool ScenarioNode::enableDrive(std::chrono::milliseconds match_timeout) {
  // Both the drive and the planner read this topic; the drive is the one that needs it.
  control_->waitForMatch(match_timeout, 2);
  if (control_->matched() == 0) return false;
  msg::DriveControl c;
  c.enable(true);
  c.reason("bench scenario start");
  return control_->write(c);
}

void ScenarioNode::startRecording(int64_t start_ns) {
  start_ns_ = start_ns;
  recording_ = true;
}

int64_t ScenarioNode::sendVelocity(const Vec3& v, int segment) {
  msg::VelocityCommand c;
  c.device_id(device_id_);
  c.velocity(toMsg(v));
  const int64_t stamp = dds::nowNs();
  c.header().stamp_ns(stamp);
  velocity_->write(c);
  CommandSample s;
  s.t = timeOf(stamp);
  s.segment = segment;
  s.velocity = v;
  std::lock_guard<std::mutex> lock(mutex_);
  rec_.commands.push_back(s);
  return stamp;
}

bool ScenarioNode::sendGoal(const Vec3& start, const std::vector<Vec3>& waypoints, const std::vector<double>& speeds,
                            double tolerance, int segment) {
  msg::PositionGoal g;
  g.device_id(device_id_);
  for (size_t k = 0; k < waypoints.size(); ++k) {
    msg::Waypoint w;
    w.position(toMsg(waypoints[k]));
    w.speed(speeds[k]);
    g.waypoints().push_back(w);
  }
  g.tolerance(tolerance);
  g.hold_last(true);
  const int64_t stamp = dds::nowNs();
  g.header().stamp_ns(stamp);
  const bool ok = goal_->write(g);
  GoalSample s;
  s.t = timeOf(stamp);
  s.segment = segment;
  s.start = start;
  s.waypoints = waypoints;
  s.speeds = speeds;
  std::lock_guard<std::mutex> lock(mutex_);
  rec_.goals.push_back(s);
  return ok;
}

bool ScenarioNode::goalMatched() const { return goal_->matched() > 0; }

std::optional<std::pair<Vec3, double>> ScenarioNode::latestPose() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!pose_) return std::nullopt;
  return std::make_pair(*pose_, (dds::nowNs() - pose_arrival_ns_) * 1e-9);
}

int ScenarioNode::plannerMode() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return planner_mode_;
}

Recording ScenarioNode::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rec_;
}

}  // namespace rotamag::bench

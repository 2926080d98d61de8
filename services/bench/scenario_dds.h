#pragma once
// DDS side of the scenario runner: the velocity-command, position-goal and drive-control writers, and
// readers that turn ground truth, localized poses, planner status, coil state and drive status into the plain
// samples of rotamag_bench_lib.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rotamag/bench/recording.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coil.h"
#include "rotamag/msg/device.h"

namespace rotamag::bench {

class ScenarioNode {
 public:
  explicit ScenarioNode(const std::string& device_id);

  // Waits (bounded) for the planner to read our commands and the plant to publish ground truth. Returns ""
  // or the list of what did not match.
  std::string waitForPeers(std::chrono::milliseconds timeout);
  // rotamag/drive/control enable=true (the drive may start disabled); false if no drive listens.
  bool enableDrive(std::chrono::milliseconds match_timeout);

  // From now on samples are recorded with t = stamp - start.
  void startRecording(int64_t start_ns);
  int64_t sendVelocity(const Vec3& v, int segment);   // returns the stamp used [ns]
  // rotamag/device/goal: waypoints absolute [m], speeds [m/s]; `start` is recorded with it (the path's origin).
  bool sendGoal(const Vec3& start, const std::vector<Vec3>& waypoints, const std::vector<double>& speeds,
                double tolerance, int segment);
  bool goalMatched() const;  // the field planner reads rotamag/device/goal
  // Latest localized position of our device and its age (arrival, steady clock) [s]; nullopt before the first.
  std::optional<std::pair<Vec3, double>> latestPose() const;
  // Mode of the planner's latest status for our device (-1 before the first): 2 = position (closed loop).
  int plannerMode() const;
  Recording snapshot() const;

  dds::Node& node() { return *node_; }
  Clock& clock() { return clock_->get(); }
  void joinClock() { clock_->join(); }  // lock-step: the plant waits for the scenario's loop

 private:
  double timeOf(int64_t stamp_ns) const;

  std::string device_id_;
  std::atomic<int64_t> start_ns_{0};
  std::atomic<bool> recording_{false};
  mutable std::mutex mutex_;
  Recording rec_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::ServiceClock> clock_;  // after node_: goes first
  std::optional<Vec3> pose_;
  int64_t pose_arrival_ns_ = 0;  // process clock
  int planner_mode_ = -1;
  std::unique_ptr<dds::Writer<msg::VelocityCommand>> velocity_;
  std::unique_ptr<dds::Writer<msg::PositionGoal>> goal_;
  std::unique_ptr<dds::Reader<msg::DevicePose>> pose_reader_;
  std::unique_ptr<dds::Writer<msg::DriveControl>> control_;
  std::unique_ptr<dds::Reader<msg::DeviceState>> ground_truth_;
  std::unique_ptr<dds::Reader<msg::PlannerStatus>> planner_;
  std::unique_ptr<dds::Reader<msg::CoilState>> coil_;
  std::unique_ptr<dds::Reader<msg::DriveStatus>> drive_;
};

}  // namespace rotamag::bench

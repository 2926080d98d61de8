#pragma once
// DDS side of the magnet scenario runner (rotamag-magnet-scenario): the magnet-task writer, the optional relay
// of ground truth as device poses (while the magnet rig has no localization), and readers that turn ground truth,
// magnet state, magnet planner status and motor-drive status into the plain samples of rotamag_bench_lib.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "rotamag/bench/magnet_recording.h"
#include "rotamag/bench/magnet_scenario.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/device.h"
#include "rotamag/msg/magnet.h"

namespace rotamag::bench {

class MagnetScenarioNode {
 public:
  MagnetScenarioNode(const std::string& device_id, const Vec3& holder_spin_axis);
  ~MagnetScenarioNode();

  // Waits (bounded) for the planner to read tasks and publish status, the plant to publish ground truth and
  // magnet state, the motor drive to publish its status. Returns "" or what did not match.
  std::string waitForPeers(std::chrono::milliseconds timeout);
  // From now on every ground-truth sample (of every device) is also published as its pose (confidence 1).
  void startRelay() { relay_ = true; }
  bool relaying() const { return relay_; }
  // A pose (of any device) from someone else than this node: a localization is running.
  bool foreignPoseSeen() const { return foreign_pose_; }

  void startRecording(int64_t start_ns);
  // rotamag/magnet/task made absolute from `device_start`; false if it could not be written.
  bool sendTask(const MagnetTaskSpec& task, const std::string& device_id, const Vec3& device_start, int segment);
  bool sendCancel(const std::string& device_id, int segment);
  std::optional<Vec3> latestDevice(const std::string& device_id) const;  // ground truth
  std::set<std::string> devicesSeen() const;
  MagnetRecording snapshot() const;

  Clock& clock() { return clock_->get(); }
  void joinClock() { clock_->join(); }

 private:
  double timeOf(int64_t stamp_ns) const;

  std::string device_id_;
  Vec3 holder_axis_;
  std::atomic<int64_t> start_ns_{0};
  std::atomic<bool> recording_{false}, relay_{false}, foreign_pose_{false};
  mutable std::mutex mutex_;
  MagnetRecording rec_;
  std::map<std::string, Vec3> latest_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::ServiceClock> clock_;
  std::unique_ptr<dds::Writer<msg::MagnetTask>> task_;
  std::unique_ptr<dds::Writer<msg::DevicePose>> pose_;
  std::unique_ptr<dds::Reader<msg::DevicePose>> pose_reader_;
  std::unique_ptr<dds::Reader<msg::DeviceState>> truth_;
  std::unique_ptr<dds::Reader<msg::MagnetState>> magnet_;
  std::unique_ptr<dds::Reader<msg::MagnetPlannerStatus>> planner_;
  std::unique_ptr<dds::Reader<msg::MagnetDriveStatus>> drive_;
};

}  // namespace rotamag::bench

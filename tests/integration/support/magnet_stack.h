#pragma once
// Test support: the simulated permanent-magnet rig (seed ch.4-5) as real processes on this test's DDS domain —
// plant simulator (deploy/config/plant_magnet.yaml or another magnet-rig file), actuator-motor drive and
// (optionally) the field planner with planner_magnet.yaml — plus a test-side node that sends magnet tasks and
// records the device's ground truth and the magnet's state. On the simulated clock by default, like BenchStack.
//
// Device poses: with `start_localization` the rig's localization tracks the device from the plant's cameras;
// otherwise the test node relays the plant's ground truth as the device pose (planner and drive tested on their
// own; the tracking of the rig's devices has its own tests).
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "rotamag/util/types.h"
#include "service_process.h"

namespace rotamag::testing {

struct MagnetStackOptions {
  std::string name;                             // scratch folder name
  std::string plant_file = "plant_magnet.yaml"; // under deploy/config, or an absolute path
  std::string planner_file = "planner_magnet.yaml";  // likewise
  std::string device_id = "sphere1";
  bool start_planner = true;
  bool start_localization = false;
  bool sim_clock = true;  // false: paced on the wall clock, the motor drive and the planner --realtime (as on a rig)
};

// One instant of the rig: the device's ground truth and the magnet's state of the same plant step.
struct MagnetRigSample {
  double t = 0;                          // [s] the test's time
  Vec3 device = Vec3::Zero();            // device centre [m]
  Vec3 device_velocity = Vec3::Zero();   // [m/s]
  Vec3 device_angular_velocity = Vec3::Zero();
  Vec3 force = Vec3::Zero();             // magnetic force on the device [N]
  Vec3 magnet = Vec3::Zero();            // magnet centre [m]
  Vec3 spin_axis = Vec3::UnitX();        // world spin axis of the magnet (holder orientation x holder axis)
  Vec3 dipole = Vec3::Zero();            // [A m^2]
  double spin_rate = 0;                  // [rad/s]
};

class MagnetStack {
 public:
  explicit MagnetStack(MagnetStackOptions options);
  ~MagnetStack();

  dds::Node& node() { return *node_; }
  ServiceProcess* plant() { return plant_.get(); }
  ServiceProcess* drive() { return drive_.get(); }
  ServiceProcess* planner() { return planner_.get(); }
  // Starts "plant", "drive" or "planner" again with its command line (after a kill9(), say); the new log is
  // <name>.restart<N>.log in the scratch folder.
  void restart(const std::string& name);
  bool simulated() const { return clock_ && clock_->simulated(); }
  double now();
  void advance(double seconds);
  // Waits (bounded) until the device's ground truth and the magnet state flow.
  void waitReady(double timeout_s = 30.0);

  void sendTask(msg::MagnetTask task);
  // From now for `seconds` of test time: every ground-truth sample with the latest magnet state.
  std::vector<MagnetRigSample> record(double seconds);
  std::optional<MagnetRigSample> latest() const;
  std::optional<msg::MagnetPlannerStatus> latestPlanner() const;
  std::optional<msg::MagnetDriveStatus> latestDrive() const;
  const std::string& scratch() const { return scratch_; }
  std::string logs() const;

 private:
  MagnetStackOptions opt_;
  std::string scratch_;
  std::unique_ptr<ServiceProcess> plant_, drive_, planner_, localization_;
  std::map<std::string, std::string> env_;
  std::map<std::string, std::vector<std::string>> argv_;  // of each service, for restart()
  int restarts_ = 0;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::ServiceClock> clock_;
  std::unique_ptr<dds::Writer<msg::MagnetTask>> task_;
  std::unique_ptr<dds::Writer<msg::DevicePose>> pose_relay_;
  std::unique_ptr<dds::Reader<msg::DeviceState>> truth_;
  std::unique_ptr<dds::Reader<msg::MagnetState>> magnet_;
  std::unique_ptr<dds::Reader<msg::MagnetPlannerStatus>> planner_status_;
  std::unique_ptr<dds::Reader<msg::MagnetDriveStatus>> drive_status_;
  mutable std::mutex mutex_;
  bool have_magnet_ = false;
  MagnetRigSample current_;
  bool have_sample_ = false;
  bool recording_ = false;
  std::vector<MagnetRigSample> samples_;
  Vec3 holder_spin_axis_ = Vec3::UnitX();
};

// Angle [deg] between the field rotation axis the magnet makes at the device (ch.4 eq 6 of its spin axis) and w_h.
double fieldAxisErrorDeg(const MagnetRigSample& s, const Vec3& w_h);

}  // namespace rotamag::testing

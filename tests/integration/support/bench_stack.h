#pragma once
// Test support: the simulated Helmholtz bench as real processes on this test's DDS domain — plant simulator,
// coil-current drive and (optionally) field planner — plus a test-side DDS node that sends commands and
// records what the plant reports.
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/healthPubSubTypes.h"
#include "rotamag/util/types.h"
#include "service_process.h"

namespace rotamag::testing {

struct StackOptions {
  std::string name;                      // scratch folder name
  double plant_viscosity_scale = 1.0;    // plant's viscosity relative to the model the planner was calibrated on
  bool start_planner = true;
  bool standby_planner = false;          // a second planner, --standby (hot standby; wall clock only)
  double drive_watchdog_timeout = 0.08;  // [s] the shipped drive.yaml's
  double drive_stream_horizon = -1;      // [s] drive.yaml stream.horizon (0 = plain commands); < 0 = the shipped
  double field_magnitude = 0.008;        // [T] the planner's rotating-field magnitude
  bool start_localization = false;       // plant cameras + rotamag-localization (closed loop)
  double camera_frame_rate = 0;          // [frames/s]; 0 = the shipped rig's (deploy/config/cameras.yaml)
  // The swimmer flown (a device file under deploy/config, e.g. "devices/swimmer_measured.yaml"); empty = the
  // shipped plant's. Plant, planner calibration (calibrate model) and localization geometry all use it, under
  // the ID swimmer1.
  std::string device_file;
  // Issue 8's calibration step before the stack starts: `rotamag calibrate axis-response` on the same plant and
  // drive (no planner, no cameras; ground truth) adds the device's measured axis response to the planner's
  // calibration, from which the planner derives its gains.
  bool measure_axis_response = false;
  // Planner closed-loop gains and axis rate for this stack; 0 = planner.yaml's.
  double planner_kp = 0, planner_ki = 0, planner_max_axis_rate = 0;
  // Simulated clock (lock-step on the plant's model time; docs/decisions.md): the physics does not depend on how
  // busy the machine is. ROTAMAG_TEST_CLOCK=wall runs every stack paced instead.
  bool sim_clock = defaultSimClock();
  static bool defaultSimClock();
  // Multi-host runs (tests/integration/multihost_test.cpp): per service ("plant", "drive", "planner",
  // "localization") a command prefix (e.g. ip netns exec rig) and environment entries over the stack's own; the key
  // "test" applies its environment to this process's node.
  std::map<std::string, std::vector<std::string>> service_prefix;
  std::map<std::string, std::map<std::string, std::string>> service_env;
  // A participant profile of deploy/dds/rotamag_profiles.xml for every process of the stack (this one, the
  // services, the CLI it runs); empty = the shipped default. The lock-step physics stacks that kill nothing use
  // "rotamag.participant.shm_only" (docs/dds.md: faster, the same physics; worse recovery after a kill).
  std::string dds_profile;
};

struct TimedPosition {
  double t;              // [s] sim time (ground truth) or frame time (poses)
  Vec3 p;                // [m]
  int64_t stamp_ns = 0;  // source stamp (ground truth) or frame stamp (poses)
};

class BenchStack {
 public:
  explicit BenchStack(StackOptions options);
  ~BenchStack();

  dds::Node& node() { return *node_; }
  ServiceProcess* plant() { return plant_.get(); }
  ServiceProcess* drive() { return drive_.get(); }
  ServiceProcess* planner() { return planner_.get(); }
  ServiceProcess* standbyPlanner() { return standby_.get(); }
  const std::string& scratch() const { return scratch_; }
  double plannerWeight() const { return weight_; }
  double plannerFreeSinkingSpeed() const { return free_sinking_; }  // d11 W [m/s] of the planner's model
  const std::string& calibrationPath() const { return cal_yaml_; }   // the planner's device calibration

  // Waits (bounded) until ground truth flows and the planner subscribes to velocity commands.
  void waitReady(double timeout_s = 20.0);

  bool simulated() const { return clock_ && clock_->simulated(); }
  // The test's time [s]: model time on the simulated clock, else the steady wall clock.
  double now();
  // Lets `seconds` of the test's time pass (model time, as fast as the stack computes it; or a wall sleep).
  // On the simulated clock the test is a lock-step participant: between advance() calls the model stands still,
  // so commands sent at a model instant act at that instant. Throws if the clock stops for a minute of wall time.
  void advance(double seconds);

  void sendVelocity(const Vec3& v, const std::string& device = "swimmer1");
  // Closed loop: a waypoint path (position, speed) for swimmer1; empty = cancel. PositionGoal.tolerance [m]
  // (0 = the planner's) and hold_last.
  void sendPath(const std::vector<std::pair<Vec3, double>>& waypoints, double tolerance = 0, bool hold_last = true);
  ServiceProcess* localization() { return localization_.get(); }
  // One of "plant", "drive", "planner", "localization" (nullptr if this stack has none).
  ServiceProcess* service(const std::string& name);
  // Starts that service again with its arguments, after a kill (issue 12's fault matrix); its log gets a new
  // file (<name>.restart<N>.log).
  void restart(const std::string& name);
  std::optional<msg::DevicePose> latestPose() const;
  std::optional<msg::PlannerStatus> latestPlanner() const;
  void sendSetpoint(const Vec3& axis, double omega, double magnitude, bool enable = true);

  // Ground-truth positions of swimmer1 recorded from now for `seconds` of the test's time.
  std::vector<TimedPosition> record(double seconds);
  // Ground truth and localized poses of swimmer1 over the same `seconds`.
  std::pair<std::vector<TimedPosition>, std::vector<TimedPosition>> recordWithPoses(double seconds);
  std::optional<msg::DeviceState> latestTruth() const;
  std::optional<msg::CoilState> latestCoils() const;
  std::optional<msg::DriveStatus> latestDrive() const;
  std::optional<msg::CoilCommand> latestCommand() const;
  std::vector<msg::Health> healthOf(const std::string& service) const;
  // The largest value of `counter` that `service` has published on rotamag/health (0 if none).
  uint64_t healthCounter(const std::string& service, const std::string& counter) const;
  // Advances the test's time in 10 ms steps until `service` publishes `counter` >= n, for at most
  // `wall_seconds` of wall time: health is paced by the wall clock (1 Hz), not by model time, so a bound in model
  // time is met before the next health sample on a fast simulated clock. True if it came.
  bool awaitHealthCounter(const std::string& service, const std::string& counter, uint64_t n,
                          double wall_seconds = 10.0);

  std::string logs() const;   // tails of every service log, for failure messages

 private:
  StackOptions opt_;
  std::string scratch_;
  double weight_ = 0;
  double free_sinking_ = 0;
  std::string cal_yaml_, planner_yaml_;
  std::map<std::string, std::string> env_;
  void startPlanner();
  void runAxisResponseCalibration(double timeout_s);  // on this stack: its calibration file gains axis_response
  std::unique_ptr<ServiceProcess> plant_, drive_, planner_, standby_, localization_;
  std::map<std::string, std::vector<std::string>> argv_;  // of each service, for restart()
  // A service's process with its prefix and environment (StackOptions::service_prefix / service_env).
  std::unique_ptr<ServiceProcess> launch(const std::string& name, const std::string& log);
  int restarts_ = 0;
  std::unique_ptr<dds::Writer<msg::PositionGoal>> goal_;
  std::unique_ptr<dds::Reader<msg::DevicePose>> pose_;
  std::unique_ptr<dds::Reader<msg::PlannerStatus>> planner_status_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::ServiceClock> clock_;  // after node_: goes first
  std::unique_ptr<dds::Writer<msg::VelocityCommand>> velocity_;
  std::unique_ptr<dds::Writer<msg::RotatingFieldSetpoint>> setpoint_;
  std::unique_ptr<dds::Reader<msg::DeviceState>> truth_;
  std::unique_ptr<dds::Reader<msg::CoilState>> coils_;
  std::unique_ptr<dds::Reader<msg::CoilCommand>> commands_;
  std::unique_ptr<dds::Reader<msg::DriveStatus>> drive_status_;
  std::unique_ptr<dds::Reader<msg::Health>> health_;
  mutable std::mutex mutex_;
  bool recording_ = false;
  std::vector<TimedPosition> samples_;
  std::vector<TimedPosition> pose_samples_;
  std::vector<msg::Health> health_samples_;
};

// Largest |current| over the three channels, as the amplifiers report it or as the drive commands it [A].
double maxAbsCurrent(const msg::CoilState& c);
double maxAbsCurrent(const msg::CoilCommand& c);
// Largest |current| reported on any channel over `seconds` of the test's time (a rotating field's amplitude
// envelope).
double currentEnvelope(BenchStack& s, double seconds);

// swimmer1's ground-truth position now [m] (throws without one).
Vec3 positionNow(const BenchStack& s);
// Sends a path and waits (bounded, test time) until the planner reports position mode, re-sending as an operator
// would if the planner had no fresh pose yet; throws if it never does.
void sendPathAccepted(BenchStack& s, const std::vector<std::pair<Vec3, double>>& path);
// Hovers in open loop for `hover_s` (the localization settles), then holds the localized position in closed
// loop; returns that position (the goal).
Vec3 holdWhereItIs(BenchStack& s, double hover_s);

// Least-squares velocity of a position record [m/s].
Vec3 fitVelocity(const std::vector<TimedPosition>& samples);
double angleBetweenDeg(const Vec3& a, const Vec3& b);

}  // namespace rotamag::testing

#pragma once
// DDS adapter of the plant simulator: the topics real amplifiers and a real swimmer would have.
//   in : rotamag/coil/command        (stream) applied when model time reaches its stamp (the latest due wins; a streamed
//                                    schedule plays on from there); invalid samples rejected and counted
//        rotamag/magnet/command      (stream) the same, only with a commanded rotating_dipole (plant.yaml)
//   out: rotamag/coil/state          (stream) at publish.state_rate
//        rotamag/device/ground_truth (stream) one sample per device per publish tick and per camera frame instant
//        rotamag/magnet/state        (stream) at publish.magnet_state_rate, only with a commanded rotating_dipole
//        rotamag/camera/*            (CameraPublisher, optional) frames and calibrations
//        rotamag/health              (via Node) counters: commands_applied, commands_rejected, overruns,
//                                    integrator_failures (a CVODE failure: reported as an error, state DEGRADED for
//                                    1 s of model time; the plant resets the integrator and keeps publishing), ...
// Every output of model time t is stamped ModelClock::stampNs(t), so a camera frame and the ground truth of the
// same instant carry the same header.stamp_ns. The model itself (rotamag_plant) knows nothing of DDS.
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rotamag/dds/node.h"
#include "rotamag/dds/sequence_guard.h"
#include "rotamag/msg/coil.h"
#include "rotamag/msg/device.h"
#include "rotamag/msg/magnet.h"
#include "rotamag/plant/model_clock.h"
#include "rotamag/plant/plant_simulator.h"

namespace rotamag::plant {

class CameraPublisher;

struct PlantRunOptions {
  double duration = 0.0;  // model seconds; 0 = until SIGINT/SIGTERM
  bool realtime = true;   // pace model time to the wall clock (CLOCK_MONOTONIC, absolute deadlines)
  // Simulated clock (the node is in lock-step, ROTAMAG_CLOCK=sim): the plant is the clock master and steps only
  // when every participant has answered the tick (docs/decisions.md "Simulated clock"). `realtime` is ignored.
  std::vector<std::string> lockstep_wait;                            // must join before the first step
  std::vector<std::string> lockstep_hold{"coil-drive", "motor-drive"};  // their silence stalls the clock
  double lockstep_drop_after = 2.0;                                  // [s wall] others are dropped
  // Model time per tick (a multiple of the integration step): participants run everything due within it at once
  // (the drive its 1 kHz ticks, stamped at their own instants; the plant applies each command at its stamp).
  double lockstep_quantum = 0.005;                                   // [s]
};

class PlantDdsService {
 public:
  // `cameras` (optional, not owned) is told after every step; frame instants also get a ground-truth sample.
  PlantDdsService(const PlantModel& model, dds::Node& node, CameraPublisher* cameras = nullptr);
  ~PlantDdsService();

  // Runs until the duration has elapsed or shutdown is requested. Returns the process exit code.
  int run(const PlantRunOptions& options);
  int runLockstep(const PlantRunOptions& options);

  // Why a command is rejected ("" = valid): non-finite values, |current| above the channel's peak current,
  // |rate| above ten times what the amplifier could slew into its coil (10 V_supply / L); for a streamed command
  // the same for every schedule sample, a schedule period in (0, 0.1] s, a safe ramp time in (0, 1] s.
  static std::string validateCommand(const PlantModel& model, const msg::CoilCommand& command);
  // Why a magnet command is rejected ("" = valid): non-finite values, an orientation that is not a unit quaternion
  // (| |q| - 1 | > 1e-3), for a streamed command the same for every schedule sample, a schedule period in
  // (0, 0.1] s and a safe speed > 0. Motion limits are the actuator-motor drive's.
  static std::string validateMagnetCommand(const msg::MagnetCommand& command);

 private:
  struct PendingCommand {
    Vec3 current = Vec3::Zero();
    Vec3 rate = Vec3::Zero();
    bool enabled = false;
    std::shared_ptr<const drive::OutputSchedule> schedule;  // streamed command (null: plain)
    double safe_ramp_time = 0;
    int64_t stamp_ns = 0;                                     // header stamp: where the schedule starts
  };
  void applyCommand(const PendingCommand& p);

  struct PendingMagnet {
    Vec3 position = Vec3::Zero();
    Quat orientation = Quat::Identity();
    double spin_angle = 0.0;
    double spin_rate = 0.0;
    bool enabled = false;
    std::shared_ptr<const drive::OutputSchedule> schedule;  // streamed command (null: plain)
    Vec3 safe_position = Vec3::Zero();
    double safe_speed = 0.0;
    int64_t stamp_ns = 0;
  };

  void onCommand(const msg::CoilCommand& command);  // DDS thread
  void onMagnetCommand(const msg::MagnetCommand& command);  // DDS thread
  void rejected(const char* what, uint64_t seq, const std::string& why);  // count, rate-limited report
  void applyMagnet(const PendingMagnet& m);
  void applyQueued(int64_t stamp_ns);  // simulated clock: the latest queued command stamped at or before stamp_ns
  // One integration step to model tick `tick`, then its outputs: a camera frame at frame instants (awaited when
  // await_cameras), coil state and ground truth every publish_every ticks, ground truth with every frame.
  void stepAndPublish(long tick, int publish_every, bool await_cameras);
  int failed(const std::exception& e);  // reports a model failure; the exit code
  void reportIntegratorFailures();      // after a step: CVODE failures the simulator recovered from
  void publish();       // coil state and ground truth
  void publishTruth();  // ground truth only
  void publishMagnet();  // magnet state (with a commanded magnet)

  const PlantModel& model_;
  dds::Node& node_;
  PlantSimulator sim_;
  CameraPublisher* cameras_;
  ModelClock clock_;
  std::unique_ptr<dds::Writer<msg::CoilState>> state_writer_;
  std::unique_ptr<dds::Writer<msg::DeviceState>> truth_writer_;
  dds::SequenceGuard command_seq_{node_, dds::topic::kCoilCommand};  // duplicates and replays: stale_seq:<topic>
  std::unique_ptr<dds::Reader<msg::CoilCommand>> command_reader_;
  std::unique_ptr<dds::Writer<msg::MagnetState>> magnet_writer_;
  dds::SequenceGuard magnet_seq_{node_, dds::topic::kMagnetCommand};
  std::unique_ptr<dds::Reader<msg::MagnetCommand>> magnet_reader_;
  msg::CoilState state_msg_;
  msg::DeviceState truth_msg_;
  msg::MagnetState magnet_msg_;
  int magnet_publish_every_ = 1;  // steps per magnet-state sample
  uint32_t magnet_flags_ = 0;     // OR since the last magnet-state sample (integration thread)

  std::mutex mutex_;                       // guards the queues and the error rate limiter
  std::vector<std::pair<int64_t, PendingCommand>> queued_;     // (stamp, command) in arrival order
  std::vector<std::pair<int64_t, PendingMagnet>> queued_magnet_;
  bool magnet_rejected_ = false;                               // since the last magnet-state sample
  int64_t last_error_report_ns_ = 0;
  long integrator_failures_seen_ = 0;
  double degraded_until_ = -1.0;  // model time the DEGRADED state of an integrator failure lasts to [s]
  uint64_t suppressed_errors_ = 0;
};

}  // namespace rotamag::plant

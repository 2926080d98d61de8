#include "rotamag/dds/topic_timing.h"

#include "rotamag/dds/node.h"

namespace rotamag::dds {

using std::chrono::milliseconds;

TopicTiming topicTiming(const std::string& topic) {
  // Setpoints: the planner writes them at rate_hz 50 while it steers (planner.yaml): 2 x 20 ms, not 3. A missed
  // deadline is also what hands exclusive ownership to a standby planner (rotamag/dds/topic_ownership.h): with
  // its next sample at most 20 ms later the drive has the standby's setpoint 40-60 ms after the primary's last,
  // inside the drive's 80 ms watchdog (deploy/config/drive.yaml).
  if (topic == topic::kFieldSetpoint || topic == topic::kMagnetSetpoint) return {milliseconds(40), {}};
  // Poses: one per camera frame set at 30 frames/s (cameras.yaml, cameras_magnet.yaml): 3 x 33 ms.
  if (topic == topic::kDevicePose) return {milliseconds(100), {}};
  // Drive status: 50 Hz from each drive's loop (drive.yaml, motor_drive.yaml status_rate_hz): 3 x 20 ms.
  if (topic == topic::kDriveStatus || topic == topic::kMagnetDriveStatus) return {{}, milliseconds(60)};
  return {};
}

}  // namespace rotamag::dds

#include "rotamag/dds/topic_timing.h"

#include "rotamag/dds/node.h"

namespace rotamag::dds {

using std::chrono::milliseconds;

TopicTiming topicTiming(const std::string& topic) {
  // Setpoints: the planner writes them at rate_hz 50 while it steers (planner.yaml): 3 x 20 ms.
  if (topic == topic::kFieldSetpoint || topic == topic::kMagnetSetpoint) return {milliseconds(60), {}};
  // Poses: one per camera frame set at 30 frames/s (cameras.yaml, cameras_magnet.yaml): 3 x 33 ms.
  if (topic == topic::kDevicePose) return {milliseconds(100), {}};
  // Drive status: 50 Hz from each drive's loop (drive.yaml, motor_drive.yaml status_rate_hz): 3 x 20 ms.
  if (topic == topic::kDriveStatus || topic == topic::kMagnetDriveStatus) return {{}, milliseconds(60)};
  return {};
}

}  // namespace rotamag::dds

#pragma once
// Camera types <-> the DDS contract (idl/camera.idl): for the plant simulator (rendering and publishing camera
// frames and calibrations) and for rotamag-localization (reading calibrations). Pose messages and the frame
// view for the localizer are the localization's (services/localization/adapter, localizer_messages.h).
#include <cstdint>
#include <vector>

#include "rotamag/camera/camera_model.h"
#include "rotamag/camera/silhouette_renderer.h"
#include "rotamag/msg/camera.h"

namespace rotamag::dds {

// CameraModel -> rotamag/camera/calibration (header.frame_id = "world").
msg::CameraCalibration toCalibrationMsg(const camera::CameraModel& camera);
// rotamag/camera/calibration -> CameraModel; throws ConfigError if the calibration is unusable.
camera::CameraModel fromCalibrationMsg(const msg::CameraCalibration& m);

// Sets camera_id, width, height, encoding "mono8", header.frame_id and sizes data() to width * height. Call once
// per message object; then renderFrame() reuses the buffer every frame.
void prepareFrameMsg(const camera::CameraModel& camera, msg::CameraFrame& frame);
// Renders `devices` straight into frame.data() (no copy) and stamps it: header.stamp_ns = exposure mid-time,
// exposure_time [s]. header.seq is set by the Writer.
void renderFrame(camera::SilhouetteRenderer& renderer, const std::vector<camera::DevicePlacement>& devices,
                 int64_t stamp_ns, double exposure_time, msg::CameraFrame& frame);

}  // namespace rotamag::dds

#pragma once
// Vision types <-> the DDS contract (idl/camera.idl, idl/device.idl), for the plant simulator (rendering and
// publishing camera frames and calibrations) and for rotamag-localization (reading them, publishing poses).
#include <cstdint>
#include <vector>

#include "rotamag/msg/camera.h"
#include "rotamag/msg/device.h"
#include "rotamag/vision/camera_model.h"
#include "rotamag/vision/frame_check.h"
#include "rotamag/vision/localizer.h"
#include "rotamag/vision/silhouette_renderer.h"

namespace rotamag::vision {

// CameraModel -> rotamag/camera/calibration (header.frame_id = "world").
msg::CameraCalibration toCalibrationMsg(const CameraModel& camera);
// rotamag/camera/calibration -> CameraModel; throws ConfigError if the calibration is unusable.
CameraModel fromCalibrationMsg(const msg::CameraCalibration& m);

// Sets camera_id, width, height, encoding "mono8", header.frame_id and sizes data() to width * height. Call once
// per message object; then renderFrame() reuses the buffer every frame.
void prepareFrameMsg(const CameraModel& camera, msg::CameraFrame& frame);
// Renders `devices` straight into frame.data() (no copy) and stamps it: header.stamp_ns = exposure mid-time,
// exposure_time [s]. header.seq is set by the Writer.
void renderFrame(SilhouetteRenderer& renderer, const std::vector<DevicePlacement>& devices, int64_t stamp_ns,
                 double exposure_time, msg::CameraFrame& frame);

// A view of a received frame for FrameGrouper / Localizer (nothing copied).
FrameInput frameInput(const msg::CameraFrame& frame);

// PoseEstimate -> rotamag/device/pose. header.stamp_ns is left for the Writer (publication time).
void toPoseMsg(const PoseEstimate& pose, double processing_latency, msg::DevicePose& out);

}  // namespace rotamag::vision

#pragma once
// The localizer's side of the DDS contract (idl/camera.idl, idl/device.idl): a received frame as the localizer's
// input, its poses as messages. Camera calibrations and frames: rotamag/dds/camera_messages.h (common/camera_dds).
#include "rotamag/msg/camera.h"
#include "rotamag/msg/device.h"
#include "rotamag/vision/frame_check.h"
#include "rotamag/vision/localizer.h"

namespace rotamag::vision {

// A view of a received frame for FrameGrouper / Localizer (nothing copied).
FrameInput frameInput(const msg::CameraFrame& frame);

// PoseEstimate -> rotamag/device/pose. header.stamp_ns is left for the Writer (publication time).
void toPoseMsg(const PoseEstimate& pose, double processing_latency, msg::DevicePose& out);

}  // namespace rotamag::vision

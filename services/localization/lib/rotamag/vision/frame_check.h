#pragma once
// Validation of an incoming frame against its camera's calibration, before any pixel is read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rotamag/camera/camera_model.h"

namespace rotamag::vision {

enum class FrameStatus {
  kOk = 0,
  kMissing,       // no frame of this camera in the set
  kBadEncoding,   // encoding is not "mono8"
  kBadSize,       // width x height differs from the calibration
  kCorrupt,       // data size != width * height (truncated or padded)
};

// A view of one frame: from a DDS CameraFrame, a cv::VideoCapture, or a test. Nothing is copied.
struct FrameInput {
  const uint8_t* data = nullptr;
  size_t size = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  const char* encoding = "mono8";
  bool present = false;
};

FrameStatus checkFrame(const camera::CameraModel& camera, const FrameInput& frame);
const char* toString(FrameStatus s);
// A one-line description for health reports: "camera1: wrong size 320x240 (calibrated 640x480)".
std::string describe(const camera::CameraModel& camera, const FrameInput& frame, FrameStatus s);

}  // namespace rotamag::vision

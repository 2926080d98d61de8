#include "rotamag/vision/frame_check.h"

#include <cstring>

namespace rotamag::vision {

FrameStatus checkFrame(const camera::CameraModel& camera, const FrameInput& f) {
  if (!f.present) return FrameStatus::kMissing;
  if (!f.encoding || std::strcmp(f.encoding, "mono8") != 0) return FrameStatus::kBadEncoding;
  if (f.width != static_cast<uint32_t>(camera.width) || f.height != static_cast<uint32_t>(camera.height))
    return FrameStatus::kBadSize;
  if (!f.data || f.size != static_cast<size_t>(f.width) * f.height) return FrameStatus::kCorrupt;
  return FrameStatus::kOk;
}

const char* toString(FrameStatus s) {
  switch (s) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kMissing: return "missing";
    case FrameStatus::kBadEncoding: return "unknown encoding";
    case FrameStatus::kBadSize: return "wrong size";
    case FrameStatus::kCorrupt: return "corrupt data";
  }
  return "?";
}

std::string describe(const camera::CameraModel& camera, const FrameInput& f, FrameStatus s) {
  std::string out = camera.camera_id + ": " + toString(s);
  switch (s) {
    case FrameStatus::kBadEncoding:
      out += std::string(" '") + (f.encoding ? f.encoding : "") + "' (expected mono8)";
      break;
    case FrameStatus::kBadSize:
      out += " " + std::to_string(f.width) + "x" + std::to_string(f.height) + " (calibrated " +
             std::to_string(camera.width) + "x" + std::to_string(camera.height) + ")";
      break;
    case FrameStatus::kCorrupt:
      out += ": " + std::to_string(f.size) + " bytes for " + std::to_string(f.width) + "x" + std::to_string(f.height);
      break;
    default:
      break;
  }
  return out;
}

}  // namespace rotamag::vision

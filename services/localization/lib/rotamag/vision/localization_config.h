#pragma once
// deploy/config/localization.yaml: where frames come from (DDS or cv::VideoCapture), the camera rig file, the
// devices to localize (with their geometry), and the pipeline's thresholds. Validated on load.
#include <string>
#include <vector>

#include "rotamag/camera/camera_rig.h"
#include "rotamag/vision/localizer.h"

namespace rotamag::vision {

enum class FrameSource { kDds, kVideo };

struct VideoInput {
  std::string path;        // file path (or URL), used when device < 0
  int device = -1;         // V4L2 device index
};

struct LocalizationConfig {
  FrameSource source = FrameSource::kDds;
  std::string cameras_file;          // resolved path of the rig file
  camera::CameraRig rig;
  bool use_calibration_topic = true; // calibrations on rotamag/camera/calibration replace the file's
  std::vector<DeviceConfig> devices;
  LocalizerSettings settings;
  double group_timeout = 0.1;        // [s] an incomplete frame set is processed (>= 2 cameras) or dropped after this
  std::vector<VideoInput> video;     // one per rig camera, in rig order
  double video_frame_rate = 0;       // [frames/s] for files; 0 = the file's own rate
  bool video_realtime = true;        // pace files at their frame rate
};

LocalizationConfig loadLocalizationConfig(const std::string& path);

}  // namespace rotamag::vision

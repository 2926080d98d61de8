#include "rotamag/vision/video_source.h"

#include "rotamag/clock/clock.h"

#include <chrono>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace rotamag::vision {

VideoSource::VideoSource(const std::vector<VideoInput>& inputs, double frame_rate, int64_t start_ns)
    : start_ns_(start_ns) {
  if (inputs.empty()) throw std::runtime_error("video source: no inputs");
  double file_rate = 0;
  for (const auto& in : inputs) {
    cv::VideoCapture cap;
    const bool ok = in.device >= 0 ? cap.open(in.device, cv::CAP_V4L2) : cap.open(in.path);
    if (!ok || !cap.isOpened())
      throw std::runtime_error("video source: cannot open " +
                               (in.device >= 0 ? "device " + std::to_string(in.device) : "'" + in.path + "'"));
    if (in.device < 0 && file_rate <= 0) file_rate = cap.get(cv::CAP_PROP_FPS);
    captures_.push_back(std::move(cap));
    is_device_.push_back(in.device >= 0);
  }
  frame_rate_ = frame_rate > 0 ? frame_rate : (file_rate > 0 ? file_rate : 30.0);
  raw_.resize(captures_.size());
}

bool VideoSource::read(std::vector<cv::Mat>& frames, int64_t& stamp_ns) {
  frames.resize(captures_.size());
  bool any_device = false;
  for (size_t i = 0; i < captures_.size(); ++i) {
    if (!captures_[i].read(raw_[i]) || raw_[i].empty()) return false;
    if (raw_[i].channels() == 3) cv::cvtColor(raw_[i], frames[i], cv::COLOR_BGR2GRAY);
    else if (raw_[i].channels() == 4) cv::cvtColor(raw_[i], frames[i], cv::COLOR_BGRA2GRAY);
    else raw_[i].copyTo(frames[i]);
    any_device = any_device || is_device_[i];
  }
  if (any_device) {
    stamp_ns = rotamag::wallNs();  // a live camera: the frame exists now, on the wall clock
  } else {
    stamp_ns = start_ns_ + static_cast<int64_t>(static_cast<double>(index_) * 1e9 / frame_rate_);
  }
  ++index_;
  return true;
}

}  // namespace rotamag::vision

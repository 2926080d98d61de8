#include "rotamag/vision/localizer_messages.h"

namespace rotamag::vision {

FrameInput frameInput(const msg::CameraFrame& frame) {
  FrameInput f;
  f.present = true;
  f.width = frame.width();
  f.height = frame.height();
  f.encoding = frame.encoding().c_str();
  f.data = frame.data().empty() ? nullptr : frame.data().data();
  f.size = frame.data().size();
  return f;
}

void toPoseMsg(const PoseEstimate& p, double latency, msg::DevicePose& m) {
  m.header().frame_id("world");
  m.frame_stamp_ns(p.frame_stamp_ns);
  m.processing_latency(latency);
  m.device_id(p.device_id);
  m.track_id(p.track_id);
  m.position().x(p.position.x());
  m.position().y(p.position.y());
  m.position().z(p.position.z());
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      m.position_covariance()[3 * i + j] = p.covariance(i, j);
      m.axis_covariance()[3 * i + j] = p.axis_covariance(i, j);
    }
  m.axis().x(p.axis_valid ? p.axis.x() : 0.0);
  m.axis().y(p.axis_valid ? p.axis.y() : 0.0);
  m.axis().z(p.axis_valid ? p.axis.z() : 0.0);
  m.axis_valid(p.axis_valid);
  m.confidence(p.confidence);
}

}  // namespace rotamag::vision

#include "rotamag/vision/camera_messages.h"

#include "rotamag/config/coil_config.h"

namespace rotamag::vision {

msg::CameraCalibration toCalibrationMsg(const CameraModel& c) {
  msg::CameraCalibration m;
  m.header().frame_id("world");
  m.camera_id(c.camera_id);
  m.width(static_cast<uint32_t>(c.width));
  m.height(static_cast<uint32_t>(c.height));
  for (int i = 0; i < 9; ++i) {
    m.camera_matrix()[i] = c.K.val[i];
    m.rotation()[i] = c.R.val[i];
  }
  for (int i = 0; i < 5; ++i) m.distortion()[i] = c.distortion[i];
  for (int i = 0; i < 3; ++i) m.translation()[i] = c.t[i];
  return m;
}

CameraModel fromCalibrationMsg(const msg::CameraCalibration& m) {
  CameraModel c;
  c.camera_id = m.camera_id().to_string();
  c.width = static_cast<int>(m.width());
  c.height = static_cast<int>(m.height());
  for (int i = 0; i < 9; ++i) {
    c.K.val[i] = m.camera_matrix()[i];
    c.R.val[i] = m.rotation()[i];
  }
  for (int i = 0; i < 5; ++i) c.distortion[i] = m.distortion()[i];
  for (int i = 0; i < 3; ++i) c.t[i] = m.translation()[i];
  c.validate();
  return c;
}

void prepareFrameMsg(const CameraModel& camera, msg::CameraFrame& frame) {
  frame.header().frame_id(camera.camera_id);
  frame.camera_id(camera.camera_id);
  frame.width(static_cast<uint32_t>(camera.width));
  frame.height(static_cast<uint32_t>(camera.height));
  frame.encoding("mono8");
  frame.data().resize(static_cast<size_t>(camera.width) * camera.height);
}

void renderFrame(SilhouetteRenderer& renderer, const std::vector<DevicePlacement>& devices, int64_t stamp_ns,
                 double exposure_time, msg::CameraFrame& frame) {
  const CameraModel& cam = renderer.camera();
  if (frame.width() != static_cast<uint32_t>(cam.width) || frame.height() != static_cast<uint32_t>(cam.height) ||
      frame.data().size() != static_cast<size_t>(cam.width) * cam.height)
    prepareFrameMsg(cam, frame);
  renderer.render(devices, frame.data().data());
  frame.header().stamp_ns(stamp_ns);
  frame.exposure_time(exposure_time);
}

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

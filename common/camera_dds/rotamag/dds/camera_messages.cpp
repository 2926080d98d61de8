#include "rotamag/dds/camera_messages.h"

#include "rotamag/config/coil_config.h"

namespace rotamag::dds {

msg::CameraCalibration toCalibrationMsg(const camera::CameraModel& c) {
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

camera::CameraModel fromCalibrationMsg(const msg::CameraCalibration& m) {
  camera::CameraModel c;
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

void prepareFrameMsg(const camera::CameraModel& camera, msg::CameraFrame& frame) {
  frame.header().frame_id(camera.camera_id);
  frame.camera_id(camera.camera_id);
  frame.width(static_cast<uint32_t>(camera.width));
  frame.height(static_cast<uint32_t>(camera.height));
  frame.encoding("mono8");
  frame.data().resize(static_cast<size_t>(camera.width) * camera.height);
}

void renderFrame(camera::SilhouetteRenderer& renderer, const std::vector<camera::DevicePlacement>& devices,
                 int64_t stamp_ns, double exposure_time, msg::CameraFrame& frame) {
  const camera::CameraModel& cam = renderer.camera();
  if (frame.width() != static_cast<uint32_t>(cam.width) || frame.height() != static_cast<uint32_t>(cam.height) ||
      frame.data().size() != static_cast<size_t>(cam.width) * cam.height)
    prepareFrameMsg(cam, frame);
  renderer.render(devices, frame.data().data());
  frame.header().stamp_ns(stamp_ns);
  frame.exposure_time(exposure_time);
}

}  // namespace rotamag::dds

#pragma once
// The plant's simulated cameras on DDS, rendered off the integration loop.
//   out: rotamag/camera/frame        (frame) one CameraFrame per camera per frame instant, mono8
//        rotamag/camera/calibration  (state, transient-local) each camera's CameraCalibration, once at start
//        rotamag/health              (via Node) counters frames_published, dropped_frames
// The integration loop calls onStep() after every step. At each frame instant of the FrameSchedule it copies the
// device poses into a FrameSlot and returns; a camera thread renders every camera (SilhouetteRenderer, into the
// frame sample's own buffer) and publishes. A frame due while that thread is still busy is dropped and counted
// (once per camera), so rendering can never stall integration. The camera thread runs at a lower priority
// (nice +10) than the integration loop.
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "plant_cameras.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/camera.h"
#include "rotamag/plant/frame_schedule.h"
#include "rotamag/plant/frame_slot.h"
#include "rotamag/plant/plant_simulator.h"
#include "rotamag/camera/silhouette_renderer.h"

namespace rotamag::plant {

class CameraPublisher {
 public:
  // `step` is the plant's integration step [s] (the schedule's tick). Creates the writers, publishes every
  // calibration and starts the camera thread. cameras.enabled() must hold (std::invalid_argument otherwise).
  CameraPublisher(const PlantCameras& cameras, double step, dds::Node& node);
  ~CameraPublisher();  // stops and joins the camera thread
  CameraPublisher(const CameraPublisher&) = delete;
  CameraPublisher& operator=(const CameraPublisher&) = delete;

  // Integration thread, after step `tick` (ticks since the run started; tick 0 = the initial state) with the
  // state's stamp (ModelClock). True at a frame instant, whether the frame was handed over or dropped.
  // Allocation-free, never waits for rendering.
  bool onStep(long tick, const PlantSimulator& sim, int64_t stamp_ns);

  // Blocks until the camera thread has rendered and written the frame handed over last (simulated clock: every
  // frame of an instant is out before the plant's tick for it; nothing is dropped).
  void waitIdle() const;

  int cameraCount() const { return static_cast<int>(cameras_.size()); }
  double frameRate() const { return schedule_.frameRate(); }
  uint64_t framesPublished() const { return published_.load(); }  // camera images written
  uint64_t framesDropped() const { return dropped_.load(); }      // camera images not rendered (thread busy)

 private:
  struct Camera {
    Camera(const camera::RigCamera& rc, const camera::RenderSettings& settings,
           const camera::DeviceGeometry& default_geometry);
    camera::SilhouetteRenderer renderer;
    double exposure_time;    // [s]
    msg::CameraFrame frame;  // data sized once to width * height; rendered into in place
    std::unique_ptr<dds::Writer<msg::CameraFrame>> frame_writer;
    msg::CameraCalibration calibration;
    std::unique_ptr<dds::Writer<msg::CameraCalibration>> calibration_writer;
  };

  void cameraLoop();  // camera thread

  dds::Node& node_;
  const std::vector<camera::DeviceGeometry> geometry_;  // the placements point into this; never resized
  FrameSchedule schedule_;
  FrameSlot slot_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  // Camera thread only.
  PoseSnapshot snapshot_;
  std::vector<camera::DevicePlacement> placements_;
  uint64_t frame_sets_ = 0;     // read after join
  double busy_ms_total_ = 0.0;  // render + publish time of every frame set [ms]
  double busy_ms_max_ = 0.0;
  std::atomic<uint64_t> published_{0};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<bool> camera_failed_{false};
  uint64_t reported_ = 0;  // published_ already counted on the Node (integration thread)
  std::thread thread_;
};

}  // namespace rotamag::plant

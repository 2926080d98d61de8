#include "camera_publisher.h"

#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

#include "rotamag/dds/camera_messages.h"
#include "rotamag/msg/cameraPubSubTypes.h"

namespace rotamag::plant {
namespace {
constexpr int kCameraThreadNice = 10;
}  // namespace

CameraPublisher::Camera::Camera(const camera::RigCamera& rc, const camera::RenderSettings& settings,
                                const camera::DeviceGeometry& default_geometry)
    : renderer(rc.model, settings, default_geometry, rc.exposure_time),
      exposure_time(rc.exposure_time),
      calibration(dds::toCalibrationMsg(rc.model)) {
  dds::prepareFrameMsg(rc.model, frame);  // id, size, "mono8"; data sized once to width * height
}

CameraPublisher::CameraPublisher(const PlantCameras& cams, double step, dds::Node& node)
    : node_(node),
      geometry_(cams.geometry),
      schedule_(cams.rig.frame_rate, step),
      slot_(static_cast<int>(cams.geometry.size())) {
  if (!cams.enabled()) throw std::invalid_argument("CameraPublisher: the camera rig has no cameras");
  if (geometry_.empty()) throw std::invalid_argument("CameraPublisher: no device geometry");
  for (const camera::RigCamera& rc : cams.rig.cameras) {
    auto cam = std::make_unique<Camera>(rc, cams.rig.render, geometry_.front());
    cam->frame_writer = node_.makeWriter<msg::CameraFramePubSubType>(dds::topic::kCameraFrame, "frame");
    // One calibration writer per camera: each keeps its own keep-last-1 transient-local history, so a late
    // joiner receives every camera's calibration (CameraCalibration is not keyed).
    cam->calibration_writer =
        node_.makeWriter<msg::CameraCalibrationPubSubType>(dds::topic::kCameraCalibration, "state");
    cameras_.push_back(std::move(cam));
  }
  placements_.resize(geometry_.size());
  for (std::size_t k = 0; k < geometry_.size(); ++k) placements_[k].geometry = &geometry_[k];
  snapshot_.devices.resize(geometry_.size());

  for (auto& cam : cameras_) {
    cam->calibration.header().stamp_ns(0);  // stamped by the writer
    cam->calibration_writer->write(cam->calibration);
  }
  node_.count("frames_published", 0);  // both counters on the health topic from the start
  node_.count("dropped_frames", 0);
  spdlog::info("plant: {} camera(s) from {} at {} frames/s (frame every {:.3f} ms of model time, on the {} ms step "
               "grid), rendered on their own thread", cameras_.size(), cams.rig_file.empty() ? "rig" : cams.rig_file,
               schedule_.frameRate(), 1e3 / schedule_.frameRate(), step * 1e3);
  thread_ = std::thread([this] { cameraLoop(); });
  pthread_setname_np(thread_.native_handle(), "plant-cameras");
}

CameraPublisher::~CameraPublisher() {
  slot_.close();
  if (thread_.joinable()) thread_.join();
  if (frame_sets_ > 0)
    spdlog::info("plant: cameras rendered and published {} frame sets, {:.2f} ms each on average ({:.2f} ms at most) "
                 "for {} camera(s); {} camera images dropped", frame_sets_, busy_ms_total_ / frame_sets_, busy_ms_max_,
                 cameras_.size(), dropped_.load());
}

bool CameraPublisher::onStep(long tick, const PlantSimulator& sim, int64_t stamp_ns) {
  if (!schedule_.due(tick)) return false;
  const uint64_t published = published_.load();
  if (published != reported_) {
    node_.count("frames_published", published - reported_);
    reported_ = published;
  }
  if (!slot_.offer(sim, schedule_.frame(), stamp_ns)) {
    const uint64_t n = cameras_.size();
    dropped_.fetch_add(n);
    node_.count("dropped_frames", n);
  }
  return true;
}

void CameraPublisher::waitIdle() const {
  while (slot_.busy() && !camera_failed_.load()) std::this_thread::sleep_for(std::chrono::microseconds(100));
}

void CameraPublisher::cameraLoop() {
  // Below the integration loop's priority: when both want a core, the 1 ms step goes first and a late frame is
  // dropped instead (raising a thread's nice value needs no privilege; failure only costs that preference).
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kCameraThreadNice) != 0)
    spdlog::warn("plant: could not lower the camera thread's priority; it competes with integration");
  try {
    while (slot_.take(snapshot_)) {
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t k = 0; k < placements_.size(); ++k) {
        placements_[k].position = snapshot_.devices[k].position;
        placements_[k].orientation = snapshot_.devices[k].orientation;
      }
      for (auto& cam : cameras_) {
        // Into the sample's own buffer, stamped with the exposure instant on the plant's clock.
        dds::renderFrame(cam->renderer, placements_, snapshot_.stamp_ns, cam->exposure_time, cam->frame);
        // Counted on the Node by the integration thread (onStep): this thread takes no lock the loop needs.
        if (cam->frame_writer->write(cam->frame)) published_.fetch_add(1);
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      busy_ms_total_ += ms;
      busy_ms_max_ = std::max(busy_ms_max_, ms);
      ++frame_sets_;
      slot_.finish();
    }
  } catch (const std::exception& e) {
    // The slot stays busy: every later frame is dropped and counted; integration goes on.
    camera_failed_.store(true);
    node_.setState(dds::HealthState::kDegraded);
    node_.reportError(std::string("plant cameras stopped: ") + e.what());
  }
}

}  // namespace rotamag::plant

// rotamag-localization: camera frames -> device poses (O_h, axis, covariance, track ID) on rotamag/device/pose.
// Frames come from rotamag/camera/frame (grouped by exposure stamp) or from cv::VideoCapture (files, V4L2);
// the pipeline is rotamag::vision::Localizer (services/localization/lib, tested without DDS). docs/vision.md.
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "rotamag/config/coil_config.h"
#include "rotamag/dds/camera_messages.h"
#include "rotamag/dds/node.h"
#include "rotamag/dds/sim_clock.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/vision/frame_grouper.h"
#include "rotamag/vision/localization_config.h"
#include "rotamag/vision/localizer_messages.h"
#include "rotamag/vision/video_source.h"

using namespace rotamag;
using namespace rotamag::vision;
namespace msg = rotamag::msg;

namespace {

// At most one health error report per second; the rest are counted.
class ErrorReporter {
 public:
  explicit ErrorReporter(rotamag::dds::Node& node) : node_(node) {}
  void report(const std::string& what) {
    const int64_t now = rotamag::processClock().nowNs();
    std::lock_guard<std::mutex> lock(mutex_);
    if (now - last_ < 1'000'000'000) {
      node_.count("errors_suppressed");
      return;
    }
    last_ = now;
    node_.reportError(what);
  }

 private:
  rotamag::dds::Node& node_;
  std::mutex mutex_;
  int64_t last_ = INT64_MIN / 2;
};

// Health counters follow the localizer's own.
void publishCounters(rotamag::dds::Node& node, const LocalizerCounters& now, LocalizerCounters& last) {
  auto delta = [&](const char* name, uint64_t a, uint64_t b) {
    if (a > b) node.count(name, a - b);
  };
  delta("frames", now.frames, last.frames);
  delta("frame_sets", now.frame_sets, last.frame_sets);
  delta("bad_frames_size", now.bad_frames_size, last.bad_frames_size);
  delta("bad_frames_encoding", now.bad_frames_encoding, last.bad_frames_encoding);
  delta("bad_frames_corrupt", now.bad_frames_corrupt, last.bad_frames_corrupt);
  delta("missing_frames", now.missing_frames, last.missing_frames);
  delta("poses", now.poses, last.poses);
  delta("merged_measurements", now.merged_measurements, last.merged_measurements);
  delta("coasted_poses", now.coasted, last.coasted);
  delta("border_blobs", now.border_blobs, last.border_blobs);
  delta("partial_views", now.partial_views, last.partial_views);
  delta("rejected_poses_workspace", now.rejected_workspace, last.rejected_workspace);
  delta("rejected_poses_jump", now.rejected_jump, last.rejected_jump);
  last = now;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rotamag localization: camera frames -> device poses (OpenCV stereo + Kalman tracking)"};
  std::string config_path = configPath("localization.yaml");
  std::string source_override;
  app.add_option("--config", config_path, "localization YAML file");
  app.add_option("--source", source_override, "override the config's source: dds | video")
      ->check(CLI::IsMember({"dds", "video"}));
  CLI11_PARSE(app, argc, argv);

  LocalizationConfig cfg;
  try {
    cfg = loadLocalizationConfig(config_path);
    if (source_override == "dds") cfg.source = FrameSource::kDds;
    if (source_override == "video") {
      cfg.source = FrameSource::kVideo;
      if (cfg.video.size() != cfg.rig.cameras.size()) throw ConfigError("video.inputs needs one input per camera");
    }
  } catch (const std::exception& e) {
    spdlog::error("localization: {}", e.what());
    return 2;
  }

  rotamag::dds::shutdown::install();
  try {
    rotamag::dds::Node node("localization");
    rotamag::dds::ServiceClock clock(node);  // model time when ROTAMAG_CLOCK=sim, else the wall
    rotamag::Clock& clk = clock.get();
    ErrorReporter errors(node);
    auto pose_writer = node.makeWriter<msg::DevicePosePubSubType>(rotamag::dds::topic::kDevicePose, "stream");

    std::vector<camera::CameraModel> cameras = cfg.rig.models();
    std::mutex calib_mutex;
    std::optional<std::vector<camera::CameraModel>> new_cameras;  // from the calibration topic, applied by the worker
    auto make_localizer = [&](const std::vector<camera::CameraModel>& cams) {
      auto loc = std::make_unique<Localizer>(cams, cfg.devices, cfg.settings, cfg.rig.render);
      for (const auto& c : cams)
        spdlog::info("localization: camera {} {}x{} fx {:.1f} at ({:.4f}, {:.4f}, {:.4f}) m", c.camera_id, c.width,
                     c.height, c.fx(), c.centre().x(), c.centre().y(), c.centre().z());
      return loc;
    };
    std::unique_ptr<Localizer> localizer = make_localizer(cameras);
    const PoseGateSettings& gates = cfg.settings.gates;
    spdlog::info("localization: poses gated to x [{:.4f}, {:.4f}] y [{:.4f}, {:.4f}] z [{:.4f}, {:.4f}] m, "
                 "jumps above {:.2f} mm/s + {:.3f} mm", gates.workspace_min.x(), gates.workspace_max.x(),
                 gates.workspace_min.y(), gates.workspace_max.y(), gates.workspace_min.z(), gates.workspace_max.z(),
                 gates.max_speed * 1e3, gates.jump_margin * 1e3);
    LocalizerCounters last_counters;

    auto publish = [&](const std::vector<PoseEstimate>& poses, int64_t arrival_ns) {
      const double latency = (rotamag::dds::nowNs() - arrival_ns) * 1e-9;
      for (const auto& p : poses) {
        msg::DevicePose m;
        toPoseMsg(p, latency, m);
        pose_writer->write(m);
      }
      for (const auto& issue : localizer->issues()) errors.report(issue);
      publishCounters(node, localizer->counters(), last_counters);
    };

    node.setState(rotamag::dds::HealthState::kOk);
    if (cfg.source == FrameSource::kVideo) {
      VideoSource video(cfg.video, cfg.video_frame_rate, rotamag::dds::nowNs());
      spdlog::info("localization: {} video inputs at {:.1f} frames/s", video.size(), video.frameRate());
      std::vector<cv::Mat> frames;
      int64_t stamp = 0;
      const int64_t period = static_cast<int64_t>(1e9 / video.frameRate());
      clock.join();
      int64_t next = clk.nowNs();
      while (!rotamag::dds::shutdown::requested() && video.read(frames, stamp)) {
        const int64_t arrival = rotamag::dds::nowNs();
        publish(localizer->process(stamp, frames), arrival);
        if (cfg.video_realtime) {
          next += period;
          while (!clk.sleepUntil(next) && !rotamag::dds::shutdown::requested()) {
          }
        }
      }
      spdlog::info("localization: video ended after {} frame sets", localizer->counters().frame_sets);
    } else {
      FrameGrouper grouper(static_cast<int>(cameras.size()), static_cast<int64_t>(cfg.group_timeout * 1e9));
      std::map<std::string, uint64_t> last_seq;
      std::mutex seq_mutex;
      std::vector<std::string> ids;
      for (const auto& c : cameras) ids.push_back(c.camera_id);
      auto frame_reader = node.makeReader<msg::CameraFramePubSubType>(
          rotamag::dds::topic::kCameraFrame, "frame", [&](const msg::CameraFrame& f, const auto&) {
            const int64_t arrival = rotamag::dds::nowNs();
            const std::string id = f.camera_id().to_string();
            int idx = -1;
            for (size_t i = 0; i < ids.size(); ++i)
              if (ids[i] == id) idx = static_cast<int>(i);
            if (idx < 0) {
              node.count("unknown_camera_frames");
              errors.report("frame from unknown camera '" + id + "'");
              return;
            }
            {
              std::lock_guard<std::mutex> lock(seq_mutex);
              uint64_t& last = last_seq[id];
              const uint64_t seq = f.header().seq();
              if (last != 0 && seq > last + 1) node.count("dropped_frames", seq - last - 1);
              last = seq;
            }
            if (!grouper.add(idx, f.header().stamp_ns(), f.width(), f.height(), f.encoding().to_string(),
                             f.data().data(), f.data().size(), arrival))
              node.count("late_frames");
            clk.wake();  // the processing loop looks for a complete set
          });
      std::unique_ptr<rotamag::dds::Reader<msg::CameraCalibration>> calib_reader;
      if (cfg.use_calibration_topic) {
        calib_reader = node.makeReader<msg::CameraCalibrationPubSubType>(
            rotamag::dds::topic::kCameraCalibration, "state", [&](const msg::CameraCalibration& m, const auto&) {
              try {
                const camera::CameraModel cam = rotamag::dds::fromCalibrationMsg(m);
                std::lock_guard<std::mutex> lock(calib_mutex);
                std::vector<camera::CameraModel> next = new_cameras ? *new_cameras : cameras;
                bool known = false;
                for (auto& c : next)
                  if (c.camera_id == cam.camera_id) {
                    c = cam;
                    known = true;
                  }
                if (!known) {
                  node.count("unknown_camera_calibrations");
                  return;
                }
                new_cameras = next;
              } catch (const std::exception& e) {
                node.count("bad_calibrations");
                errors.report(std::string("calibration rejected: ") + e.what());
              }
            });
      }
      FrameSet set;
      std::vector<FrameInput> inputs(cameras.size());
      uint64_t dropped_reported = 0;
      clock.join();  // lock-step: the plant waits until each frame set is processed and its pose written
      while (!rotamag::dds::shutdown::requested()) {
        {
          std::lock_guard<std::mutex> lock(calib_mutex);
          if (new_cameras) {
            cameras = *new_cameras;
            new_cameras.reset();
            spdlog::info("localization: calibration received on {}, rebuilding", rotamag::dds::topic::kCameraCalibration);
            localizer = make_localizer(cameras);
            last_counters = LocalizerCounters{};
            node.count("calibration_updates");
          }
        }
        if (!grouper.take(set, clk.nowNs(), 0)) {
          // Frames wake the clock; 20 ms decides the timeout of an incomplete set (grouping.timeout).
          clk.sleepUntil(clk.nowNs() + 20'000'000);
          continue;
        }
        for (size_t i = 0; i < inputs.size(); ++i) inputs[i] = set.slots[i].input();
        publish(localizer->process(set.stamp_ns, inputs), set.first_arrival_ns);
        const uint64_t dropped = grouper.droppedSets();
        if (dropped > dropped_reported) {
          node.count("dropped_frame_sets", dropped - dropped_reported);
          dropped_reported = dropped;
        }
      }
    }
    node.setState(rotamag::dds::HealthState::kStopping);
  } catch (const std::exception& e) {
    spdlog::error("localization: {}", e.what());
    return 1;
  }
  return 0;
}

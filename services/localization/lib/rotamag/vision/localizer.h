#pragma once
// The localization pipeline for one camera set: frame validation -> segmentation (regions of interest around
// predicted tracks, full frames otherwise) -> per-camera association of blobs to tracks by predicted image
// position -> per-device stereo estimate of O_h and x_h (DeviceEstimator) -> Kalman tracker; leftover blobs
// are paired across cameras by reprojection error (epipolar consistency) and start new tracks. A blob claimed
// by two tracks (devices touching or occluding each other in that view) is not used for either, so the tracks
// coast through merges and keep their IDs. A blob cut by the image border (SegmentationSettings::
// border_margin_px) is never measured: its centroid and extent are biased. A track that is not measured in
// 3-D this frame because a view of it is cut, or because it left a camera's image, publishes no pose (not even
// a coasting one) until enough whole views remain; it keeps its ID meanwhile. Buffers persist between frames.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "rotamag/vision/blob_detector.h"
#include "rotamag/camera/camera_rig.h"
#include "rotamag/vision/centroid_model.h"
#include "rotamag/vision/device_estimator.h"
#include "rotamag/camera/device_geometry.h"
#include "rotamag/vision/frame_check.h"
#include "rotamag/vision/tracker.h"

namespace rotamag::vision {

// Poses no device can have are never published: outside the workspace box (the vial), or further from the
// track's last published pose than max_speed * elapsed time + jump_margin (a jump between frames).
struct PoseGateSettings {
  bool workspace_enabled = true;
  Eigen::Vector3d workspace_min{-12.5e-3, -12.5e-3, -25e-3};  // [m] O_h bounds (default: the 25 x 25 x 50 mm vial)
  Eigen::Vector3d workspace_max{12.5e-3, 12.5e-3, 25e-3};
  double max_speed = 5e-3;      // [m/s] fastest plausible device motion; <= 0 disables the jump gate
  double jump_margin = 0.3e-3;  // [m] allowance for the measurement noise of two poses

  bool inWorkspace(const Eigen::Vector3d& p) const {
    return !workspace_enabled || ((p.array() >= workspace_min.array()).all() && (p.array() <= workspace_max.array()).all());
  }
  void validate() const;        // throws ConfigError
};

struct LocalizerSettings {
  SegmentationSettings segmentation;
  EstimatorSettings estimator;
  TrackerSettings tracker;
  double gate_px = 25.0;              // image gate between a predicted and a measured centroid [px]
  double max_reprojection_px = 6.0;   // a stereo pair (or track measurement) must reproject within this
  double roi_margin_px = 30.0;        // added around a track's predicted silhouette
  int full_frame_interval = 15;       // frames between full-frame searches for new devices while tracking
  bool publish_coasting = true;       // report predicted poses of confirmed tracks missing a measurement
  PoseGateSettings gates;
};

struct DeviceConfig {
  std::string device_id;
  camera::DeviceGeometry geometry;
  std::optional<Eigen::Vector3d> initial_position;
};

struct PoseEstimate {
  uint32_t track_id = 0;
  std::string device_id;               // "" while no configured device is assigned
  int64_t frame_stamp_ns = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // O_h [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // [m^2]
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();        // unit x_h when axis_valid, else zero
  Eigen::Matrix3d axis_covariance = Eigen::Matrix3d::Zero();
  bool axis_valid = false;
  bool measured = false;               // false: the tracker's prediction (coasting)
  double confidence = 0;               // 0..1
  double rms_px = 0;
};

struct LocalizerCounters {
  uint64_t frame_sets = 0;
  uint64_t frames = 0;                 // good frames processed
  uint64_t bad_frames_size = 0;
  uint64_t bad_frames_encoding = 0;
  uint64_t bad_frames_corrupt = 0;
  uint64_t missing_frames = 0;
  uint64_t poses = 0;
  uint64_t merged_measurements = 0;    // track/camera pairs skipped because the blob was shared
  uint64_t border_blobs = 0;           // track/camera pairs skipped because the blob touched the image border
  uint64_t partial_views = 0;          // poses not published: too few whole views (device partly out of view)
  uint64_t coasted = 0;
  uint64_t rejected_workspace = 0;     // estimates outside the workspace box: neither used nor published
  uint64_t rejected_jump = 0;          // poses not published: a jump no device can make since the last pose
  uint64_t full_frame_searches = 0;
};

class Localizer {
 public:
  // Calibrates one CentroidModel per device geometry (renders; ~0.1 s each). `render` should match how the
  // cameras image (blur); throws ConfigError on bad cameras or devices.
  Localizer(std::vector<camera::CameraModel> cameras, std::vector<DeviceConfig> devices,
            const LocalizerSettings& settings, const camera::RenderSettings& render = camera::RenderSettings{});

  // One set of frames of the same exposure instant, frames[i] for camera i (missing ones: present = false).
  // Invalid frames are counted, described in issues() and skipped; the set is processed with the rest.
  const std::vector<PoseEstimate>& process(int64_t stamp_ns, const std::vector<FrameInput>& frames);
  // Convenience for mono8 cv::Mat frames (tests, video).
  const std::vector<PoseEstimate>& process(int64_t stamp_ns, const std::vector<cv::Mat>& frames);

  const std::vector<PoseEstimate>& poses() const { return poses_; }
  const std::vector<std::string>& issues() const { return issues_; }  // of the last process()
  const LocalizerCounters& counters() const { return counters_; }
  const std::vector<camera::CameraModel>& cameras() const { return cameras_; }
  const std::vector<DeviceConfig>& devices() const { return devices_; }
  const Tracker& tracker() const { return tracker_; }
  int cameraIndex(const std::string& camera_id) const;
  const CentroidModel& centroidModel(int device) const { return models_[model_of_device_[device]]; }

 private:
  const CentroidModel& modelFor(const Track& t) const;
  bool leavesImage(int camera, const Track& t) const;
  void buildRois(int64_t stamp_ns);
  void associateTracks();
  void measureTracks();
  void pairFreeBlobs();
  void writePoses(int64_t stamp_ns);

  std::vector<camera::CameraModel> cameras_;
  std::vector<DeviceConfig> devices_;
  LocalizerSettings settings_;
  std::vector<CentroidModel> models_;
  std::vector<int> model_of_device_;
  DeviceEstimator estimator_;
  Tracker tracker_;
  std::vector<BlobDetector> detectors_;
  LocalizerCounters counters_;
  uint64_t frame_index_ = 0;
  bool force_full_frame_ = true;

  // per-frame workspace
  std::vector<char> camera_ok_;
  std::vector<cv::Mat> views_;
  std::vector<std::vector<cv::Rect>> rois_;
  std::vector<std::vector<int>> blob_owner_count_;   // [camera][blob] tracks claiming it
  std::vector<std::vector<char>> blob_used_;
  std::vector<std::vector<int>> track_blob_;         // [track][camera] blob index or -1
  std::vector<std::pair<double, std::pair<int, int>>> candidates_;
  std::vector<Observation> obs_;
  std::vector<DeviceEstimate> detections_;
  std::vector<PoseEstimate> poses_;
  std::vector<std::string> issues_;
  std::vector<PublishedPose> device_published_;      // [device] last published pose (jump gate reference)
};

}  // namespace rotamag::vision

#pragma once
// Multi-device tracker: one constant-velocity cv::KalmanFilter (3-D position and velocity) per track, gated
// greedy best-first association on the Mahalanobis distance, birth as a tentative track, confirmation after a
// number of hits, deletion after too many misses (tentative) or too long without a measurement (confirmed),
// and the assignment of confirmed tracks to the configured device IDs (sticky for a track's life).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/video/tracking.hpp>

#include "rotamag/vision/device_estimator.h"

namespace rotamag::vision {

struct TrackerSettings {
  double process_noise = 1e-8;           // white-acceleration PSD q [m^2/s^3]: ~60 um drift after 1 s coasting
  double initial_velocity_sigma = 5e-3;  // [m/s] of a new track
  double mahalanobis_gate = 16.27;       // chi-square, 3 dof, 99.9 %
  double jump_tolerance = 0.5e-3;        // [m] a measurement this close to the prediction is accepted anyway
  int confirm_hits = 3;
  int max_tentative_misses = 2;
  double max_coast_time = 3.0;           // [s] a confirmed track without measurements is dropped after this
};

struct DeviceSlot {
  std::string device_id;
  std::optional<Eigen::Vector3d> initial_position;  // nearest confirmed track gets this ID first
};

// The last pose published for a track or a device: the reference of the jump gate.
struct PublishedPose {
  bool valid = false;
  int64_t stamp_ns = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct Track {
  uint32_t id = 0;
  bool confirmed = false;
  int hits = 0;
  int misses = 0;                        // consecutive frames without a measurement
  int64_t last_update_ns = 0;
  int64_t last_predict_ns = 0;
  int device = -1;                       // index into the device slots, -1 = none yet
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  bool axis_valid = false;
  bool updated = false;                  // measured (3-D) in the current frame
  bool partially_updated = false;        // only a single-camera update in the current frame
  bool partial_view = false;             // a camera saw it cut by (or beyond) its image border this frame
  DeviceEstimate last;                   // the measurement of the current frame when updated
  PublishedPose published;               // this track's last published pose (jump gate, while it has no device)
  cv::KalmanFilter kf;

  Eigen::Vector3d position() const;      // filter state (after predict: the prediction)
  Eigen::Vector3d velocity() const;
  Eigen::Matrix3d positionCovariance() const;
};

class Tracker {
 public:
  Tracker(const TrackerSettings& settings, std::vector<DeviceSlot> devices);

  // Starts a frame: every track's filter is predicted to `stamp_ns`, `updated` cleared.
  void predict(int64_t stamp_ns);
  // Squared Mahalanobis distance of a measurement from a track's prediction.
  double mahalanobis2(const Track& t, const Eigen::Vector3d& z, const Eigen::Matrix3d& r) const;
  bool accepts(const Track& t, const DeviceEstimate& m) const;
  void update(Track& t, const DeviceEstimate& m);
  // Extended-Kalman update from one camera only (the other views are merged with another device):
  // innovation = measured - predicted centroid [px], jacobian d(centroid)/d(O_h) [px/m], sigma [px], ray = unit
  // viewing direction. The correction is kept across the ray: one view says nothing about depth, and letting
  // the filter's cross-covariances move the depth on a biased centroid makes the track drift.
  void updateFromImage(Track& t, const Eigen::Vector2d& innovation, const Eigen::Matrix<double, 2, 3>& jacobian,
                       double sigma_px, const Eigen::Vector3d& ray);
  // Greedy best-first, gated: detections -> tracks not yet updated this frame; unmatched detections start
  // tentative tracks. `matched` (optional) gets the track id per detection.
  void associateAndBirth(const std::vector<DeviceEstimate>& detections);
  // Ends a frame: misses, confirmation, deletion, device assignment.
  void endFrame();

  std::vector<Track>& tracks() { return tracks_; }
  const std::vector<Track>& tracks() const { return tracks_; }
  const std::vector<DeviceSlot>& devices() const { return devices_; }
  const std::string& deviceId(const Track& t) const;

 private:
  Track& birth(const DeviceEstimate& m);

  TrackerSettings settings_;
  std::vector<DeviceSlot> devices_;
  std::vector<Track> tracks_;
  uint32_t next_id_ = 1;
  int64_t stamp_ns_ = 0;
  std::vector<std::pair<double, std::pair<int, int>>> candidates_;
  std::vector<char> det_used_;
  std::string empty_;
};

}  // namespace rotamag::vision

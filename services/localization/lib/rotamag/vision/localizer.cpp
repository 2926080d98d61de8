#include "rotamag/vision/localizer.h"

#include <algorithm>
#include <cmath>

#include "rotamag/config/coil_config.h"

namespace rotamag::vision {

namespace {

bool sameGeometry(const camera::DeviceGeometry& a, const camera::DeviceGeometry& b) {
  return a.shape == b.shape && a.body_radius == b.body_radius && a.body_length == b.body_length &&
         a.ends == b.ends && a.turns == b.turns && a.helix_radius == b.helix_radius && a.pitch == b.pitch &&
         a.filament_radius == b.filament_radius && a.head_radius == b.head_radius && a.head_offset == b.head_offset;
}

std::vector<DeviceSlot> slotsOf(const std::vector<DeviceConfig>& devices) {
  std::vector<DeviceSlot> slots;
  for (const auto& d : devices) slots.push_back({d.device_id, d.initial_position});
  return slots;
}

}  // namespace

void PoseGateSettings::validate() const {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(workspace_min[i]) || !std::isfinite(workspace_max[i]))
      throw ConfigError("pose gates: workspace bounds must be finite");
    if (!(workspace_min[i] < workspace_max[i]))
      throw ConfigError("pose gates: workspace_min must be below workspace_max on every axis (axis " +
                        std::to_string(i) + ")");
  }
  if (!std::isfinite(max_speed)) throw ConfigError("pose gates: max_speed must be finite");
  if (!std::isfinite(jump_margin) || jump_margin < 0) throw ConfigError("pose gates: jump_margin must be >= 0");
}

Localizer::Localizer(std::vector<camera::CameraModel> cameras, std::vector<DeviceConfig> devices,
                     const LocalizerSettings& settings, const camera::RenderSettings& render)
    : cameras_(std::move(cameras)),
      devices_(std::move(devices)),
      settings_(settings),
      estimator_(cameras_, settings.estimator),
      tracker_(settings.tracker, slotsOf(devices_)) {
  if (cameras_.size() < 2) throw ConfigError("localization needs at least two cameras (stereo)");
  for (const auto& c : cameras_) c.validate();
  settings_.gates.validate();
  if (devices_.empty()) throw ConfigError("localization needs at least one device");
  for (const auto& d : devices_) {
    d.geometry.validate();
    int found = -1;
    for (size_t k = 0; k < model_of_device_.size(); ++k)
      if (sameGeometry(devices_[k].geometry, d.geometry)) found = model_of_device_[k];
    if (found < 0) {
      models_.push_back(CentroidModel::calibrate(d.geometry, cameras_[0], settings_.segmentation, render));
      found = static_cast<int>(models_.size()) - 1;
    }
    model_of_device_.push_back(found);
  }
  for (const auto& c : cameras_) detectors_.emplace_back(c, settings_.segmentation);
  const size_t nc = cameras_.size();
  camera_ok_.resize(nc);
  views_.resize(nc);
  rois_.resize(nc);
  blob_owner_count_.resize(nc);
  blob_used_.resize(nc);
  obs_.reserve(nc);
  poses_.reserve(16);
  device_published_.resize(devices_.size());
}

int Localizer::cameraIndex(const std::string& id) const {
  for (size_t i = 0; i < cameras_.size(); ++i)
    if (cameras_[i].camera_id == id) return static_cast<int>(i);
  return -1;
}

const CentroidModel& Localizer::modelFor(const Track& t) const {
  return models_[model_of_device_[t.device >= 0 ? t.device : 0]];
}

const std::vector<PoseEstimate>& Localizer::process(int64_t stamp_ns, const std::vector<cv::Mat>& frames) {
  std::vector<FrameInput> in(cameras_.size());
  for (size_t i = 0; i < in.size() && i < frames.size(); ++i) {
    const cv::Mat& m = frames[i];
    if (m.empty()) continue;
    in[i].present = true;
    in[i].width = static_cast<uint32_t>(m.cols);
    in[i].height = static_cast<uint32_t>(m.rows);
    in[i].encoding = (m.type() == CV_8UC1 && m.isContinuous()) ? "mono8" : "unsupported";
    in[i].data = m.data;
    in[i].size = m.total() * m.elemSize();
  }
  return process(stamp_ns, in);
}

const std::vector<PoseEstimate>& Localizer::process(int64_t stamp_ns, const std::vector<FrameInput>& frames) {
  issues_.clear();
  poses_.clear();
  ++counters_.frame_sets;
  int good = 0;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    const FrameInput missing;
    const FrameInput& f = c < frames.size() ? frames[c] : missing;
    const FrameStatus st = checkFrame(cameras_[c], f);
    camera_ok_[c] = st == FrameStatus::kOk;
    switch (st) {
      case FrameStatus::kOk:
        ++good;
        ++counters_.frames;
        views_[c] = cv::Mat(cameras_[c].height, cameras_[c].width, CV_8UC1, const_cast<uint8_t*>(f.data));
        break;
      case FrameStatus::kMissing: ++counters_.missing_frames; break;
      case FrameStatus::kBadEncoding: ++counters_.bad_frames_encoding; break;
      case FrameStatus::kBadSize: ++counters_.bad_frames_size; break;
      case FrameStatus::kCorrupt: ++counters_.bad_frames_corrupt; break;
    }
    if (st != FrameStatus::kOk && st != FrameStatus::kMissing) issues_.push_back(describe(cameras_[c], f, st));
  }

  tracker_.predict(stamp_ns);
  buildRois(stamp_ns);
  for (size_t c = 0; c < cameras_.size(); ++c) {
    if (!camera_ok_[c]) {
      blob_owner_count_[c].clear();
      blob_used_[c].clear();
      continue;
    }
    const auto& blobs = detectors_[c].detect(views_[c], rois_[c]);
    blob_owner_count_[c].assign(blobs.size(), 0);
    blob_used_[c].assign(blobs.size(), 0);
  }
  if (good >= 1) {
    associateTracks();
    measureTracks();
    if (good >= 2) pairFreeBlobs();
  }
  tracker_.endFrame();
  // Search the whole frame next time if a confirmed track went unmeasured (it may have left its region).
  force_full_frame_ = false;
  for (const auto& t : tracker_.tracks())
    if (t.confirmed && !t.updated && !t.partially_updated) force_full_frame_ = true;
  writePoses(stamp_ns);
  ++frame_index_;
  return poses_;
}

void Localizer::buildRois(int64_t) {
  const bool full = force_full_frame_ || tracker_.tracks().empty() ||
                    (settings_.full_frame_interval > 0 && frame_index_ % settings_.full_frame_interval == 0);
  if (full) ++counters_.full_frame_searches;
  for (size_t c = 0; c < cameras_.size(); ++c) {
    auto& rois = rois_[c];
    rois.clear();
    if (full || !camera_ok_[c]) continue;
    const camera::CameraModel& cam = cameras_[c];
    const double f = 0.5 * (cam.fx() + cam.fy());
    for (const auto& t : tracker_.tracks()) {
      const Eigen::Vector3d p = t.position();
      const double depth = cam.toCamera(p).z();
      if (depth <= 0) continue;
      const camera::DeviceGeometry& g = devices_[t.device >= 0 ? t.device : 0].geometry;
      const double sigma = std::sqrt(std::max(0.0, t.positionCovariance().trace()));
      const double r = f * (g.boundingRadius() + 3 * sigma) / depth + settings_.roi_margin_px;
      const cv::Point2d centre = cam.project(p);
      rois.emplace_back(cvFloor(centre.x - r), cvFloor(centre.y - r), cvCeil(2 * r), cvCeil(2 * r));
    }
    // Merge overlapping regions so no pixel is segmented twice.
    for (bool merged = true; merged;) {
      merged = false;
      for (size_t a = 0; a < rois.size() && !merged; ++a)
        for (size_t b = a + 1; b < rois.size(); ++b)
          if ((rois[a] & rois[b]).area() > 0) {
            rois[a] |= rois[b];
            rois.erase(rois.begin() + static_cast<long>(b));
            merged = true;
            break;
          }
    }
  }
}

// True if the track's predicted silhouette (its bounding sphere) is not wholly inside camera c's image, with
// the border margin: that camera can no longer see all of the device.
bool Localizer::leavesImage(int c, const Track& t) const {
  const double m = settings_.segmentation.border_margin_px;
  if (m < 0) return false;
  const camera::CameraModel& cam = cameras_[c];
  const Eigen::Vector3d p = t.position();
  const double depth = cam.toCamera(p).z();
  if (depth <= 0) return true;
  const camera::DeviceGeometry& g = devices_[t.device >= 0 ? t.device : 0].geometry;
  const double r = 0.5 * (cam.fx() + cam.fy()) * g.boundingRadius() / depth + m;
  const cv::Point2d q = cam.project(p);
  return q.x - r < 0 || q.y - r < 0 || q.x + r > cam.width - 1 || q.y + r > cam.height - 1;
}

void Localizer::associateTracks() {
  auto& tracks = tracker_.tracks();
  track_blob_.resize(tracks.size());
  for (auto& tb : track_blob_) tb.assign(cameras_.size(), -1);
  for (size_t c = 0; c < cameras_.size(); ++c) {
    if (!camera_ok_[c]) continue;
    const auto& blobs = detectors_[c].blobs();
    if (blobs.empty()) continue;
    const camera::CameraModel& cam = cameras_[c];
    candidates_.clear();
    for (size_t k = 0; k < tracks.size(); ++k) {
      const Track& t = tracks[k];
      const cv::Point2d pred = estimator_.predictCentroid(static_cast<int>(c), t.position(), t.axis, true, modelFor(t));
      const double depth = cam.toCamera(t.position()).z();
      const double sigma_px = 0.5 * (cam.fx() + cam.fy()) * std::sqrt(std::max(0.0, t.positionCovariance().trace())) /
                              std::max(depth, 1e-6);
      const double gate = settings_.gate_px + 3 * sigma_px;
      for (size_t j = 0; j < blobs.size(); ++j) {
        const double d = std::hypot(blobs[j].centroid.x - pred.x, blobs[j].centroid.y - pred.y);
        if (d <= gate) candidates_.push_back({d, {static_cast<int>(k), static_cast<int>(j)}});
      }
    }
    std::sort(candidates_.begin(), candidates_.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    // Best-first, one blob per track; then a track left without a blob shares its nearest one (a merge).
    for (const auto& cand : candidates_) {
      const int k = cand.second.first, j = cand.second.second;
      if (track_blob_[k][c] >= 0 || blob_owner_count_[c][j] > 0) continue;
      track_blob_[k][c] = j;
      blob_owner_count_[c][j] = 1;
    }
    for (const auto& cand : candidates_) {
      const int k = cand.second.first, j = cand.second.second;
      if (track_blob_[k][c] >= 0) continue;
      track_blob_[k][c] = j;
      blob_owner_count_[c][j] += 1;
    }
    for (size_t k = 0; k < tracks.size(); ++k)
      if (track_blob_[k][c] >= 0) blob_used_[c][track_blob_[k][c]] = 1;
  }
}

void Localizer::measureTracks() {
  auto& tracks = tracker_.tracks();
  for (size_t k = 0; k < tracks.size(); ++k) {
    Track& t = tracks[k];
    obs_.clear();
    bool merged = false;
    for (size_t c = 0; c < cameras_.size(); ++c) {
      const int j = track_blob_[k][c];
      if (j < 0) {
        // No blob: if the device is (partly) outside this image, its coasting pose would be a guess.
        if (camera_ok_[c] && t.confirmed && leavesImage(static_cast<int>(c), t)) t.partial_view = true;
        continue;
      }
      if (detectors_[c].blobs()[j].touches_border) {
        // Cut by the image border: its centroid, extent and axis are biased, so it is not measured.
        t.partial_view = true;
        ++counters_.border_blobs;
        continue;
      }
      if (blob_owner_count_[c][j] > 1) {
        merged = true;
        continue;
      }
      obs_.push_back({static_cast<int>(c), &detectors_[c].blobs()[j]});
    }
    if (merged) ++counters_.merged_measurements;
    const CentroidModel& model = modelFor(t);
    if (obs_.size() >= 2) {
      DeviceEstimate e;
      const Eigen::Vector3d prior = t.axis;
      if (estimator_.estimate(obs_.data(), static_cast<int>(obs_.size()), model, &prior, e) &&
          e.rms_px <= settings_.max_reprojection_px) {
        if (!settings_.gates.inWorkspace(e.position)) {
          ++counters_.rejected_workspace;  // no device can be there: a false match, not a measurement
        } else if (tracker_.accepts(t, e)) {
          tracker_.update(t, e);
          continue;
        }
      }
    }
    // No consistent stereo measurement (the device is merged with another one, or occluded, in some view):
    // a single-camera update from the view that agrees best with the prediction keeps the track on its device.
    int best = -1;
    double best_d = settings_.gate_px;
    Eigen::Vector2d best_innovation = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < obs_.size(); ++i) {
      const cv::Point2d pred = estimator_.predictCentroid(obs_[i].camera, t.position(), t.axis, true, model);
      const Eigen::Vector2d innovation(obs_[i].blob->centroid.x - pred.x, obs_[i].blob->centroid.y - pred.y);
      if (innovation.norm() < best_d) {
        best_d = innovation.norm();
        best = static_cast<int>(i);
        best_innovation = innovation;
      }
    }
    if (best >= 0) {
      const int c = obs_[best].camera;
      const Eigen::Vector3d ray = (t.position() - cameras_[c].centre()).normalized();
      const double sigma = std::max(settings_.estimator.pixel_sigma_floor, 1.0);
      tracker_.updateFromImage(t, best_innovation, cameras_[c].projectionJacobian(t.position()), sigma, ray);
    }
  }
}

void Localizer::pairFreeBlobs() {
  detections_.clear();
  candidates_.clear();
  const CentroidModel& model = models_[0];
  // Pairs of free blobs across the first two good cameras, ranked by reprojection error (epipolar consistency).
  int ca = -1, cb = -1;
  for (size_t c = 0; c < cameras_.size(); ++c)
    if (camera_ok_[c]) {
      if (ca < 0) ca = static_cast<int>(c);
      else if (cb < 0) cb = static_cast<int>(c);
    }
  if (ca < 0 || cb < 0) return;
  const auto& blobs_a = detectors_[ca].blobs();
  const auto& blobs_b = detectors_[cb].blobs();
  DeviceEstimate e;
  for (size_t i = 0; i < blobs_a.size(); ++i) {
    if (blob_used_[ca][i] || blobs_a[i].touches_border) continue;  // cut blobs start no track
    for (size_t j = 0; j < blobs_b.size(); ++j) {
      if (blob_used_[cb][j] || blobs_b[j].touches_border) continue;
      const Observation o[2] = {{ca, &blobs_a[i]}, {cb, &blobs_b[j]}};
      if (estimator_.estimate(o, 2, model, nullptr, e) && e.rms_px <= settings_.max_reprojection_px)
        candidates_.push_back({e.rms_px, {static_cast<int>(i), static_cast<int>(j)}});
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& cand : candidates_) {
    const int i = cand.second.first, j = cand.second.second;
    if (blob_used_[ca][i] || blob_used_[cb][j]) continue;
    obs_.clear();
    obs_.push_back({ca, &blobs_a[i]});
    obs_.push_back({cb, &blobs_b[j]});
    if (!estimator_.estimate(obs_.data(), 2, model, nullptr, e)) continue;
    // Further cameras: the free blob nearest to where they should see this device.
    for (size_t c = 0; c < cameras_.size(); ++c) {
      if (!camera_ok_[c] || static_cast<int>(c) == ca || static_cast<int>(c) == cb) continue;
      const cv::Point2d pred = estimator_.predictCentroid(static_cast<int>(c), e.position, e.axis, true, model);
      const auto& blobs = detectors_[c].blobs();
      int best = -1;
      double best_d = settings_.gate_px;
      for (size_t k = 0; k < blobs.size(); ++k) {
        const double d = std::hypot(blobs[k].centroid.x - pred.x, blobs[k].centroid.y - pred.y);
        if (!blob_used_[c][k] && !blobs[k].touches_border && d < best_d) {
          best_d = d;
          best = static_cast<int>(k);
        }
      }
      if (best >= 0) {
        obs_.push_back({static_cast<int>(c), &blobs[best]});
        blob_used_[c][best] = 1;
      }
    }
    if (obs_.size() > 2) estimator_.estimate(obs_.data(), static_cast<int>(obs_.size()), model, nullptr, e);
    blob_used_[ca][i] = 1;
    blob_used_[cb][j] = 1;
    if (!settings_.gates.inWorkspace(e.position)) {
      ++counters_.rejected_workspace;  // starts no track
      continue;
    }
    detections_.push_back(e);
  }
  tracker_.associateAndBirth(detections_);
}

void Localizer::writePoses(int64_t stamp_ns) {
  const PoseGateSettings& gates = settings_.gates;
  for (auto& t : tracker_.tracks()) {
    if (!t.confirmed) continue;
    const bool measured = t.updated;
    if (!measured && t.partial_view) {
      ++counters_.partial_views;  // partly out of view: no pose rather than a wrong one
      continue;
    }
    if (!measured && !settings_.publish_coasting) continue;
    PoseEstimate p;
    p.track_id = t.id;
    p.device_id = tracker_.deviceId(t);
    p.frame_stamp_ns = stamp_ns;
    p.measured = measured;
    if (measured) {
      p.position = t.last.position;
      p.covariance = t.last.covariance;
      p.rms_px = t.last.rms_px;
      p.confidence = std::clamp(1.0 - 0.5 * t.last.rms_px / settings_.max_reprojection_px, 0.1, 1.0);
    } else {
      p.position = t.position();
      p.covariance = t.positionCovariance();
      p.confidence = (t.partially_updated ? 0.6 : 0.4) * std::pow(0.9, t.misses);
    }
    // Gates: a pose no device can have is not published.
    if (!gates.inWorkspace(p.position)) {
      ++counters_.rejected_workspace;
      continue;
    }
    // The reference is the device's last published pose (whichever track it came from), else the track's.
    PublishedPose& last = t.device >= 0 && t.device < static_cast<int>(device_published_.size())
                              ? device_published_[t.device]
                              : t.published;
    if (gates.max_speed > 0 && last.valid) {
      const double dt = std::max(0.0, (stamp_ns - last.stamp_ns) * 1e-9);
      if ((p.position - last.position).norm() > gates.max_speed * dt + gates.jump_margin) {
        ++counters_.rejected_jump;
        continue;
      }
    }
    last = {true, stamp_ns, p.position};
    if (!measured) ++counters_.coasted;
    p.axis_valid = t.axis_valid;
    if (t.axis_valid) {
      p.axis = t.axis;
      p.axis_covariance = measured ? t.last.axis_covariance : t.last.axis_covariance * (1.0 + t.misses);
    }
    poses_.push_back(p);
    ++counters_.poses;
  }
}

}  // namespace rotamag::vision

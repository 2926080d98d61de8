#include "rotamag/vision/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace rotamag::vision {

namespace {

Eigen::Matrix3d toEigen3(const cv::Mat& m, int r0, int c0) {
  Eigen::Matrix3d e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e(i, j) = m.at<double>(r0 + i, c0 + j);
  return e;
}

}  // namespace

Eigen::Vector3d Track::position() const {
  return {kf.statePost.at<double>(0), kf.statePost.at<double>(1), kf.statePost.at<double>(2)};
}
Eigen::Vector3d Track::velocity() const {
  return {kf.statePost.at<double>(3), kf.statePost.at<double>(4), kf.statePost.at<double>(5)};
}
Eigen::Matrix3d Track::positionCovariance() const { return toEigen3(kf.errorCovPost, 0, 0); }

Tracker::Tracker(const TrackerSettings& settings, std::vector<DeviceSlot> devices)
    : settings_(settings), devices_(std::move(devices)) {
  tracks_.reserve(16);
}

const std::string& Tracker::deviceId(const Track& t) const {
  return t.device >= 0 ? devices_[t.device].device_id : empty_;
}

void Tracker::predict(int64_t stamp_ns) {
  stamp_ns_ = stamp_ns;
  for (auto& t : tracks_) {
    t.updated = false;
    t.partially_updated = false;
    t.partial_view = false;
    const double dt = std::max(0.0, (stamp_ns - t.last_predict_ns) * 1e-9);
    t.last_predict_ns = stamp_ns;
    if (dt <= 0) continue;
    // Constant velocity; white acceleration of PSD q: Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I].
    cv::setIdentity(t.kf.transitionMatrix);
    const double q = settings_.process_noise;
    t.kf.processNoiseCov.setTo(0);
    for (int i = 0; i < 3; ++i) {
      t.kf.transitionMatrix.at<double>(i, i + 3) = dt;
      t.kf.processNoiseCov.at<double>(i, i) = q * dt * dt * dt / 3;
      t.kf.processNoiseCov.at<double>(i, i + 3) = q * dt * dt / 2;
      t.kf.processNoiseCov.at<double>(i + 3, i) = q * dt * dt / 2;
      t.kf.processNoiseCov.at<double>(i + 3, i + 3) = q * dt;
    }
    t.kf.predict();  // OpenCV copies the prediction into statePost / errorCovPost
  }
}

double Tracker::mahalanobis2(const Track& t, const Eigen::Vector3d& z, const Eigen::Matrix3d& r) const {
  const Eigen::Matrix3d s = t.positionCovariance() + r;
  const Eigen::Vector3d y = z - t.position();
  return y.dot(s.ldlt().solve(y));
}

bool Tracker::accepts(const Track& t, const DeviceEstimate& m) const {
  return (m.position - t.position()).norm() <= settings_.jump_tolerance ||
         mahalanobis2(t, m.position, m.covariance) <= settings_.mahalanobis_gate;
}

void Tracker::update(Track& t, const DeviceEstimate& m) {
  cv::Mat z(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    z.at<double>(i) = m.position[i];
    for (int j = 0; j < 3; ++j) t.kf.measurementNoiseCov.at<double>(i, j) = m.covariance(i, j);
  }
  t.kf.correct(z);
  t.updated = true;
  t.last = m;
  t.hits += 1;
  t.misses = 0;
  t.last_update_ns = stamp_ns_;
  // The latest axis, even if weakly determined, is the best guess for predicting centroids.
  t.axis = m.axis;
  t.axis_valid = m.axis_valid;
}

void Tracker::updateFromImage(Track& t, const Eigen::Vector2d& innovation, const Eigen::Matrix<double, 2, 3>& jac,
                              double sigma_px, const Eigen::Vector3d& ray) {
  Eigen::Matrix<double, 6, 6> p;
  Eigen::Matrix<double, 6, 1> x;
  for (int i = 0; i < 6; ++i) {
    x(i) = t.kf.statePost.at<double>(i);
    for (int j = 0; j < 6; ++j) p(i, j) = t.kf.errorCovPost.at<double>(i, j);
  }
  Eigen::Matrix<double, 2, 6> h = Eigen::Matrix<double, 2, 6>::Zero();
  h.leftCols<3>() = jac;
  const Eigen::Matrix2d s = h * p * h.transpose() + sigma_px * sigma_px * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 6, 2> k = p * h.transpose() * s.inverse();
  Eigen::Matrix<double, 6, 1> dx = k * innovation;
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - ray * ray.transpose();
  dx.head<3>() = across * dx.head<3>();
  dx.tail<3>() = across * dx.tail<3>();
  x += dx;
  p = (Eigen::Matrix<double, 6, 6>::Identity() - k * h) * p;
  p = 0.5 * (p + p.transpose());
  for (int i = 0; i < 6; ++i) {
    t.kf.statePost.at<double>(i) = x(i);
    for (int j = 0; j < 6; ++j) t.kf.errorCovPost.at<double>(i, j) = p(i, j);
  }
  t.partially_updated = true;
  t.last_update_ns = stamp_ns_;
}

Track& Tracker::birth(const DeviceEstimate& m) {
  Track t;
  t.id = next_id_++;
  t.kf.init(6, 3, 0, CV_64F);
  t.kf.measurementMatrix = cv::Mat::zeros(3, 6, CV_64F);
  for (int i = 0; i < 3; ++i) {
    t.kf.measurementMatrix.at<double>(i, i) = 1.0;
    t.kf.statePost.at<double>(i) = m.position[i];
  }
  t.kf.errorCovPost.setTo(0);
  const double v2 = settings_.initial_velocity_sigma * settings_.initial_velocity_sigma;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.kf.errorCovPost.at<double>(i, j) = m.covariance(i, j);
    t.kf.errorCovPost.at<double>(i + 3, i + 3) = v2;
  }
  t.hits = 1;
  t.updated = true;
  t.last = m;
  t.last_update_ns = t.last_predict_ns = stamp_ns_;
  t.axis = m.axis;
  t.axis_valid = m.axis_valid;
  tracks_.push_back(std::move(t));
  return tracks_.back();
}

void Tracker::associateAndBirth(const std::vector<DeviceEstimate>& detections) {
  candidates_.clear();
  for (size_t d = 0; d < detections.size(); ++d)
    for (size_t k = 0; k < tracks_.size(); ++k) {
      if (tracks_[k].updated) continue;
      const double m2 = mahalanobis2(tracks_[k], detections[d].position, detections[d].covariance);
      if (m2 <= settings_.mahalanobis_gate ||
          (detections[d].position - tracks_[k].position()).norm() <= settings_.jump_tolerance)
        candidates_.push_back({m2, {static_cast<int>(d), static_cast<int>(k)}});
    }
  std::sort(candidates_.begin(), candidates_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  det_used_.assign(detections.size(), 0);
  for (const auto& c : candidates_) {
    const int d = c.second.first, k = c.second.second;
    if (det_used_[d] || tracks_[k].updated) continue;
    update(tracks_[k], detections[d]);
    det_used_[d] = 1;
  }
  for (size_t d = 0; d < detections.size(); ++d)
    if (!det_used_[d]) birth(detections[d]);
}

void Tracker::endFrame() {
  for (auto& t : tracks_) {
    if (!t.updated && !t.partially_updated) t.misses += 1;
    if (!t.confirmed && t.hits >= settings_.confirm_hits) t.confirmed = true;
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) {
                                 if (!t.confirmed) return t.misses > settings_.max_tentative_misses;
                                 return (stamp_ns_ - t.last_update_ns) * 1e-9 > settings_.max_coast_time;
                               }),
                tracks_.end());
  // Confirmed tracks without a device take a free one, oldest track first: the free device whose initial
  // position is nearest (devices without one rank after those with one, in configuration order).
  for (auto& t : tracks_) {
    if (!t.confirmed || t.device >= 0) continue;
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    for (size_t slot = 0; slot < devices_.size(); ++slot) {
      bool taken = false;
      for (const auto& o : tracks_) taken = taken || o.device == static_cast<int>(slot);
      if (taken) continue;
      const double cost = devices_[slot].initial_position ? (t.position() - *devices_[slot].initial_position).norm()
                                                          : 1e6 + static_cast<double>(slot);
      if (cost < best_cost) {
        best_cost = cost;
        best = static_cast<int>(slot);
      }
    }
    t.device = best;
  }
}

}  // namespace rotamag::vision

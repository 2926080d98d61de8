#include "rotamag/vision/device_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>

namespace rotamag::vision {

DeviceEstimator::DeviceEstimator(const std::vector<camera::CameraModel>& cameras, const EstimatorSettings& settings)
    : cameras_(cameras), settings_(settings) {
  for (const auto& c : cameras) {
    rot_.push_back(c.rotation());
    centre_.push_back(c.centre());
  }
}

namespace {

// Offset of the silhouette centroid from O_h seen along `ray` (unit, camera -> device) for axis x (unit).
Eigen::Vector3d centroidOffset(const CentroidModel& model, const Eigen::Vector3d& ray, const Eigen::Vector3d& x) {
  const double c = x.dot(ray);
  Eigen::Vector3d off = model.offset(c) * x;
  const Eigen::Vector3d w = ray.cross(x);
  const double wn = w.norm();
  if (wn > 1e-6) off += (c >= 0 ? 1.0 : -1.0) * model.perpendicularOffset(c) * w / wn;
  return off;
}

// min d^T Q d - 2 g^T d on |d| = 1 (Q symmetric): d = (Q - mu I)^-1 g with mu < q_min and |d| = 1.
Eigen::Vector3d unitQuadraticMin(const Eigen::Matrix3d& q, const Eigen::Vector3d& g, double* curvature) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(q);
  const Eigen::Vector3d lam = eig.eigenvalues();
  const Eigen::Vector3d b = eig.eigenvectors().transpose() * g;
  if (curvature) *curvature = lam(1) - lam(0);
  if (std::abs(b(0)) < 1e-12 * (1 + g.norm())) {
    // Hard case: no pull along the softest direction -> take it (sign resolved by the caller's costs).
    Eigen::Vector3d d = eig.eigenvectors().col(0);
    if (g.norm() > 0) {
      // combine with the part of g in the other directions if it fits inside the unit sphere
      Eigen::Vector3d y = Eigen::Vector3d::Zero();
      for (int k = 1; k < 3; ++k) y(k) = b(k) / (lam(k) - lam(0));
      const double n2 = y.squaredNorm();
      if (n2 < 1) {
        y(0) = std::sqrt(1 - n2);
        return eig.eigenvectors() * y;
      }
    }
    return d;
  }
  // |d(mu)|^2 = sum b_k^2 / (lam_k - mu)^2 decreases on (-inf, lam_0): Newton on 1/|d| - 1 from below.
  double mu = lam(0) - std::abs(b(0));
  for (int it = 0; it < 60; ++it) {
    double n2 = 0, dn2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double den = lam(k) - mu;
      n2 += b(k) * b(k) / (den * den);
      dn2 += 2 * b(k) * b(k) / (den * den * den);
    }
    const double n = std::sqrt(n2);
    const double f = 1.0 / n - 1.0;
    const double df = -0.5 * dn2 / (n2 * n);
    double next = mu - f / df;
    if (next >= lam(0)) next = 0.5 * (mu + lam(0));
    if (std::abs(next - mu) < 1e-14 * (1 + std::abs(mu))) {
      mu = next;
      break;
    }
    mu = next;
  }
  Eigen::Vector3d y;
  for (int k = 0; k < 3; ++k) y(k) = b(k) / (lam(k) - mu);
  // Curvature of the constrained cost across the solution: the Lagrangian's Hessian Q - mu I on the tangent
  // plane, whose smallest eigenvalue is >= lam_1 - mu.
  if (curvature) *curvature = lam(1) - mu;
  return (eig.eigenvectors() * y).normalized();
}

}  // namespace

cv::Point2d DeviceEstimator::convexShift(int c, const camera::DeviceGeometry& g, const Eigen::Vector3d& p,
                                         const Eigen::Vector3d& x) const {
  const Eigen::Vector3d axis = x.norm() > 0.5 ? Eigen::Vector3d(x.normalized()) : Eigen::Vector3d::UnitX();
  if (!outline_.compute(cameras_[c], g, p, axis)) return {0, 0};
  return outline_.centroid() - cameras_[c].project(p);
}

Eigen::Vector3d DeviceEstimator::centreRay(int c, const Blob& b, const camera::DeviceGeometry& g,
                                           const Eigen::Vector3d& p, const Eigen::Vector3d& x) const {
  px_.assign(1, b.centroid - convexShift(c, g, p, x));
  cameras_[c].undistort(px_, norm_);
  return (rot_[c].transpose() * Eigen::Vector3d(norm_[0].x, norm_[0].y, 1.0)).normalized();
}

bool DeviceEstimator::estimateSphere(const Observation* obs, int n, const CentroidModel& model,
                                     const Eigen::Vector3d& first, DeviceEstimate& out) const {
  // The centre is the point nearest to every centre ray, each weighted by its pixel floor at the device.
  constexpr int kIterations = 4;
  const camera::DeviceGeometry& g = model.geometry();
  Eigen::Vector3d ray[8];
  double w[8];
  for (int i = 0; i < n; ++i) {
    const int c = obs[i].camera;
    const double depth = (first - centre_[c]).norm();
    const double floor_m = settings_.pixel_sigma_floor * depth / (0.5 * (cameras_[c].fx() + cameras_[c].fy()));
    w[i] = 1.0 / (floor_m * floor_m);
  }
  Eigen::Vector3d p = first;
  Eigen::Matrix3d a_sum;
  double chi2 = 0;
  for (int it = 0; it < kIterations; ++it) {
    a_sum.setZero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const int c = obs[i].camera;
      ray[i] = centreRay(c, *obs[i].blob, g, p, Eigen::Vector3d::Zero());
      const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - ray[i] * ray[i].transpose();
      a_sum += w[i] * proj;
      rhs += w[i] * proj * centre_[c];
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a_sum);
    if (!lu.isInvertible()) return false;
    p = lu.solve(rhs);
    chi2 = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d e = (Eigen::Matrix3d::Identity() - ray[i] * ray[i].transpose()) * (p - centre_[obs[i].camera]);
      chi2 += w[i] * e.squaredNorm();
    }
  }
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    const cv::Point2d pred = predictCentroid(obs[i].camera, p, Eigen::Vector3d::Zero(), false, model);
    const cv::Point2d d = pred - obs[i].blob->centroid;
    sq += d.x * d.x + d.y * d.y;
  }
  out.position = p;
  out.cameras = n;
  out.rms_px = std::sqrt(sq / n);
  out.covariance = std::max(1.0, chi2 / std::max(1, 2 * n - 3)) * a_sum.inverse();
  out.axis = Eigen::Vector3d::Zero();
  out.axis_covariance.setZero();
  out.axis_valid = false;
  out.sign_confidence = 0;
  return true;
}

cv::Point2d DeviceEstimator::predictCentroid(int c, const Eigen::Vector3d& p, const Eigen::Vector3d& axis,
                                             bool axis_valid, const CentroidModel& model) const {
  const camera::DeviceGeometry& g = model.geometry();
  if (g.convex() && (axis_valid || !g.axisObservable())) return cameras_[c].project(p) + convexShift(c, g, p, axis);
  if (!axis_valid) return cameras_[c].project(p);
  const Eigen::Vector3d ray = (p - centre_[c]).normalized();
  return cameras_[c].project(p + centroidOffset(model, ray, axis));
}

bool DeviceEstimator::estimate(const Observation* obs, int n, const CentroidModel& model,
                               const Eigen::Vector3d* prior_axis, DeviceEstimate& out) const {
  constexpr int kMaxCameras = 8;
  if (n < 2) return false;
  n = std::min(n, kMaxCameras);
  // 1. First point from the first pair of centroids.
  const auto& c0 = cameras_[obs[0].camera];
  const auto& c1 = cameras_[obs[1].camera];
  cv::Matx41d hom;
  const cv::Matx21d p0(obs[0].blob->centroid_n.x, obs[0].blob->centroid_n.y);
  const cv::Matx21d p1(obs[1].blob->centroid_n.x, obs[1].blob->centroid_n.y);
  cv::triangulatePoints(c0.normalisedProjection(), c1.normalisedProjection(), p0, p1, hom);
  if (std::abs(hom(3)) < 1e-12) return false;
  const Eigen::Vector3d first(hom(0) / hom(3), hom(1) / hom(3), hom(2) / hom(3));
  out.centroid_point = first;
  if (!model.axisObservable()) return estimateSphere(obs, n, model, first, out);

  // 2. Axis.
  Eigen::Vector3d ray[kMaxCameras], across[kMaxCameras];
  double sign_weight[kMaxCameras];
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Blob& b = *obs[i].blob;
    const int c = obs[i].camera;
    const Eigen::Matrix3d& r = rot_[c];
    const Eigen::Vector3d ray_c = r.transpose() * Eigen::Vector3d(b.centroid_n.x, b.centroid_n.y, 1.0);
    const Eigen::Vector3d ray_a = r.transpose() * Eigen::Vector3d(b.axis_point_n.x, b.axis_point_n.y, 1.0);
    ray[i] = ray_c.normalized();
    const Eigen::Vector3d normal = ray_c.cross(ray_a).normalized();
    const Eigen::Matrix3d proj = Eigen::Matrix3d::Identity() - ray[i] * ray[i].transpose();
    const Eigen::Vector3d u = (proj * (ray_a - ray_c)).normalized();  // image axis as a world vector
    const double depth = (first - centre_[c]).norm();
    const double length_m = b.length_px * depth / (0.5 * (cameras_[c].fx() + cameras_[c].fy()));
    const double sin_alpha = model.sinAlphaFromLength(length_m);
    across[i] = sin_alpha * u;
    sign_weight[i] = b.anisotropy * b.sign_confidence;
    q += settings_.plane_weight * b.anisotropy * b.anisotropy * normal * normal.transpose() + proj;
  }
  // 3. O_h for an axis: minimise sum_i e_i^T A_i e_i, e_i = (I - r_i r_i^T)(O + offset_i - C_i) the miss of ray
  // i at the device, A_i the inverse of the centroid's model covariance there (roll variance along and across
  // the projected axis, plus the pixel floor). Returns chi^2 (infinite if degenerate).
  double floor2[kMaxCameras];
  for (int i = 0; i < n; ++i) {
    const int c = obs[i].camera;
    const double depth = (first - centre_[c]).norm();
    const double floor_m = settings_.pixel_sigma_floor * depth / (0.5 * (cameras_[c].fx() + cameras_[c].fy()));
    floor2[i] = floor_m * floor_m;
  }
  Eigen::Vector3d offset[kMaxCameras];
  Eigen::Matrix3d weight[kMaxCameras];
  Eigen::Matrix3d a_sum;
  auto solvePosition = [&](const Eigen::Vector3d& x, Eigen::Vector3d& position) {
    a_sum.setZero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const int c = obs[i].camera;
      const double cos_a = x.dot(ray[i]);
      Eigen::Vector3d w = ray[i].cross(x);
      if (w.norm() < 1e-3) w = ray[i].unitOrthogonal();
      w.normalize();
      const Eigen::Vector3d v = w.cross(ray[i]);
      weight[i] = v * v.transpose() / (floor2[i] + model.alongVariance(cos_a)) +
                  w * w.transpose() / (floor2[i] + model.perpendicularVariance(cos_a));
      offset[i] = centroidOffset(model, ray[i], x);
      a_sum += weight[i];
      rhs += weight[i] * (centre_[c] - offset[i]);
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a_sum);
    if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();
    position = lu.solve(rhs);
    double chi2 = 0;
    for (int i = 0; i < n; ++i) {
      const int c = obs[i].camera;
      const Eigen::Vector3d e = (Eigen::Matrix3d::Identity() - ray[i] * ray[i].transpose()) *
                                (position + offset[i] - centre_[c]);
      chi2 += e.dot(weight[i] * e);
    }
    return chi2;
  };

  // Every head-side hypothesis: its axis (planes + extents), then its O_h. A view that sees the axis
  // foreshortened (nearly end-on) barely tells which way its image axis points, and with both planes nearly
  // the same (an axis near the plane both cameras share) the extents leave the sign of that view's component
  // open; the hypotheses then differ in where they put the head and the helix's chiral offset, so only the
  // right one makes all centroid rays meet: the centroid consistency (chi^2) decides.
  // Axis cost of every hypothesis first (cheap); then, cheapest first, add the chi^2 term (>= 0) until no
  // remaining hypothesis's axis cost alone can beat the best total, so a clear head end costs one O_h fit.
  constexpr int kMaxMasks = 1 << kMaxCameras;
  double mask_cost[kMaxMasks], mask_curv[kMaxMasks];
  Eigen::Vector3d mask_axis[kMaxMasks];
  int order[kMaxMasks];
  const int masks = 1 << n;
  for (int mask = 0; mask < masks; ++mask) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double penalty = 0;
    for (int i = 0; i < n; ++i) {
      const bool flip = (mask >> i) & 1;
      g += flip ? -across[i] : across[i];
      if (flip) penalty += settings_.sign_penalty * sign_weight[i];
    }
    double curv = 0;
    const Eigen::Vector3d d = unitQuadraticMin(q, g, &curv);
    double cost = d.dot(q * d) - 2 * g.dot(d) + penalty;
    for (int i = 0; i < n; ++i) cost += across[i].squaredNorm();
    if (prior_axis) cost += settings_.prior_penalty * (1 - d.dot(*prior_axis));
    mask_cost[mask] = cost;
    mask_curv[mask] = curv;
    mask_axis[mask] = d;
    order[mask] = mask;
  }
  std::sort(order, order + masks, [&](int a, int b) { return mask_cost[a] < mask_cost[b]; });
  double best_cost = std::numeric_limits<double>::infinity(), best_curv = 0;
  Eigen::Vector3d axis = mask_axis[order[0]];
  for (int k = 0; k < masks; ++k) {
    const int mask = order[k];
    if (mask_cost[mask] >= best_cost) break;
    double cost = mask_cost[mask];
    if (settings_.consistency_weight > 0) {
      Eigen::Vector3d p;
      const double chi2 = solvePosition(mask_axis[mask], p);
      if (!std::isfinite(chi2)) continue;
      cost += settings_.consistency_weight * chi2;
    }
    if (cost < best_cost) {
      best_cost = cost;
      axis = mask_axis[mask];
      best_curv = mask_curv[mask];
    }
  }
  const double strength = std::max(best_curv, 0.0) + 1e-12;
  out.axis_valid = true;
  out.sign_confidence = 0;
  {
    double vote = 0, weight_sum = 0;
    for (int i = 0; i < n; ++i) {
      vote += sign_weight[i] * across[i].dot(axis);
      weight_sum += sign_weight[i] * across[i].norm();
    }
    out.sign_confidence = weight_sum > 0 ? std::clamp(vote / weight_sum, 0.0, 1.0) : 0.0;
  }
  out.axis = axis;

  double chi2 = solvePosition(axis, out.position);
  if (!std::isfinite(chi2)) return false;
  const camera::DeviceGeometry& g = model.geometry();
  if (g.convex()) {
    // Perspective and distortion shift of a fat body's centroid: rays through the centre, intersected again.
    for (int it = 0; it < 3 && std::isfinite(chi2); ++it) {
      for (int i = 0; i < n; ++i) ray[i] = centreRay(obs[i].camera, *obs[i].blob, g, out.position, axis);
      chi2 = solvePosition(axis, out.position);
    }
    if (!std::isfinite(chi2)) return false;
  }

  // 4. Residuals and covariance: the model covariance, inflated when the residuals say it is optimistic.
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    const Blob& b = *obs[i].blob;
    const int c = obs[i].camera;
    const cv::Point2d pred = g.convex() ? predictCentroid(c, out.position, axis, true, model)
                                        : cameras_[c].project(out.position + offset[i]);
    sq += (pred.x - b.centroid.x) * (pred.x - b.centroid.x) + (pred.y - b.centroid.y) * (pred.y - b.centroid.y);
  }
  out.cameras = n;
  out.rms_px = std::sqrt(sq / n);
  const double dof = std::max(1, 2 * n - 3);
  out.covariance = std::max(1.0, chi2 / dof) * a_sum.inverse();
  const double axis_var = settings_.axis_sigma * settings_.axis_sigma / std::min(1.0, strength);
  out.axis_covariance = axis_var * (Eigen::Matrix3d::Identity() - axis * axis.transpose());
  out.axis_valid = strength >= settings_.min_axis_strength;
  return true;
}

}  // namespace rotamag::vision

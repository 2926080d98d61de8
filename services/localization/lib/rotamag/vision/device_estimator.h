#pragma once
// One device's pose from its blobs in two or more cameras:
//  1. cv::triangulatePoints of the first two centroids (undistorted, normalised) -> a first 3-D point;
//  2. the 3-D long axis d: each blob's image axis and its camera centre span a plane containing the axis
//     (normal n_i, weighted by elongation), and the blob's extent gives sin(alpha_i) (CentroidModel), so the
//     axis's component across ray i is sin(alpha_i) u_i (u_i the image axis, directed head -> tail, as a
//     world vector). d minimises  W sum a_i^2 (n_i . d)^2 + sum |(I - r_i r_i^T) d - sigma_i sin(alpha_i) u_i|^2
//     on |d| = 1 (a trust-region subproblem, solved exactly), over the head-side signs sigma_i = +-1 with a
//     penalty for contradicting a visible head end (and the previous axis, when tracking): planes fix the
//     axis where they intersect well, extents and head ends where they do not (an axis seen in the same plane
//     by both cameras);
//  3. O_h, not the centroid: in camera i the centroid is the image of O_h + s(alpha_i) x_h + t(alpha_i) w_i
//     (CentroidModel: head offset and helix chirality), so O_h is the weighted least-squares point whose
//     shifted copies lie on every centroid ray, each ray weighted by the inverse model covariance of its
//     centroid (the roll variance along and across the projected axis plus a pixel floor);
//  4. covariance: the inverse of the summed weights (the triangulation geometry), scaled up by chi^2 / dof of
//     the residuals when they exceed the model.
// Convex bodies (camera::DeviceGeometry::convex(): sphere, capsule) have no head and no chirality, but their
// silhouette centroid is not the image of their centre (perspective: a ball's outline is an ellipse centred
// outward of the centre's image; and distortion over a blob tens of px wide). Step 3 then iterates: camera i's
// shift = centroid of the exact outline at the current estimate - image of the centre (camera::ConvexOutline),
// the measured centroid minus that shift gives the ray through the centre, and the rays are intersected again
// (a fixed point; the shift changes by << 1 px between iterations). A sphere has no observable axis: step 2
// is skipped, axis_valid = false and the axis is zero.
#include <vector>

#include <Eigen/Core>

#include "rotamag/vision/blob_detector.h"
#include "rotamag/camera/camera_model.h"
#include "rotamag/camera/convex_outline.h"
#include "rotamag/vision/centroid_model.h"

namespace rotamag::vision {

struct EstimatorSettings {
  double pixel_sigma_floor = 0.3;     // [px] noise floor of a centroid
  double axis_sigma = 0.03;           // [rad] angular error of one image axis
  double plane_weight = 10.0;         // W: weight of the plane constraints against the extent constraints
  double sign_penalty = 1.0;          // cost of contradicting a clearly visible head end
  double prior_penalty = 1.0;         // cost (times 1 - d . prior) of turning away from the previous axis
  double min_axis_strength = 0.05;    // curvature needed across the axis to call it determined
  double consistency_weight = 0.05;   // cost per unit chi^2 of the centroid rays when choosing the head sides
};

struct Observation {
  int camera = -1;
  const Blob* blob = nullptr;
};

struct DeviceEstimate {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // O_h [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // [m^2]
  Eigen::Vector3d centroid_point = Eigen::Vector3d::Zero();  // triangulated centroids (uncorrected) [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();       // x_h (unit); zero for a sphere (axis_valid false)
  Eigen::Matrix3d axis_covariance = Eigen::Matrix3d::Zero();
  bool axis_valid = false;
  double sign_confidence = 0;                            // 0..1
  double rms_px = 0;                                     // reprojection RMS of the corrected model
  int cameras = 0;
};

class DeviceEstimator {
 public:
  DeviceEstimator(const std::vector<camera::CameraModel>& cameras, const EstimatorSettings& settings);

  // `model`: the device's centroid model; `prior_axis` (may be null) resolves an unclear sign and stands in for
  // an undetermined axis. False if fewer than two cameras or the geometry is degenerate.
  bool estimate(const Observation* obs, int n, const CentroidModel& model, const Eigen::Vector3d* prior_axis,
                DeviceEstimate& out) const;

  // The image point where camera `c` should see the centroid of a device at O_h = p with axis x_h = axis (a
  // convex body: the centroid of its exact outline).
  cv::Point2d predictCentroid(int c, const Eigen::Vector3d& p, const Eigen::Vector3d& axis, bool axis_valid,
                              const CentroidModel& model) const;

 private:
  // Camera c's centroid shift of a convex body at p with axis x [px]: outline centroid - image of p.
  cv::Point2d convexShift(int c, const camera::DeviceGeometry& g, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& x) const;
  // Unit ray from camera c through its measured centroid with the convex shift at (p, x) removed.
  Eigen::Vector3d centreRay(int c, const Blob& b, const camera::DeviceGeometry& g, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& x) const;
  bool estimateSphere(const Observation* obs, int n, const CentroidModel& model, const Eigen::Vector3d& first,
                      DeviceEstimate& out) const;

  const std::vector<camera::CameraModel>& cameras_;
  EstimatorSettings settings_;
  std::vector<Eigen::Matrix3d> rot_;
  std::vector<Eigen::Vector3d> centre_;
  mutable camera::ConvexOutline outline_;  // scratch (one estimator per localizer thread)
  mutable std::vector<cv::Point2d> px_, norm_;
};

}  // namespace rotamag::vision

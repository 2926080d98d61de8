#pragma once
// The exact perspective silhouette of a convex device (a sphere or a capsule, device_geometry.h) in a pinhole
// camera with lens distortion. A sphere's outline is the image of its limb: the circle where the rays from the
// camera centre C graze it, centre P - (R^2/d) e, radius R sqrt(1 - R^2/d^2) (d = |P - C|, e = (P - C)/d), an
// ellipse whose centre is NOT the image of P (it sits outward, by ~ f tan(theta) tan^2(beta), sin beta = R/d,
// theta the angle off the optical axis). A convex body is the convex hull of its parts and a central
// projection keeps hulls, so a hemispherically-ended capsule's outline is the hull of its two end spheres' limb
// ellipses, a flat-ended one's the hull of its two rim circles: the hull is taken in undistorted normalised
// coordinates (where straight 3-D segments stay straight), each hull edge is a 3-D segment that is sampled and
// then every point goes through the distortion model. The renderer fills this outline; the localization
// predicts the silhouette centroid from it (the perspective and distortion shift of a fat body's centroid).
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rotamag/camera/camera_model.h"
#include "rotamag/camera/device_geometry.h"

namespace rotamag::camera {

class ConvexOutline {
 public:
  // `rim_points`: samples per limb or rim circle (the chord error is R (1 - cos(pi / n))).
  explicit ConvexOutline(int rim_points = 128);

  // Outline of `g` (convex) centred at `position` with axis `axis` (unit; ignored for a sphere), in distorted
  // pixels, counter-clockwise in the normalised image. False (outline empty) if any part is within the body's
  // radius of the camera plane or behind it.
  bool compute(const CameraModel& camera, const DeviceGeometry& g, const Eigen::Vector3d& position,
               const Eigen::Vector3d& axis);
  const std::vector<cv::Point2d>& outline() const { return px_; }
  // Area and area centroid of the outline polygon (the silhouette's centroid) [px^2], [px].
  double area() const;
  cv::Point2d centroid() const;

 private:
  void addCircle(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double radius);

  int n_;
  std::vector<Eigen::Vector3d> rim_;       // 3-D rim points (camera frame)
  std::vector<Eigen::Vector2d> norm_;      // their undistorted normalised images
  std::vector<int> hull_;                  // indices into rim_
  std::vector<cv::Point3d> dense_;         // hull edges sampled in 3-D (camera frame)
  std::vector<cv::Point2d> px_;
};

}  // namespace rotamag::camera

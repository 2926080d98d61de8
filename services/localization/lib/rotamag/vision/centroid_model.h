#pragma once
// Where the silhouette centroid lies relative to O_h, and how long the silhouette is. The head makes the
// silhouette heavier at the rear, so the centroid sits at s * x_h from O_h (s < 0 for the seed's swimmer); the
// helix is chiral, so seen obliquely its silhouette is not symmetric about the projected axis and the centroid
// is also off the axis by t * w, w = unit(ray x x_h). Both depend on the angle alpha between x_h and the
// viewing ray. They, and the silhouette's extent along the axis, are calibrated once per geometry by rendering
// the device with the project's silhouette renderer at alpha = 0..90 deg and 12 roll angles about x_h and
// segmenting exactly as the pipeline does; the roll average removes the helix phase, which is not observed.
// A convex body (sphere, capsule) is symmetric about its centre: its tables are zero offsets (the capsule's
// extent is still calibrated, for sin(alpha)); what shifts its centroid is perspective and distortion, which
// the estimator computes per camera from the exact outline (camera::ConvexOutline). A sphere needs no renders.
#include <array>

#include "rotamag/vision/blob_detector.h"
#include "rotamag/camera/camera_rig.h"
#include "rotamag/camera/device_geometry.h"

namespace rotamag::vision {

class CentroidModel {
 public:
  static constexpr int kAngles = 19;  // 0, 5, ..., 90 deg

  CentroidModel() = default;
  // `reference`: a camera like the ones in use (its focal length and distance to the workspace centre set the
  // pixel scale of the calibration renders).
  static CentroidModel calibrate(const camera::DeviceGeometry& geometry, const camera::CameraModel& reference,
                                 const SegmentationSettings& segmentation, const camera::RenderSettings& render);

  // s [m] along x_h for a view at |cos(alpha)| = cos_alpha (alpha between x_h and the ray).
  double offset(double cos_alpha) const { return lookup(offset_, cos_alpha); }
  // t [m] along unit(ray x x_h) for a view along `ray` of a device with axis x_h (alpha <= 90 deg: x_h . ray
  // >= 0; otherwise the mirrored view, t changes sign with the flipped axis).
  double perpendicularOffset(double cos_alpha) const { return lookup(perp_, cos_alpha); }
  // Silhouette extent along the projected axis [m at the device] and its inverse: sin(alpha) from an extent.
  double length(double cos_alpha) const { return lookup(length_, cos_alpha); }
  double sinAlphaFromLength(double length_m) const;
  // Variance over the (unobserved) roll angle of the centroid's image-plane offset along the projected axis
  // and across it [m^2 at the device]: the model error of one camera's centroid.
  double alongVariance(double cos_alpha) const { return lookup(along_var_, cos_alpha); }
  double perpendicularVariance(double cos_alpha) const { return lookup(perp_var_, cos_alpha); }
  // The geometry it was calibrated for (the estimator draws convex outlines from it).
  const camera::DeviceGeometry& geometry() const { return geometry_; }
  bool axisObservable() const { return geometry_.axisObservable(); }
  const std::array<double, kAngles>& table() const { return offset_; }
  const std::array<double, kAngles>& perpendicularTable() const { return perp_; }
  const std::array<double, kAngles>& lengthTable() const { return length_; }

 private:
  static double lookup(const std::array<double, kAngles>& table, double cos_alpha);
  camera::DeviceGeometry geometry_;
  std::array<double, kAngles> offset_{};  // s at alpha_k = 5 k deg [m]
  std::array<double, kAngles> perp_{};    // t at alpha_k [m]
  std::array<double, kAngles> length_{};  // extent at alpha_k [m]
  std::array<double, kAngles> along_var_{};
  std::array<double, kAngles> perp_var_{};
};

}  // namespace rotamag::vision

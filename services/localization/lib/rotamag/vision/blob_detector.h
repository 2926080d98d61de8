#pragma once
// Per-camera segmentation of a backlit frame: global threshold (configured level, or Otsu clamped to a sane
// band) on regions of interest, cv::findContours + cv::moments per blob (holes subtracted), blobs closer than a
// gap merged into one device cluster (the swimmer's head and helix need not touch in the image), then the
// cluster's centroid, long axis (second moments), head side (the thick head pulls the centroid towards its end)
// and the undistorted centroid and axis. Buffers are kept between frames.
#include <vector>

#include <opencv2/core.hpp>

#include "rotamag/camera/camera_model.h"

namespace rotamag::vision {

struct SegmentationSettings {
  double threshold = 125.0;     // grey level; < 0 = Otsu per region, clamped to [otsu_min, otsu_max]
  double otsu_min = 50.0;
  double otsu_max = 170.0;
  double min_area_px = 15.0;    // smaller clusters are noise or debris
  double max_area_px = 60000.0; // larger ones are not a device (e.g. a hand in front of the backlight)
  double merge_gap_px = 5.0;    // blobs nearer than this belong to one cluster (head-helix gap ~3 px)
  // A cluster with a pixel this close to the image edge (rows/columns 0..m and size-1-m..size-1) may be cut by
  // it: its centroid, extent and axis are then biased, so it is flagged (Blob::touches_border) and not
  // measured. < 0 disables the check.
  double border_margin_px = 2.0;
  // Grey-level centroid (convex devices): the binary centroid is quantized to the pixels the threshold keeps
  // (<= 0.1 px on a 34 px disc). With this on, the centroid is the first moment of w(I) = clamp((hi - I) /
  // (hi - lo), 0, 1) over the cluster's box grown by 2 px, lo/hi = threshold -+ subpixel_ramp: edge pixels count
  // by how dark they are, so the moment follows the area coverage (blur preserves first moments). The helix's
  // centroid model is calibrated on binary centroids: leave it off there.
  bool subpixel_centroid = false;
  double subpixel_ramp = 60.0;   // [DN] half-width of the ramp about the threshold
};

struct Blob {
  double area = 0;                   // [px^2] (holes subtracted)
  cv::Point2d centroid;              // distorted pixel coordinates
  cv::Point2d axis_dir{1, 0};        // unit long axis in the image, pointing from the head towards the tail
  double anisotropy = 0;             // 1 - lambda_min / lambda_max of the second moments (0 round, -> 1 a line)
  double length_px = 0;              // extent along the axis
  double sign_confidence = 0;        // 0..1: how clearly the head end is visible
  cv::Rect bbox;
  bool touches_border = false;       // within border_margin_px of the image edge: possibly cut off
  cv::Point2d centroid_n;            // undistorted normalised centroid
  cv::Point2d axis_point_n;          // undistorted normalised point 1 px along axis_dir from the centroid
};

class BlobDetector {
 public:
  BlobDetector(const camera::CameraModel& camera, const SegmentationSettings& settings);

  // Segments `gray` (mono8, camera size) inside `rois` (clipped to the image; empty = the full frame).
  const std::vector<Blob>& detect(const cv::Mat& gray, const std::vector<cv::Rect>& rois);
  const std::vector<Blob>& blobs() const { return blobs_; }
  double lastThreshold() const { return last_threshold_; }

 private:
  void detectInRoi(const cv::Mat& gray, const cv::Rect& roi);
  int find(int i);

  const camera::CameraModel& camera_;
  SegmentationSettings settings_;
  cv::Mat binary_;
  std::vector<std::vector<cv::Point>> contours_;
  std::vector<cv::Vec4i> hierarchy_;
  std::vector<int> parent_;        // union-find over outer contours
  std::vector<int> outer_;         // indices of outer contours
  std::vector<cv::Moments> moments_;
  std::vector<Blob> blobs_;
  std::vector<cv::Point2d> px_, norm_;
  std::vector<cv::Point> hull_points_;
  double last_threshold_ = 0;
};

}  // namespace rotamag::vision

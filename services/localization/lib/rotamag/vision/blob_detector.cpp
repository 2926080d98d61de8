#include "rotamag/vision/blob_detector.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace rotamag::vision {

BlobDetector::BlobDetector(const camera::CameraModel& camera, const SegmentationSettings& settings)
    : camera_(camera), settings_(settings) {
  binary_.create(camera.height, camera.width, CV_8UC1);
  blobs_.reserve(16);
}

int BlobDetector::find(int i) {
  while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
  return i;
}

const std::vector<Blob>& BlobDetector::detect(const cv::Mat& gray, const std::vector<cv::Rect>& rois) {
  blobs_.clear();
  const cv::Rect frame(0, 0, gray.cols, gray.rows);
  if (rois.empty()) {
    detectInRoi(gray, frame);
  } else {
    for (const auto& r : rois) {
      const cv::Rect c = r & frame;
      if (c.area() > 0) detectInRoi(gray, c);
    }
  }
  return blobs_;
}

void BlobDetector::detectInRoi(const cv::Mat& gray, const cv::Rect& roi) {
  cv::Mat bin = binary_(roi);
  double level = settings_.threshold;
  if (level < 0) {
    level = cv::threshold(gray(roi), bin, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
    level = std::clamp(level, settings_.otsu_min, settings_.otsu_max);
  }
  cv::threshold(gray(roi), bin, level, 255, cv::THRESH_BINARY_INV);
  last_threshold_ = level;
  cv::findContours(bin, contours_, hierarchy_, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE, roi.tl());
  const int n = static_cast<int>(contours_.size());
  if (n == 0) return;

  // Moments per contour; holes (children in the two-level hierarchy) are subtracted from their outer contour.
  moments_.resize(n);
  outer_.clear();
  for (int i = 0; i < n; ++i) {
    moments_[i] = cv::moments(contours_[i]);
    if (hierarchy_[i][3] < 0) outer_.push_back(i);
  }
  for (int i = 0; i < n; ++i) {
    const int p = hierarchy_[i][3];
    if (p < 0) continue;
    cv::Moments& m = moments_[p];
    const cv::Moments& h = moments_[i];
    m.m00 -= h.m00; m.m10 -= h.m10; m.m01 -= h.m01;
    m.m20 -= h.m20; m.m11 -= h.m11; m.m02 -= h.m02;
  }

  // Cluster outer contours whose points come within merge_gap_px of each other.
  const int no = static_cast<int>(outer_.size());
  parent_.resize(no);
  for (int i = 0; i < no; ++i) parent_[i] = i;
  const int gap = static_cast<int>(std::ceil(settings_.merge_gap_px));
  const double gap2 = settings_.merge_gap_px * settings_.merge_gap_px;
  for (int a = 0; a < no; ++a) {
    const cv::Rect ra = cv::boundingRect(contours_[outer_[a]]);
    const cv::Rect grown(ra.x - gap, ra.y - gap, ra.width + 2 * gap, ra.height + 2 * gap);
    for (int b = a + 1; b < no; ++b) {
      if (find(a) == find(b)) continue;
      if ((grown & cv::boundingRect(contours_[outer_[b]])).area() == 0) continue;
      bool near = false;
      const auto& ca = contours_[outer_[a]];
      const auto& cb = contours_[outer_[b]];
      const cv::Rect rb = cv::boundingRect(cb);
      const cv::Rect rb_grown(rb.x - gap, rb.y - gap, rb.width + 2 * gap, rb.height + 2 * gap);
      for (size_t i = 0; i < ca.size() && !near; i += 2) {
        if (!rb_grown.contains(ca[i])) continue;  // only points of a near b's box can be within the gap
        for (size_t j = 0; j < cb.size(); j += 2) {
          const double dx = ca[i].x - cb[j].x, dy = ca[i].y - cb[j].y;
          if (dx * dx + dy * dy <= gap2) {
            near = true;
            break;
          }
        }
      }
      if (near) parent_[find(a)] = find(b);
    }
  }

  for (int root = 0; root < no; ++root) {
    if (find(root) != root) continue;
    double m00 = 0, m10 = 0, m01 = 0, m20 = 0, m11 = 0, m02 = 0;
    cv::Rect box;
    for (int k = 0; k < no; ++k) {
      if (find(k) != root) continue;
      const cv::Moments& m = moments_[outer_[k]];
      m00 += m.m00; m10 += m.m10; m01 += m.m01; m20 += m.m20; m11 += m.m11; m02 += m.m02;
      const cv::Rect r = cv::boundingRect(contours_[outer_[k]]);
      box = box.area() > 0 ? (box | r) : r;
    }
    if (m00 < settings_.min_area_px || m00 > settings_.max_area_px) continue;
    Blob b;
    b.area = m00;
    b.bbox = box;
    if (settings_.border_margin_px >= 0) {
      const int m = static_cast<int>(std::floor(settings_.border_margin_px));
      b.touches_border = box.x <= m || box.y <= m || box.x + box.width - 1 >= gray.cols - 1 - m ||
                         box.y + box.height - 1 >= gray.rows - 1 - m;
    }
    b.centroid = {m10 / m00, m01 / m00};
    if (settings_.subpixel_centroid) {
      const cv::Rect grown = cv::Rect(box.x - 2, box.y - 2, box.width + 4, box.height + 4) & roi;
      const double hi = level + settings_.subpixel_ramp, lo = level - settings_.subpixel_ramp;
      double sw = 0, su = 0, sv = 0;
      for (int v = grown.y; v < grown.y + grown.height; ++v) {
        const uint8_t* row = gray.ptr<uint8_t>(v);
        for (int u = grown.x; u < grown.x + grown.width; ++u) {
          const double w = std::clamp((hi - row[u]) / (hi - lo), 0.0, 1.0);
          sw += w;
          su += w * u;
          sv += w * v;
        }
      }
      if (sw > 0) b.centroid = {su / sw, sv / sw};
    }
    // Central second moments -> principal axes.
    const double cxx = m20 / m00 - b.centroid.x * b.centroid.x;
    const double cxy = m11 / m00 - b.centroid.x * b.centroid.y;
    const double cyy = m02 / m00 - b.centroid.y * b.centroid.y;
    const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
    const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
    const double l1 = tr / 2 + disc, l2 = std::max(0.0, tr / 2 - disc);
    const double theta = 0.5 * std::atan2(2 * cxy, cxx - cyy);
    cv::Point2d u(std::cos(theta), std::sin(theta));
    b.anisotropy = l1 > 0 ? 1.0 - l2 / l1 : 0.0;
    // An elongated helix's silhouette is a band of constant width (the projected cylinder of radius r_h + r_f)
    // whatever the helix phase, so the minimum-area rectangle around it gives the axis direction more
    // faithfully than the second moments, which the phase of the last half turn tilts.
    if (b.anisotropy > 0.5) {
      hull_points_.clear();
      for (int k = 0; k < no; ++k)
        if (find(k) == root) hull_points_.insert(hull_points_.end(), contours_[outer_[k]].begin(), contours_[outer_[k]].end());
      const cv::RotatedRect rect = cv::minAreaRect(hull_points_);
      const double a = rect.angle * CV_PI / 180.0;
      cv::Point2d side(std::cos(a), std::sin(a));
      if (rect.size.height > rect.size.width) side = {-side.y, side.x};
      const double aspect = std::max(rect.size.width, rect.size.height) /
                            std::max(1.0f, std::min(rect.size.width, rect.size.height));
      if (aspect > 1.5) u = side.dot(u) >= 0 ? side : -side;
    }
    // Extent along the axis over the cluster's boundary: the centroid lies nearer the heavy (head) end.
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < no; ++k) {
      if (find(k) != root) continue;
      for (const auto& p : contours_[outer_[k]]) {
        const double s = (p.x - b.centroid.x) * u.x + (p.y - b.centroid.y) * u.y;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
    }
    b.length_px = hi - lo;
    const double mid = 0.5 * (lo + hi);  // > 0: the centroid is shifted towards -u, so the head is at -u
    if (mid < 0) u = -u;
    b.axis_dir = u;
    b.sign_confidence = b.length_px > 0 ? std::min(1.0, std::abs(mid) / (0.05 * b.length_px)) : 0.0;
    blobs_.push_back(b);
  }
  // Undistorted centroid and axis point, all blobs of this region in one call.
  px_.clear();
  for (const auto& b : blobs_) {
    px_.push_back(b.centroid);
    px_.push_back(b.centroid + b.axis_dir);
  }
  camera_.undistort(px_, norm_);
  for (size_t i = 0; i < blobs_.size(); ++i) {
    blobs_[i].centroid_n = norm_[2 * i];
    blobs_[i].axis_point_n = norm_[2 * i + 1];
  }
}

}  // namespace rotamag::vision

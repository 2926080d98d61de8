#include "rotamag/camera/silhouette_renderer.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace rotamag::camera {

namespace {
constexpr int kShift = 4;               // cv::circle fractional bits: 1/16 px positions and radii
constexpr double kScale = 1 << kShift;
constexpr size_t kNormalTable = 1 << 16;
constexpr int kSuper = 8;               // supersampling of convex outlines (1/64 px^2 area steps)
}  // namespace

SilhouetteRenderer::SilhouetteRenderer(const CameraModel& camera, const RenderSettings& settings,
                                       const DeviceGeometry& default_geometry, double exposure_time)
    : camera_(camera),
      settings_(settings),
      default_geometry_(default_geometry),
      exposure_time_(exposure_time > 0 ? exposure_time : settings.nominal_exposure_time) {
  camera_.validate();
  default_geometry_.validate();
  // Backlight with a quadratic fall-off towards the corners (cos^4-like vignetting of the lens).
  background_.create(camera_.height, camera_.width, CV_8UC1);
  const double cx = camera_.K(0, 2), cy = camera_.K(1, 2);
  const double rmax2 = std::max({cx * cx + cy * cy, (camera_.width - cx) * (camera_.width - cx) + cy * cy,
                                 cx * cx + (camera_.height - cy) * (camera_.height - cy),
                                 (camera_.width - cx) * (camera_.width - cx) +
                                     (camera_.height - cy) * (camera_.height - cy)});
  for (int v = 0; v < camera_.height; ++v) {
    auto* row = background_.ptr<uint8_t>(v);
    for (int u = 0; u < camera_.width; ++u) {
      const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / rmax2;
      row[u] = cv::saturate_cast<uint8_t>(settings_.background_level * (1.0 - settings_.vignetting * r2));
    }
  }
  blurred_.create(camera_.height, camera_.width, CV_8UC1);
  reseed(settings_.seed);
  if (!default_geometry_.convex()) samplesFor(&default_geometry_);
  poly_.resize(1);
  updateLuts();
}

void SilhouetteRenderer::reseed(uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  normals_.resize(kNormalTable);
  for (auto& n : normals_) n = normal(gen);
  rng_ = static_cast<uint32_t>(gen() | 1u);
}

void SilhouetteRenderer::setExposureTime(double seconds) {
  exposure_time_ = seconds;
  updateLuts();
}

void SilhouetteRenderer::setNoise(bool enabled) { noise_ = enabled; }

void SilhouetteRenderer::updateLuts() {
  const double gain = exposure_time_ / settings_.nominal_exposure_time;
  for (int v = 0; v < 256; ++v) {
    const double signal = v * gain;
    gain_lut_[v] = static_cast<float>(signal);
    sigma_lut_[v] = static_cast<float>(
        std::sqrt(settings_.read_noise * settings_.read_noise + settings_.shot_noise_gain * signal));
  }
}

const std::vector<cv::Point3d>& SilhouetteRenderer::samplesFor(const DeviceGeometry* g) {
  if (!g) g = &default_geometry_;
  for (const auto& s : samples_)
    if (s.first == g) return s.second;
  // A tube is the union of spheres of the filament radius along its centre line: spacing 0.4 r_f keeps the
  // scalloping of the projected edge below 0.02 r_f.
  const auto pts = g->sampleCentreLine(0.4 * g->filament_radius);
  std::vector<cv::Point3d> cv_pts;
  cv_pts.reserve(pts.size());
  for (const auto& p : pts) cv_pts.emplace_back(p.x(), p.y(), p.z());
  samples_.emplace_back(g, std::move(cv_pts));
  world_.reserve(samples_.back().second.size() + 1);
  px_.reserve(samples_.back().second.size() + 1);
  return samples_.back().second;
}

void SilhouetteRenderer::drawDevice(const DevicePlacement& d, cv::Mat& img, cv::Rect& dirty) {
  const DeviceGeometry& g = d.geometry ? *d.geometry : default_geometry_;
  const Eigen::Vector3d centre_cam = camera_.toCamera(d.position);
  if (centre_cam.z() <= g.boundingRadius() * 2) return;  // behind or touching the lens
  if (g.convex()) {
    const Eigen::Vector3d axis = d.orientation.normalized().toRotationMatrix().col(0);
    if (!outline_.compute(camera_, g, d.position, axis)) return;
    const auto& o = outline_.outline();
    auto& poly = poly_[0];
    poly.resize(o.size());
    double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
    for (size_t i = 0; i < o.size(); ++i) {
      umin = std::min(umin, o[i].x), umax = std::max(umax, o[i].x);
      vmin = std::min(vmin, o[i].y), vmax = std::max(vmax, o[i].y);
    }
    if (umax < -2 || vmax < -2 || umin > img.cols + 2 || vmin > img.rows + 2) return;  // out of view
    // Exact area coverage: the outline is filled (no anti-aliasing, whose edge lines grow a polygon by ~0.5 px)
    // in a patch supersampled kSuper x kSuper, averaged down (INTER_AREA) and blended towards the silhouette.
    const cv::Rect box = cv::Rect(cvFloor(umin) - 1, cvFloor(vmin) - 1, cvCeil(umax - umin) + 3,
                                  cvCeil(vmax - vmin) + 3) & cv::Rect(0, 0, img.cols, img.rows);
    if (box.area() <= 0) return;
    // Hi-res pixel centres: low-res coordinate x maps to (x - box.x + 0.5) kSuper - 0.5.
    for (size_t i = 0; i < o.size(); ++i)
      poly[i] = cv::Point(cvRound(((o[i].x - box.x + 0.5) * kSuper - 0.5) * kScale),
                          cvRound(((o[i].y - box.y + 0.5) * kSuper - 0.5) * kScale));
    // Buffers grow to the largest patch seen and are reused through views (no allocation in steady state).
    if (hires_.rows < box.height * kSuper || hires_.cols < box.width * kSuper) {
      hires_.create(std::max(hires_.rows, box.height * kSuper), std::max(hires_.cols, box.width * kSuper), CV_8UC1);
      coverage_.create(hires_.rows / kSuper, hires_.cols / kSuper, CV_8UC1);
    }
    cv::Mat hires = hires_(cv::Rect(0, 0, box.width * kSuper, box.height * kSuper));
    cv::Mat coverage = coverage_(cv::Rect(0, 0, box.width, box.height));
    hires.setTo(0);
    cv::fillPoly(hires, poly_, cv::Scalar(255), cv::LINE_8, kShift);
    cv::resize(hires, coverage, box.size(), 0, 0, cv::INTER_AREA);
    const float dark = static_cast<float>(settings_.silhouette_level);
    for (int v = 0; v < box.height; ++v) {
      uint8_t* row = img.ptr<uint8_t>(box.y + v) + box.x;
      const uint8_t* cov = coverage.ptr<uint8_t>(v);
      for (int u = 0; u < box.width; ++u) {
        if (cov[u] == 0) continue;
        const float c = cov[u] / 255.0f;
        row[u] = static_cast<uint8_t>(row[u] + (dark - row[u]) * c + 0.5f);
      }
    }
    dirty = dirty.area() > 0 ? (dirty | box) : box;
    return;
  }
  const auto& body = samplesFor(d.geometry);
  const Eigen::Matrix3d rot = d.orientation.normalized().toRotationMatrix();
  world_.resize(body.size() + 1);
  for (size_t i = 0; i < body.size(); ++i) {
    const Eigen::Vector3d w = d.position + rot * Eigen::Vector3d(body[i].x, body[i].y, body[i].z);
    world_[i] = {w.x(), w.y(), w.z()};
  }
  const Eigen::Vector3d head = d.position + rot.col(0) * g.head_offset;
  world_.back() = {head.x(), head.y(), head.z()};
  camera_.project(world_, px_);

  const Eigen::Matrix3d cam_r = camera_.rotation();
  const Eigen::Vector3d cam_t(camera_.t[0], camera_.t[1], camera_.t[2]);
  const double f = 0.5 * (camera_.fx() + camera_.fy());
  const cv::Scalar dark(settings_.silhouette_level);
  const double margin = f * g.filament_radius / centre_cam.z() + 2;
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  auto disc = [&](const cv::Point2d& p, double depth, double radius) {
    if (depth <= 0) return;
    const double r_px = f * radius / depth;
    if (p.x < -r_px - 2 || p.y < -r_px - 2 || p.x > img.cols + r_px + 2 || p.y > img.rows + r_px + 2) return;
    cv::circle(img, cv::Point(cvRound(p.x * kScale), cvRound(p.y * kScale)),
               std::max(1, cvRound(r_px * kScale)), dark, cv::FILLED, cv::LINE_AA, kShift);
    umin = std::min(umin, p.x - r_px);
    umax = std::max(umax, p.x + r_px);
    vmin = std::min(vmin, p.y - r_px);
    vmax = std::max(vmax, p.y + r_px);
  };
  for (size_t i = 0; i + 1 < world_.size(); ++i) {
    const double depth = cam_r.row(2).dot(Eigen::Vector3d(world_[i].x, world_[i].y, world_[i].z)) + cam_t.z();
    disc(px_[i], depth, g.filament_radius);
  }
  if (g.head_radius > 0) disc(px_.back(), camera_.toCamera(head).z(), g.head_radius);
  if (umax < umin) return;
  const cv::Rect box(cvFloor(umin - margin), cvFloor(vmin - margin), cvCeil(umax - umin + 2 * margin),
                     cvCeil(vmax - vmin + 2 * margin));
  dirty = dirty.area() > 0 ? (dirty | box) : box;
}

void SilhouetteRenderer::finish(cv::Mat& img, const cv::Rect& dirty_in) {
  // Blur only where something was drawn: the backlight alone is smooth, blurring it changes nothing.
  if (settings_.blur_sigma > 0 && dirty_in.area() > 0) {
    const int pad = static_cast<int>(std::ceil(3 * settings_.blur_sigma)) + 1;
    const cv::Rect roi = cv::Rect(dirty_in.x - pad, dirty_in.y - pad, dirty_in.width + 2 * pad,
                                  dirty_in.height + 2 * pad) & cv::Rect(0, 0, img.cols, img.rows);
    if (roi.area() > 0) {
      cv::GaussianBlur(img(roi), blurred_(roi), cv::Size(0, 0), settings_.blur_sigma, settings_.blur_sigma,
                       cv::BORDER_REPLICATE);
      blurred_(roi).copyTo(img(roi));
    }
  }
  // Exposure scaling, then shot noise (variance ~ signal) and read noise, clipped to 8 bits.
  const bool noisy = noise_ && (settings_.read_noise > 0 || settings_.shot_noise_gain > 0);
  for (int v = 0; v < img.rows; ++v) {
    uint8_t* row = img.ptr<uint8_t>(v);
    if (noisy) {
      for (int u = 0; u < img.cols; ++u) {
        const uint8_t p = row[u];
        const float val = gain_lut_[p] + sigma_lut_[p] * normals_[nextRandom() >> 16];
        row[u] = static_cast<uint8_t>(std::clamp(val + 0.5f, 0.0f, 255.0f));
      }
    } else {
      for (int u = 0; u < img.cols; ++u)
        row[u] = static_cast<uint8_t>(std::clamp(gain_lut_[row[u]] + 0.5f, 0.0f, 255.0f));
    }
  }
}

void SilhouetteRenderer::render(const std::vector<DevicePlacement>& devices, cv::Mat& out) {
  out.create(camera_.height, camera_.width, CV_8UC1);
  background_.copyTo(out);
  cv::Rect dirty;
  for (const auto& d : devices) drawDevice(d, out, dirty);
  finish(out, dirty);
}

void SilhouetteRenderer::render(const std::vector<DevicePlacement>& devices, uint8_t* data) {
  cv::Mat view(camera_.height, camera_.width, CV_8UC1, data);
  render(devices, view);
}

}  // namespace rotamag::camera

#pragma once
// Renders what a backlit camera sees of the vial (seed ch.2 sec.4.1): a bright, slightly vignetted backlight
// with each device as a dark silhouette (the helical filament as a tube, the head as a sphere; a sphere or capsule
// as its exact perspective outline, convex_outline.h, with exact area coverage), then optical
// blur, exposure scaling, shot and read noise (seeded) and clipping to mono8. One renderer per camera; its
// buffers are allocated once, so render() does not touch the heap in steady state.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "rotamag/camera/camera_model.h"
#include "rotamag/camera/camera_rig.h"
#include "rotamag/camera/convex_outline.h"
#include "rotamag/camera/device_geometry.h"

namespace rotamag::camera {

class SilhouetteRenderer {
 public:
  SilhouetteRenderer(const CameraModel& camera, const RenderSettings& settings,
                     const DeviceGeometry& default_geometry = DeviceGeometry{}, double exposure_time = -1.0);

  // Renders into `out` (mono8, camera size; (re)allocated only if it is not already). Devices out of view or
  // behind the camera are skipped.
  void render(const std::vector<DevicePlacement>& devices, cv::Mat& out);
  // Renders into a caller buffer of width * height bytes, row-major (e.g. a CameraFrame's data()).
  void render(const std::vector<DevicePlacement>& devices, uint8_t* data);

  void setExposureTime(double seconds);  // intensities scale with exposure / nominal exposure
  void setNoise(bool enabled);           // off: deterministic frames (tests of geometry)
  void reseed(uint64_t seed);
  const CameraModel& camera() const { return camera_; }
  const RenderSettings& settings() const { return settings_; }

 private:
  const std::vector<cv::Point3d>& samplesFor(const DeviceGeometry* g);
  void drawDevice(const DevicePlacement& d, cv::Mat& img, cv::Rect& dirty);
  void finish(cv::Mat& img, const cv::Rect& dirty);
  void updateLuts();
  uint32_t nextRandom() {  // xorshift32: cheap, seeded, reproducible
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    return rng_;
  }

  CameraModel camera_;
  RenderSettings settings_;
  DeviceGeometry default_geometry_;
  double exposure_time_;
  bool noise_ = true;
  cv::Mat background_;  // vignetted backlight, mono8
  cv::Mat blurred_;     // scratch for the blurred region
  std::vector<std::pair<const DeviceGeometry*, std::vector<cv::Point3d>>> samples_;  // helix frame, per geometry
  std::vector<cv::Point3d> world_;
  std::vector<cv::Point2d> px_;
  ConvexOutline outline_;
  std::vector<std::vector<cv::Point>> poly_;
  cv::Mat hires_, coverage_;  // supersampled outline fill and its area average
  std::array<float, 256> gain_lut_{};
  std::array<float, 256> sigma_lut_{};
  std::vector<float> normals_;  // standard normal deviates drawn once from the seed
  uint32_t rng_ = 1;
};

}  // namespace rotamag::camera

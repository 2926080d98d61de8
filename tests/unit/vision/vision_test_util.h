#pragma once
// Shared scene helpers for the vision tests: the default rig, one renderer per camera, and poses.
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "rotamag/camera/camera_rig.h"
#include "rotamag/camera/device_geometry.h"
#include "rotamag/camera/silhouette_renderer.h"

namespace rotamag::vision::test {

inline Eigen::Quaterniond randomOrientation(std::mt19937& gen) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(gen), n(gen), n(gen), n(gen)).normalized();
}

// world_R_helix with x_h along `axis` and a roll about it.
inline Eigen::Quaterniond orientationAlong(const Eigen::Vector3d& axis, double roll = 0.0) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), axis.normalized()) *
         Eigen::Quaterniond(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

struct Scene {
  camera::CameraRig rig = camera::defaultCameraRig();
  camera::DeviceGeometry geometry;
  std::vector<camera::SilhouetteRenderer> renderers;
  std::vector<cv::Mat> frames;

  Scene() {
    for (const auto& c : rig.cameras) renderers.emplace_back(c.model, rig.render, geometry, c.exposure_time);
    frames.resize(renderers.size());
  }
  const std::vector<cv::Mat>& render(const std::vector<camera::DevicePlacement>& devices) {
    for (size_t i = 0; i < renderers.size(); ++i) renderers[i].render(devices, frames[i]);
    return frames;
  }
};

}  // namespace rotamag::vision::test

#pragma once
// SwimmerExperiment over DDS: commands rotating/static fields to the coil-current drive and measures the
// device's velocity from its positions (ground truth in simulation, or localized poses on a real rig).
#include <memory>
#include <string>
#include <vector>

#include "calibrate_swimmer.h"
#include "rotamag/dds/node.h"

namespace rotamag {

struct DdsExperimentSettings {
  std::string device_id = "swimmer1";
  bool use_poses = false;        // true: rotamag/device/pose (localization); false: rotamag/device/ground_truth
  double field_magnitude = 0.005;
  double align_omega = 10.0;     // [rad/s]
  double align_time = 3.0;       // [s] rotate about the axis to align the swimmer with it
  double settle_time = 2.0;      // [s] before measuring
  double measure_time = 6.0;     // [s] least-squares velocity over this window
};

class DdsSwimmerExperiment : public SwimmerExperiment {
 public:
  DdsSwimmerExperiment(dds::Node& node, DdsExperimentSettings settings);
  ~DdsSwimmerExperiment() override;
  Vec3 measureVelocity(const Vec3& axis, double omega) override;
  std::vector<AxisSample> recordAxis(const Vec3& axis, double omega, double seconds) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotamag

// The axis-response calibration (issue 8) against a model axis with a known first-order response, and the
// calibration file's axis_response entry.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "axis_response.h"
#include "rotamag/config/coil_config.h"

using namespace rotamag;

namespace {

// x_h turns towards x~ at a rate proportional to the angle left (time constant tau), settling `offset` short of
// it, and cones around its mean once per rotation with amplitude `wobble` (as a helix's axis does).
class FirstOrderAxis : public SwimmerExperiment {
 public:
  FirstOrderAxis(double tau, double wobble, double offset) : tau_(tau), wobble_(wobble), offset_(offset) {}
  Vec3 measureVelocity(const Vec3&, double) override { return Vec3::Zero(); }
  std::vector<AxisSample> recordAxis(const Vec3& target, double omega, double seconds) override {
    std::vector<AxisSample> out;
    const double dt = 1e-3;
    const Vec3 x = target.normalized();
    for (int i = 0; i * dt < seconds; ++i, t_ += dt) {
      if (tau_ > 0) {
        const double angle = std::acos(std::clamp(axis_.dot(x), -1.0, 1.0));
        if (angle > offset_) {
          const Vec3 n = axis_.cross(x);
          if (n.norm() > 1e-12)
            axis_ = Eigen::AngleAxisd((angle - offset_) * dt / tau_, n.normalized()) * axis_;
        }
      }
      if (i % 33 == 0) {  // 30 frames/s
        const Vec3 u = axis_.unitOrthogonal(), w = axis_.cross(u);
        const Vec3 cone = std::cos(omega * t_) * u + std::sin(omega * t_) * w;
        out.push_back({t_, (axis_ + std::tan(wobble_) * cone).normalized()});
      }
    }
    return out;
  }

 private:
  double tau_, wobble_, offset_;
  double t_ = 0;
  Vec3 axis_ = Vec3::UnitZ();
};

// seed sec.4.3: d11 2.38, d22 0.227, e11 9.29e-5, W 8.7e-5 -> hover at 2.23 rad/s (x4.5 the weight: 10 rad/s)
DeviceCalibration measuredSwimmer(double weight = 8.7e-5) {
  DeviceCalibration c;
  c.device_id = "swimmer1";
  c.mobility = HelicalMobility::fromResistance(0.42, 4.4, -3.9e-5);
  c.weight = weight;
  c.step_out_frequency = 60;
  c.field_magnitude = 0.008;
  return c;
}

}  // namespace

TEST(AxisResponse, RecoversTheTimeConstantOfAFirstOrderAxis) {
  // (tau, weight): the slow axis of a 2.23 rad/s hover, and a fast one at 10 rad/s (a 0.63 s turn).
  for (auto [tau, weight] : {std::pair{2.0, 8.7e-5}, {4.8, 8.7e-5}, {0.3, 3.9e-4}}) {
    FirstOrderAxis axis(tau, 2.0 * kPi / 180, 1.0 * kPi / 180);
    AxisResponseSettings s;
    s.record_time = 8 * tau + 4;
    const AxisResponseResult r = measureAxisResponse(axis, measuredSwimmer(weight), s);
    // The model's 63 % time of its mean axis is tau; the instantaneous angle of its 2 deg cone around a mean
    // 1 deg off the target reads about 2.1 deg in steady state, which moves the 63 % point by ~10 % of tau.
    EXPECT_NEAR(r.response.time_constant, tau, 0.15 * tau + 0.1) << "tau " << tau;
    EXPECT_NEAR(r.response.steady_offset, 2.1 * kPi / 180, 0.3 * kPi / 180);
    EXPECT_NEAR(r.analysis.mean_axis_offset, 0.0, 0.3 * kPi / 180);
    EXPECT_NEAR(r.response.omega, weight / 3.9e-5, 1e-3);  // the hover Omega, d11 W / e11
    EXPECT_NEAR(r.response.step, s.step_angle, 1e-12);
    EXPECT_NEAR(r.response.hover_offset, 2.0 * kPi / 180, 0.3 * kPi / 180);  // the cone itself, around the vertical
  }
}

TEST(AxisResponse, AnAxisThatDoesNotFollowIsAnError) {
  FirstOrderAxis stuck(0, 1.0 * kPi / 180, 0);
  EXPECT_THROW(measureAxisResponse(stuck, measuredSwimmer(), AxisResponseSettings{}), std::runtime_error);
  FirstOrderAxis fine(1.0, 0, 0);
  AxisResponseSettings bad;
  bad.step_angle = 2.0;  // beyond 90 deg
  EXPECT_THROW(measureAxisResponse(fine, measuredSwimmer(), bad), std::invalid_argument);
}

TEST(AxisResponse, CalibrationFileKeepsItAndRejectsBadEntries) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/axis_response_cal.yaml";
  DeviceCalibration c = measuredSwimmer();
  c.axis_response = {2.23, 0.35, 4.8, 0.02, 0.01};
  saveDeviceCalibration(c, path);
  const DeviceCalibration back = loadDeviceCalibration(path);
  EXPECT_TRUE(back.axis_response.measured());
  EXPECT_DOUBLE_EQ(back.axis_response.time_constant, 4.8);
  EXPECT_DOUBLE_EQ(back.axis_response.omega, 2.23);
  EXPECT_DOUBLE_EQ(back.axis_response.steady_offset, 0.02);
  EXPECT_FALSE(loadDeviceCalibration(path).max_axis_rate > 0);

  std::string text;
  {
    std::ifstream f(path);
    text.assign(std::istreambuf_iterator<char>(f), {});
  }
  auto withText = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(path) << t;
    return path;
  };
  EXPECT_THROW(loadDeviceCalibration(withText("  step:", "  stpe:")), ConfigError);
  EXPECT_THROW(loadDeviceCalibration(withText("  time_constant: 4.8", "  time_constant: -1")), ConfigError);
  EXPECT_THROW(loadDeviceCalibration(withText("  steady_offset: 0.02", "  steady_offset: 7")), ConfigError);
  std::filesystem::remove(path);
}

// The magnet rig's cameras end to end (issue 9): the plant (deploy/config/plant_magnet.yaml: its stereo pair of
// cameras_magnet.yaml rendering the rolling sphere) and rotamag-localization (localization_magnet.yaml) on the
// test's DDS domain, paced on the wall clock. The test spins the actuator magnet 15 cm above the sphere, so the
// sphere rolls across the floor; the poses on rotamag/device/pose must match the plant's ground truth at their
// frame stamps, with one track, the ID sphere1 and no axis.
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/dds/node.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "rotamag/util/types.h"
#include "support/service_process.h"

namespace rdds = rotamag::dds;
namespace msg = rotamag::msg;
using rotamag::Vec3;
using namespace rotamag::testing;
using namespace std::chrono_literals;

namespace {

struct Stamped {
  int64_t stamp_ns;
  Vec3 p;
};

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

TEST(MagnetCameras, RollingSpherePosesMatchGroundTruth) {
  const std::string scratch = scratchDir("magnet_cameras");
  auto env = ddsEnvironment();
  env["ROTAMAG_CLOCK"] = "wall";
  const std::string config = sourceDir() + "/deploy/config";
  ServiceProcess plant("plant", {binDir() + "/rotamag-plant-sim", "--config", config + "/plant_magnet.yaml"}, env,
                       scratch + "/plant.log");
  ServiceProcess localization(
      "localization", {binDir() + "/rotamag-localization", "--config", config + "/localization_magnet.yaml"}, env,
      scratch + "/localization.log");
  auto logs = [&] { return plant.logTail() + "\n----\n" + localization.logTail(); };
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  auto node = std::make_unique<rdds::Node>("integration-test");
  std::mutex mutex;
  bool recording = false;
  std::vector<Stamped> truth, poses;
  std::set<uint32_t> tracks;
  int with_axis = 0, other_ids = 0;
  auto truth_reader = node->makeReader<msg::DeviceStatePubSubType>(
      rdds::topic::kGroundTruth, "stream", [&](const msg::DeviceState& s, const auto&) {
        if (s.device_id().to_string() != "sphere1") return;
        std::lock_guard<std::mutex> lock(mutex);
        if (recording) truth.push_back({s.header().stamp_ns(), Vec3(s.position().x(), s.position().y(), s.position().z())});
      });
  auto pose_reader = node->makeReader<msg::DevicePosePubSubType>(
      rdds::topic::kDevicePose, "stream", [&](const msg::DevicePose& m, const auto&) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!recording) return;
        if (m.device_id().to_string() != "sphere1") {
          ++other_ids;
          return;
        }
        poses.push_back({m.frame_stamp_ns(), Vec3(m.position().x(), m.position().y(), m.position().z())});
        tracks.insert(m.track_id());
        if (m.axis_valid() || m.axis().x() != 0 || m.axis().y() != 0 || m.axis().z() != 0) ++with_axis;
      });
  auto command = node->makeWriter<msg::MagnetCommandPubSubType>(rdds::topic::kMagnetCommand, "stream");

  // Poses flow once the plant renders and the localization has confirmed the resting sphere.
  double t0 = seconds();
  while (!pose_reader->latest() && seconds() - t0 < 60) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(pose_reader->latest().has_value()) << "no pose within 60 s\n" << logs();

  // Spin the magnet (plant_magnet.yaml: spin axis x, 15.6 cm above the sphere's centre) at 1 rad/s for 4 s,
  // below ch.4 eq 20's 1.96 rad/s: the sphere rolls along y at up to r w = 6.35 mm/s, ~25 mm (inside the tank).
  {
    std::lock_guard<std::mutex> lock(mutex);
    recording = true;
  }
  const double rate = 1.0;
  t0 = seconds();
  while (seconds() - t0 < 4.0) {
    msg::MagnetCommand c;
    c.header().stamp_ns(rdds::nowNs());
    c.position().x(0.0);
    c.position().y(0.0);
    c.position().z(0.15635);
    c.orientation().w(1.0);
    c.spin_angle(rate * (seconds() - t0));
    c.spin_rate(rate);
    c.enabled(true);
    command->write(c);
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(500ms);  // the last frames through the localization
  std::lock_guard<std::mutex> lock(mutex);
  recording = false;
  ASSERT_GT(truth.size(), 400u) << logs();
  ASSERT_GT(poses.size(), 80u) << "expected ~30 poses/s\n" << logs();
  const double travelled = (truth.back().p - truth.front().p).norm();
  EXPECT_GT(travelled, 5e-3) << "the sphere did not roll\n" << logs();
  // Ground truth at each pose's frame stamp (linear interpolation between the 200 Hz samples).
  double sum2 = 0, worst = 0;
  size_t n = 0;
  for (const auto& p : poses) {
    for (size_t i = 1; i < truth.size(); ++i) {
      if (truth[i - 1].stamp_ns <= p.stamp_ns && p.stamp_ns <= truth[i].stamp_ns) {
        const double w = double(p.stamp_ns - truth[i - 1].stamp_ns) /
                         double(std::max<int64_t>(1, truth[i].stamp_ns - truth[i - 1].stamp_ns));
        const Vec3 g = truth[i - 1].p + w * (truth[i].p - truth[i - 1].p);
        sum2 += (p.p - g).squaredNorm();
        worst = std::max(worst, (p.p - g).norm());
        ++n;
        break;
      }
    }
  }
  ASSERT_GT(n, 80u) << "pose stamps do not match ground-truth stamps";
  const double rms = std::sqrt(sum2 / n);
  std::printf("magnet rig: sphere rolled %.1f mm; centre RMS %.1f um, max %.1f um over %zu poses; %zu track(s)\n",
              travelled * 1e3, rms * 1e6, worst * 1e6, n, tracks.size());
  // Unit tests on the same rig measure ~6 um RMS; here the plant's timing and the interpolation of 200 Hz ground
  // truth at 6 mm/s add little (measured 5.6 um RMS, 12 um max).
  EXPECT_LT(rms, 20e-6);
  EXPECT_LT(worst, 50e-6);
  EXPECT_EQ(tracks.size(), 1u);
  EXPECT_EQ(with_axis, 0);
  EXPECT_EQ(other_ids, 0);
}

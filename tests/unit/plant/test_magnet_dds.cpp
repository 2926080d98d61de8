// The magnet through the plant's DDS layer, in one process on a private domain: a test node streams
// rotamag/magnet/command at ~1 kHz to a PlantDdsService whose plant has a commanded rotating_dipole, and reads
// rotamag/magnet/state back (pose, spin angle/rate, dipole in the world, fault flags).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "plant_dds.h"
#include "plant_test_util.h"
#include "rotamag/msg/magnetPubSubTypes.h"

namespace rotamag::plant {
namespace {

using namespace std::chrono_literals;

bool from(const dds::Node& node, const eprosima::fastdds::dds::SampleInfo& info) {
  return info.sample_identity.writer_guid().guidPrefix == node.participant()->guid().guidPrefix;
}

TEST(MagnetDds, CommandsMoveTheMagnetAndItsStateIsPublished) {
  // Domains 220..231 (this worktree's tests; 0..232 is Fast DDS's range).
  ::setenv("ROTAMAG_DOMAIN_ID", std::to_string(220 + ::getpid() % 12).c_str(), 1);
  PlantConfig cfg = testing::seedPlant();
  cfg.cameras_file.clear();
  FieldSourceConfig f;
  f.kind = FieldSourceConfig::Kind::kRotatingDipole;
  f.magnet.moment = 12.6;
  f.state.position = Vec3(0, 0, 0.3);
  f.commanded = true;
  cfg.field_sources = {FieldSourceConfig{}, f};  // the coils and the magnet
  cfg.publish.magnet_state_rate = 100.0;
  const PlantModel model(cfg);

  dds::Node plant_node("plant-magnet-test");
  dds::Node driver("driver-magnet-test");
  std::mutex mutex;
  std::vector<msg::MagnetState> states;
  auto state_reader = driver.makeReader<msg::MagnetStatePubSubType>(
      dds::topic::kMagnetState, "stream", [&](const msg::MagnetState& s, const auto& info) {
        if (!from(plant_node, info)) return;
        std::lock_guard<std::mutex> lock(mutex);
        states.push_back(s);
      });
  auto command_writer = driver.makeWriter<msg::MagnetCommandPubSubType>(dds::topic::kMagnetCommand, "stream");

  const Vec3 pos(0.01, -0.02, 0.25);
  const double rate = 5.0;
  {
    PlantDdsService service(model, plant_node);
    ASSERT_TRUE(state_reader->waitForMatch(5000ms));
    ASSERT_TRUE(command_writer->waitForMatch(5000ms));
    std::atomic<bool> done{false};
    std::thread drive([&] {
      // Commands start once the plant has published its first state, so that sample is the configured pose
      // (commands queued before run() would otherwise be applied before the first publish).
      for (int i = 0; i < 5000 && !done; ++i) {
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (!states.empty()) break;
        }
        std::this_thread::sleep_for(1ms);
      }
      msg::MagnetCommand c;
      c.position().x(pos.x());
      c.position().y(pos.y());
      c.position().z(pos.z());
      c.orientation().w(1.0);
      c.enabled(true);
      c.spin_rate(rate);
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; !done; ++k) {
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        c.header().stamp_ns(0);
        c.spin_angle(rate * t);
        if (k == 100) {  // one bad sample: rejected, flagged, the magnet keeps following the good ones
          msg::MagnetCommand bad = c;
          bad.spin_rate(std::numeric_limits<double>::quiet_NaN());
          command_writer->write(bad);
        }
        command_writer->write(c);
        std::this_thread::sleep_for(1ms);
      }
    });
    PlantRunOptions run;
    run.duration = 0.6;
    run.realtime = true;
    const int rc = service.run(run);
    done = true;
    drive.join();
    ASSERT_EQ(rc, 0);
    EXPECT_GT(plant_node.counter("magnet_commands_applied"), 100u);
    EXPECT_EQ(plant_node.counter("magnet_commands_rejected"), 1u);
  }
  std::this_thread::sleep_for(100ms);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(states.size(), 30u);  // 100 Hz for 0.6 s, best effort
  // The first sample is the configured pose, not spinning.
  EXPECT_NEAR(states.front().position().z(), 0.3, 1e-12);
  EXPECT_EQ(states.front().spin_rate(), 0.0);
  bool flagged = false;
  for (const msg::MagnetState& s : states) flagged = flagged || (s.fault_flags() & kMagnetCommandRejected);
  EXPECT_TRUE(flagged);
  const msg::MagnetState& last = states.back();
  EXPECT_NEAR(last.position().x(), pos.x(), 1e-12);
  EXPECT_NEAR(last.position().y(), pos.y(), 1e-12);
  EXPECT_NEAR(last.position().z(), pos.z(), 1e-12);
  // The last sample is written after the stream stopped: held (stale) or still fresh, never another rate.
  EXPECT_TRUE(last.spin_rate() == rate || last.spin_rate() == 0.0) << last.spin_rate();
  // The published dipole is the magnet's at the published spin angle: 12.6 A m^2 Rot_x(angle) z.
  int fresh = 0;
  for (const msg::MagnetState& s : states) {
    const Vec3 m(s.dipole_moment().x(), s.dipole_moment().y(), s.dipole_moment().z());
    EXPECT_NEAR(m.norm(), 12.6, 1e-9);
    const Vec3 expect = 12.6 * (Eigen::AngleAxisd(s.spin_angle(), Vec3::UnitX()) * Vec3::UnitZ());
    EXPECT_LT((m - expect).norm(), 1e-9);
    if (s.spin_rate() == rate && s.fault_flags() == 0) ++fresh;
  }
  EXPECT_GT(fresh, 10);
}

}  // namespace
}  // namespace rotamag::plant

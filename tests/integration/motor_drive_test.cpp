// The actuator-motor drive alone on its DDS domain: setpoints in, magnet commands out at the loop rate; a bad
// setpoint is rejected without effect; when the setpoint stream stops, the watchdog spins the magnet down and
// retracts it; SIGTERM ends on the safe state.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/dds/msg_convert.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/magnetPubSubTypes.h"
#include "support/service_process.h"

namespace rdds = rotamag::dds;
namespace msg = rotamag::msg;
using rotamag::Vec3;
using namespace rotamag::testing;
using namespace std::chrono_literals;

namespace {

// Every command the drive wrote, without its schedule: the test's reader must keep up with the 1 kHz stream
// (a slow SHM reader falls behind and the transport drops what does not fit in its port queue).
struct CommandLog {
  std::mutex mutex;
  std::vector<msg::MagnetCommand> samples;
  std::optional<msg::MagnetCommand> latest() {
    std::lock_guard<std::mutex> lock(mutex);
    if (samples.empty()) return std::nullopt;
    return samples.back();
  }
  void add(const msg::MagnetCommand& c) {
    msg::MagnetCommand slim;
    slim.header(c.header());
    slim.position(c.position());
    slim.orientation(c.orientation());
    slim.spin_angle(c.spin_angle());
    slim.spin_rate(c.spin_rate());
    slim.enabled(c.enabled());
    std::lock_guard<std::mutex> lock(mutex);
    samples.push_back(std::move(slim));
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return samples.size();
  }
};

Vec3 pos(const msg::MagnetCommand& c) { return Vec3(c.position().x(), c.position().y(), c.position().z()); }

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

TEST(MotorDriveProcess, FollowsSetpointsAndRetractsWhenTheStreamStops) {
  const std::string scratch = scratchDir("motor_drive_retract");
  auto env = ddsEnvironment();
  env["ROTAMAG_CLOCK"] = "wall";
  // The shipped configuration (retract [0, 0, 0.28], 50 mm/s, 0.2 m/s^2) with the watchdog at 0.5 s: this test
  // paces its 50 Hz setpoints with sleeps on a loaded machine, and the shipped 80 ms (4 periods) is for a planner
  // under --realtime. The shipped timing is MotorDrive.ShippedTimingActsOnPlannerLossWithin100ms (unit).
  const std::string config = scratch + "/motor_drive.yaml";
  {
    std::ifstream in(sourceDir() + "/deploy/config/motor_drive.yaml");
    std::stringstream text;
    text << in.rdbuf();
    const std::regex watchdog("watchdog_timeout: *[0-9.]+");
    const std::string shipped = text.str();
    ASSERT_TRUE(std::regex_search(shipped, watchdog));
    std::ofstream(config) << std::regex_replace(shipped, watchdog, "watchdog_timeout: 0.5");
  }
  ServiceProcess drive("motor_drive", {binDir() + "/rotamag-motor-drive", "--config", config}, env,
                       scratch + "/motor_drive.log");
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  auto node = std::make_unique<rdds::Node>("integration-test");
  auto setpoints = node->makeWriter<msg::MagnetSetpointPubSubType>(rdds::topic::kMagnetSetpoint, "setpoint");
  CommandLog log;
  auto commands = node->makeReader<msg::MagnetCommandPubSubType>(
      rdds::topic::kMagnetCommand, "stream", [&log](const msg::MagnetCommand& c, const auto&) {
        log.add(c);
      });
  auto status = node->makeReader<msg::MagnetDriveStatusPubSubType>(rdds::topic::kMagnetDriveStatus, "stream");

  // Up and commanding the safe state: at the retract point, not spinning.
  const Vec3 retract(0, 0, 0.28);
  double t0 = seconds();
  while (log.size() < 100 && seconds() - t0 < 20) std::this_thread::sleep_for(20ms);
  ASSERT_GE(log.size(), 100u) << drive.logTail();
  EXPECT_LT((pos(*log.latest()) - retract).norm(), 1e-12);
  EXPECT_EQ(log.latest()->spin_rate(), 0.0);

  auto send = [&](const Vec3& p, double omega) {
    msg::MagnetSetpoint sp;
    sp.header().stamp_ns(rdds::nowNs());
    sp.device_id("capsule");
    rdds::toMsg(p, sp.position());
    rdds::toMsg(Vec3::UnitX(), sp.rotation_axis());
    sp.angular_velocity(omega);
    sp.speed_law(msg::SPEED_LAW_CONSTANT);
    sp.enable(true);
    setpoints->write(sp);
  };
  // 80 mm down at <= 50 mm/s: ~1.9 s. Stream at 50 Hz for 4 s.
  const Vec3 work(0.0, 0.0, 0.2);
  t0 = seconds();
  while (seconds() - t0 < 4.0) {
    send(work, 30.0);
    std::this_thread::sleep_for(20ms);
  }
  auto c = log.latest();
  ASSERT_TRUE(c.has_value());
  EXPECT_LT((pos(*c) - work).norm(), 1e-9) << drive.logTail();
  EXPECT_DOUBLE_EQ(c->spin_rate(), 30.0);
  EXPECT_TRUE(c->enabled());
  // Commands come at the loop rate (1 kHz; loaded machine: at least half), counted by the drive's sequence numbers
  // (what it wrote), not by what this test's best-effort reader kept up with; it must still get a share of them.
  {
    const size_t n0 = log.size();
    const uint64_t seq0 = log.latest()->header().seq();
    const double t1 = seconds();
    while (seconds() - t1 < 1.0) {  // still streaming: the setpoints are the heartbeat
      send(work, 30.0);
      std::this_thread::sleep_for(20ms);
    }
    const double span = seconds() - t1;
    EXPECT_GT(static_cast<double>(log.latest()->header().seq() - seq0) / span, 500.0);
    EXPECT_GT(log.size() - n0, 100u);
  }

  // Into the device's space: rejected, counted, nothing changes.
  send(Vec3(0, 0, 0.01), 30.0);
  for (int k = 0; k < 25; ++k) {
    send(work, 30.0);
    std::this_thread::sleep_for(20ms);
  }
  auto st = status->latest();
  ASSERT_TRUE(st.has_value());
  EXPECT_GE(st->rejected_setpoints(), 1u);
  EXPECT_EQ(st->mode(), msg::DRIVE_RUNNING);
  EXPECT_LT((pos(*log.latest()) - work).norm(), 1e-9);

  // The planner goes silent: watchdog (0.5 s), then the spin brakes (30 rad/s at 500 rad/s^2) and the magnet
  // rises 80 mm (~1.9 s). Bounded wait with scheduling slack.
  const double silent = seconds();
  bool retracted = false;
  double max_z_speed = 0;
  while (seconds() - silent < 8.0) {
    c = log.latest();
    if (c && (pos(*c) - retract).norm() < 1e-12 && c->spin_rate() == 0.0) {
      retracted = true;
      break;
    }
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(retracted) << drive.logTail();
  const double took = seconds() - silent;
  std::printf("retracted and stopped %.2f s after the last setpoint\n", took);
  EXPECT_GT(took, 0.5 + 1.5);  // the watchdog timeout plus the rise at the speed limit
  {
    // Over windows of >= 100 ms of the writes' wall-clock stamps (single ticks jitter on a loaded machine).
    std::lock_guard<std::mutex> lock(log.mutex);
    size_t j = 0;
    for (size_t i = 1; i < log.samples.size(); ++i) {
      const double dt = (log.samples[i].header().stamp_ns() - log.samples[j].header().stamp_ns()) * 1e-9;
      if (dt < 0.1) continue;
      max_z_speed = std::max(max_z_speed, std::abs(log.samples[i].position().z() - log.samples[j].position().z()) / dt);
      j = i;
    }
  }
  EXPECT_LT(max_z_speed, 0.05 * 1.5);  // max_speed, with the stamps' scheduling slack
  EXPECT_GT(max_z_speed, 0.05 * 0.5);  // and it did move
  std::this_thread::sleep_for(300ms);
  st = status->latest();
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->mode(), msg::DRIVE_WATCHDOG) << "drive mode should be watchdog";
  EXPECT_TRUE(st->at_retract());
  EXPECT_EQ(st->watchdog_trips(), 1u);

  // SIGTERM: already safe, so the shutdown completes at once and the last word is the safe state, disabled.
  EXPECT_EQ(drive.stop(), 0) << drive.logTail();
  // Bounded wait: this test's reader keeps every 1 kHz command (MBs; the vector's growth stalls it now and then),
  // so it may still be working through the backlog when the drive has gone.
  const double stopped = seconds();
  while (seconds() - stopped < 5.0) {
    c = log.latest();
    if (c && !c->enabled()) break;
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(c.has_value());
  EXPECT_FALSE(c->enabled()) << [&] {
    std::lock_guard<std::mutex> lock(log.mutex);
    std::string tail;
    for (size_t i = log.samples.size() > 8 ? log.samples.size() - 8 : 0; i < log.samples.size(); ++i)
      tail += "seq " + std::to_string(log.samples[i].header().seq()) + " stamp " +
              std::to_string(log.samples[i].header().stamp_ns()) + " enabled " +
              std::to_string(log.samples[i].enabled()) + "\n";
    return tail;
  }() << drive.logTail(600);
  EXPECT_LT((pos(*c) - retract).norm(), 1e-12);
  commands.reset();
  status.reset();
  setpoints.reset();
  node.reset();
}

// The magnet bench end to end (issue 9 "The bench"): `rotamag-bench --rig magnet --sim-clock` on this test's DDS
// domain starts the plant (plant_magnet.yaml), the motor drive, the optional localization, the field planner and
// rotamag-magnet-scenario, which flies deploy/scenarios/ch4.yaml and writes summary.json. The test reads the
// measured rows and checks the physics with honest margins (not the scenario's own pass/fail, which a scenario
// edit could loosen): the field axis at the device, the sphere's speed against r w, the detour against the
// straight run, the fixed axis perpendicular to the curved path, the lateral law's attraction; and that the
// capsule rows, whose plant is not running, are skipped with the reason.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/service_process.h"

using namespace rotamag::testing;

namespace {

constexpr double kRadius = 6.35e-3;  // deploy/config/devices/rolling_sphere.yaml

const nlohmann::json* row(const nlohmann::json& summary, const std::string& prefix) {
  for (const auto& r : summary["rows"])
    if (r["name"].get<std::string>().rfind(prefix, 0) == 0) return &r;
  return nullptr;
}

}  // namespace

TEST(MagnetBench, Ch4ScenarioEndToEnd) {
  const char* domain = std::getenv("ROTAMAG_DOMAIN_ID");
  ASSERT_NE(domain, nullptr) << "set ROTAMAG_DOMAIN_ID (ctest does)";
  const std::string out = scratchDir("magnet_bench");
  auto env = ddsEnvironment();
  ServiceProcess bench("bench",
                       {binDir() + "/rotamag-bench", "--rig", "magnet", "--sim-clock", "--domain", domain, "--out", out,
                        "--no-colour"},
                       env, out + "/bench.log");
  // ~190 s of model time; the lock-step runs it in 75 s in a busy suite (docs/bench.md "Simulated-clock note":
  // the gate's planner-status stall that took it to 8-12 min is fixed). Bounded: 6 min (ctest's TIMEOUT is 10).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(6);
  while (bench.running() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_FALSE(bench.running()) << "the bench did not finish within 6 min\n" << bench.logTail();
  const int code = bench.stop();
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in.good()) << "no summary.json (exit " << code << ")\n" << bench.logTail();
  const nlohmann::json s = nlohmann::json::parse(in);
  std::printf("%s\n", s.dump(1).substr(0, 400).c_str());

  EXPECT_EQ(s["outcome"], "completed");
  EXPECT_NE(s["poses"].get<std::string>().find("ground truth relayed"), std::string::npos)
      << "the magnet rig has no localization configuration yet: " << s["poses"];

  // The capsule rows name a device and plant that are not running: skipped, saying why.
  const auto* capsule = row(s, "(f)");
  ASSERT_NE(capsule, nullptr);
  ASSERT_TRUE((*capsule)["skipped"].is_string());
  EXPECT_NE((*capsule)["skipped"].get<std::string>().find("capsule1"), std::string::npos);

  auto num = [](const nlohmann::json* r, const char* key) {
    return r && (*r)[key].is_number() ? (*r)[key].get<double>() : std::nan("");
  };
  // (a) relative placement, 1 rad/s; (b) stationary magnet, 0.8 rad/s: eq 5 keeps the field axis within 0.5 deg
  // (issue 9), and the synchronous sphere rolls at r w within 15 % (slip and the force along the motion).
  const auto* a = row(s, "(a)");
  const auto* b = row(s, "(b)");
  ASSERT_TRUE(a && b);
  EXPECT_LT(num(a, "axis_error_max_deg"), 0.5);
  EXPECT_LT(num(b, "axis_error_max_deg"), 0.5);
  EXPECT_NEAR(num(a, "mean_speed"), kRadius * 1.0, 0.15 * kRadius * 1.0);
  EXPECT_NEAR(num(b, "mean_speed"), kRadius * 0.8, 0.15 * kRadius * 0.8);
  // The magnet stayed put in (b) while the sphere passed under it.
  EXPECT_LT(num(b, "magnet_travel"), 1e-3);
  EXPECT_GT(num(b, "device_travel"), 0.08);

  // (c) the detour: the magnet rose ~60 mm, the field axis held, the speed within 30 % of the straight run.
  const auto* straight = row(s, "(c) detour, straight");
  const auto* detour = row(s, "(c) detour, up");
  ASSERT_TRUE(straight && detour);
  const double rise = (*detour)["magnet_z_range"][1].get<double>() - (*detour)["magnet_z_range"][0].get<double>();
  EXPECT_NEAR(rise, 0.060, 0.005);
  EXPECT_LT(num(straight, "axis_error_max_deg"), 0.5);
  EXPECT_LT(num(detour, "axis_error_max_deg"), 0.5);
  EXPECT_NEAR(num(detour, "mean_speed"), num(straight, "mean_speed"), 0.3 * num(straight, "mean_speed"));

  // (d) the fixed actuator axis along the curved path: the sphere traversed the arc and the field axis the magnet
  // made at it stayed on the commanded w_h within 2 deg on average. (Its maximum, ~6 deg while the magnet travels
  // to a moving eq 13 solution, and the perpendicularity to the path, which includes the path follower's steering
  // on the open floor, are above the 2 deg: the table shows them as FAIL; docs/bench.md.)
  const auto* fixed = row(s, "(d)");
  ASSERT_TRUE(fixed);
  EXPECT_LT(num(fixed, "axis_error_mean_deg"), 2.0);
  EXPECT_LT(num(fixed, "perpendicular_mean_deg"), 10.0);
  EXPECT_GT(num(fixed, "device_travel"), 0.025);  // the arc is 30.5 mm

  // (e) ch.5: the law at K_hat/K = 0.9 attracts at most half as much as the synchronous constant spin; at the same
  // mean rate as the constant spin (K_hat/K = 0.29) it rolls at the constant spin's speed within 30 %.
  const auto* constant = row(s, "(e) constant");
  const auto* law_same = row(s, "(e) lateral law, mean 1.5");
  const auto* law_near = row(s, "(e) lateral law, mean 4.6");
  ASSERT_TRUE(constant && law_same && law_near);
  EXPECT_GT(num(constant, "force_toward"), 0);
  EXPECT_LT(num(law_near, "force_toward"), 0.5 * num(constant, "force_toward"));
  EXPECT_NEAR(num(law_same, "mean_speed"), num(constant, "mean_speed"), 0.3 * num(constant, "mean_speed"));
  EXPECT_TRUE(std::filesystem::exists(out + "/bench.png"));
  std::printf("exit code %d\n", code);
}

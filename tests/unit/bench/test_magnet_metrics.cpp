// The magnet bench's numbers on synthetic recordings with answers worked out by hand: the field axis the magnet
// makes at the device (seed ch.4 eq 6 with eq 24, H^-1 = (3 p p^T - 2 I)/2), its error against the commanded
// w_h, the path perpendicularity, the force averages, speeds and the bounds between rows.
#include <gtest/gtest.h>

#include <cmath>

#include "rotamag/bench/magnet_metrics.h"
#include "rotamag/bench/magnet_figure.h"
#include "rotamag/bench/magnet_report.h"

using namespace rotamag;
using namespace rotamag::bench;

namespace {

constexpr double kDeg = kPi / 180.0;

// A sphere rolling +x at `speed` for `seconds` from x = 0 at 100 Hz, the magnet 150 mm above it spinning about
// `spin_axis` at 1 rad/s, the planner commanding w_h = +y; force `force(k)` at sample k.
template <class Force>
MagnetRecording rolling(double speed, double seconds, const Vec3& spin_axis, Force force, double t0 = 0,
                        const Vec3& magnet_offset = Vec3(0, 0, 0.15)) {
  MagnetRecording rec;
  const int n = static_cast<int>(seconds * 100);
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + k * 0.01;
    DeviceTruthSample d;
    d.t = t;
    d.device_id = "sphere1";
    d.position = Vec3(speed * (t - t0), 0, 0.00635);
    d.velocity = Vec3(speed, 0, 0);
    d.force = force(k);
    rec.truth.push_back(d);
    MagnetStateSample m;
    m.t = t;
    m.position = d.position + magnet_offset;
    m.spin_axis = spin_axis;
    m.spin_rate = 1.0;
    rec.magnet.push_back(m);
    if (k % 2 == 0) {
      MagnetStatusSample s;
      s.t = t;
      s.active = true;
      s.field_axis = Vec3::UnitY();
      s.spin_rate = 1.0;
      rec.planner.push_back(s);
    }
  }
  return rec;
}

MagnetScenario oneRow(const std::string& yaml_task, const std::string& expect = "") {
  return parseMagnetScenario("segments:\n  - name: s\n    duration: 10\n    task: " + yaml_task +
                             "\n    rows: [{name: r, window: [0, 10]" + (expect.empty() ? "" : ", expect: " + expect) + "}]\n");
}

const std::string kRoll = "{placement: relative, direction: [1, 0, 0], offset_mm: [0, 0, -150], spin_rate: 1}";

}  // namespace

// Radial position: the field turns about -w_a (ch.4 sec. III: "parallel ... although in the opposite direction");
// axial: about +w_a; 45 degrees in the x-z plane with w_a = x: H^-1 x = (-1/4, 0, 3/4), i.e. 18.43 deg from z.
TEST(MagnetMetrics, FieldAxisOfKnownConfigurations) {
  const Vec3 magnet(0, 0, 0);
  EXPECT_NEAR((fieldAxisAtDevice(magnet, Vec3::UnitX(), 1.0, Vec3(0, 0, -0.15)) + Vec3::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((fieldAxisAtDevice(magnet, Vec3::UnitX(), 1.0, Vec3(0.1, 0, 0)) - Vec3::UnitX()).norm(), 0, 1e-12);
  const Vec3 w = fieldAxisAtDevice(magnet, Vec3::UnitX(), 2.0, Vec3(0.1, 0, 0.1));
  EXPECT_NEAR((w - Vec3(-1, 0, 3).normalized()).norm(), 0, 1e-12);
  EXPECT_NEAR(axisAngleDeg(w, Vec3::UnitZ()), std::atan(1.0 / 3.0) / kDeg, 1e-9);  // 18.4349 deg
  // A negative spin rate turns the field the other way; no spin, no axis.
  EXPECT_NEAR((fieldAxisAtDevice(magnet, Vec3::UnitX(), -1.0, Vec3(0.1, 0, 0.1)) + w).norm(), 0, 1e-12);
  EXPECT_TRUE(fieldAxisAtDevice(magnet, Vec3::UnitX(), 0.0, Vec3(0.1, 0, 0.1)).isZero(0));
  EXPECT_TRUE(std::isnan(axisAngleDeg(Vec3::Zero(), Vec3::UnitX())));
}

// Rolling +x under the magnet (radial): w_a = -y gives w_h = +y exactly; a spin axis tilted by d toward z gives
// H^-1 w_a = (0, cos d, sin d / 2), i.e. an error of atan(tan(d) / 2) = 5.038 deg at d = 10 deg.
TEST(MagnetMetrics, AxisErrorAgainstTheCommandedAxis) {
  const auto zero = [](int) { return Vec3::Zero(); };
  {
    const MagnetScenario sc = oneRow(kRoll, "{axis_error_deg: 0.5}");
    const auto rows = magnetRowMetrics(sc, rolling(5e-3, 10, -Vec3::UnitY(), zero), {""}, {Vec3(0, 0, 0.00635)});
    ASSERT_EQ(rows.size(), 1u);
    ASSERT_TRUE(rows[0].axis_error_max_deg.has_value());
    EXPECT_NEAR(*rows[0].axis_error_max_deg, 0, 1e-6);
    EXPECT_TRUE(rows[0].pass && *rows[0].pass);
  }
  {
    const double d = 10 * kDeg;
    const MagnetScenario sc = oneRow(kRoll, "{axis_error_deg: 0.5}");
    const auto rows = magnetRowMetrics(sc, rolling(5e-3, 10, Vec3(0, -std::cos(d), std::sin(d)), zero), {""}, {Vec3::Zero()});
    const double expected = std::atan(std::tan(d) / 2) / kDeg;
    EXPECT_NEAR(expected, 5.0384, 1e-4);
    EXPECT_NEAR(*rows[0].axis_error_mean_deg, expected, 1e-9);
    EXPECT_NEAR(*rows[0].axis_error_max_deg, expected, 1e-9);
    ASSERT_TRUE(rows[0].pass.has_value());
    EXPECT_FALSE(*rows[0].pass);
    EXPECT_NE(rows[0].failure.find("axis error 5.04 deg > 0.50"), std::string::npos) << rows[0].failure;
  }
}

// Speeds, travel and the mean forces: the force is (2, 0, 4) mN on even samples and zero on odd ones, so the mean
// is (1, 0, 2) mN; along the motion (+x) 1 mN, toward the magnet straight above 2 mN.
TEST(MagnetMetrics, ForceAveragesAndSpeed) {
  const auto alternating = [](int k) { return k % 2 == 0 ? Vec3(2e-3, 0, 4e-3) : Vec3::Zero(); };
  MagnetScenario sc = oneRow(kRoll);
  // A window of 0..9.99 s: 999 samples, even count, so the mean is exactly half the even samples' force.
  sc.segments[0].rows[0].to = 9.985;
  const auto rows = magnetRowMetrics(sc, rolling(5e-3, 10, -Vec3::UnitY(), alternating), {""}, {Vec3::Zero()});
  const auto& m = rows[0];
  EXPECT_EQ(m.samples, 999u);  // t = 0.00 .. 9.98
  EXPECT_NEAR(m.mean_speed, 5e-3, 1e-9);
  EXPECT_NEAR(m.device_travel, 5e-3 * 9.98, 1e-9);
  EXPECT_NEAR((m.mean_velocity - Vec3(5e-3, 0, 0)).norm(), 0, 1e-9);
  // 999 samples: 500 even ones.
  EXPECT_NEAR(m.force_along, 2e-3 * 500.0 / 999.0, 1e-12);
  EXPECT_NEAR(m.force_toward, 4e-3 * 500.0 / 999.0, 1e-12);
  EXPECT_NEAR(m.force_mean.x(), 2e-3 * 500.0 / 999.0, 1e-12);
  EXPECT_NEAR(m.spin_rate_mean, 1.0, 1e-12);
  EXPECT_NEAR(m.spin_rate_commanded, 1.0, 1e-12);
  EXPECT_NEAR((m.magnet_start - Vec3(0, 0, 0.15635)).norm(), 0, 1e-12);
  EXPECT_FALSE(m.pass.has_value());  // no bounds
  // The magnet 150 mm to the side (+y) instead: the same force has no component toward it.
  const auto side = magnetRowMetrics(sc, rolling(5e-3, 10, -Vec3::UnitY(), alternating, 0, Vec3(0, 0.15, 0)), {""}, {Vec3::Zero()});
  EXPECT_NEAR(side[0].force_toward, 0, 1e-15);
}

// A fixed-axis row along a straight path (+x): the field axis +y is perpendicular to it; a spin axis turned by
// d in the x-y plane (w_a = -(sin d, cos d, 0), radial) makes w_h = (sin d, cos d, 0): d off perpendicular.
TEST(MagnetMetrics, PerpendicularityToThePath) {
  const std::string task =
      "{placement: fixed_axis, actuator_axis: [-0.71, 0, 0.71], distance_mm: 150, path_mm: [[0, 0, 0], [100, 0, 0]], spin_rate: 1}";
  const double d = 1.5 * kDeg;
  const MagnetScenario sc = oneRow(task, "{perpendicular_deg: 2.0, end_within_mm: 5}");
  const auto rows = magnetRowMetrics(sc, rolling(5e-3, 10, -Vec3(std::sin(d), std::cos(d), 0), [](int) { return Vec3::Zero(); }),
                                     {""}, {Vec3(0, 0, 0.00635)});
  ASSERT_TRUE(rows[0].perpendicular_max_deg.has_value());
  EXPECT_NEAR(*rows[0].perpendicular_max_deg, 1.5, 1e-9);
  EXPECT_NEAR(*rows[0].perpendicular_mean_deg, 1.5, 1e-9);
  // It ended 50 mm before the path's end (100 mm): the end bound fails, the perpendicularity holds.
  ASSERT_TRUE(rows[0].pass.has_value());
  EXPECT_FALSE(*rows[0].pass);
  EXPECT_EQ(rows[0].failure.find("perpendicular"), std::string::npos) << rows[0].failure;
  EXPECT_NE(rows[0].failure.find("ended 50.0 mm from the path's end"), std::string::npos) << rows[0].failure;
  EXPECT_NEAR((pathTangentAt({Vec3::Zero(), Vec3(1, 0, 0), Vec3(1, 1, 0)}, Vec3(1.1, 0.6, 0)) - Vec3::UnitY()).norm(), 0, 1e-12);
}

// Bounds between rows (windows [1, 9] s of each 10 s segment, clear of the neighbours' samples): the speed within
// 30 % of a reference row, the attraction at most half of it; a skipped row
// says why, and a bound against it fails rather than passing silently.
TEST(MagnetMetrics, BoundsBetweenRowsAndSkippedRows) {
  const MagnetScenario sc = parseMagnetScenario(
      "segments:\n"
      "  - {name: a, duration: 10, task: " + kRoll + ", rows: [{name: ref, window: [1, 9]}]}\n"
      "  - {name: b, duration: 10, task: " + kRoll + ", rows: [{name: slow, window: [1, 9], expect: {speed_vs: ref, speed_tolerance: 0.3}}]}\n"
      "  - {name: c, duration: 10, task: " + kRoll + ", rows: [{name: weak, window: [1, 9], expect: {attraction_vs: ref, attraction_ratio: 0.5}}]}\n"
      "  - {name: d, duration: 10, task: " + kRoll + ", rows: [{name: against_skipped, window: [1, 9], expect: {speed_vs: gone}}]}\n"
      "  - {name: e, duration: 10, task: " + kRoll + ", rows: [{name: gone, window: [1, 9]}]}\n");
  MagnetRecording rec = rolling(5e-3, 10, -Vec3::UnitY(), [](int) { return Vec3(0, 0, 2e-3); }, 0);
  const MagnetRecording slow = rolling(3.4e-3, 10, -Vec3::UnitY(), [](int) { return Vec3(0, 0, 2e-3); }, 10.005);  // -32 %
  const MagnetRecording weak = rolling(5e-3, 10, -Vec3::UnitY(), [](int) { return Vec3(0, 0, 0.9e-3); }, 20.005);   // 0.45 x
  const MagnetRecording other = rolling(5e-3, 10, -Vec3::UnitY(), [](int) { return Vec3::Zero(); }, 30.005);
  for (const MagnetRecording* r : {&slow, &weak, &other}) {
    rec.truth.insert(rec.truth.end(), r->truth.begin(), r->truth.end());
    rec.magnet.insert(rec.magnet.end(), r->magnet.begin(), r->magnet.end());
    rec.planner.insert(rec.planner.end(), r->planner.begin(), r->planner.end());
  }
  const std::vector<std::string> skipped = {"", "", "", "", "device capsule1 not in the running plant"};
  const auto rows = magnetRowMetrics(sc, rec, skipped, std::vector<Vec3>(5, Vec3::Zero()));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_NEAR(rows[0].force_toward, 2e-3, 1e-12);
  ASSERT_TRUE(rows[1].pass.has_value());
  EXPECT_FALSE(*rows[1].pass);
  EXPECT_NE(rows[1].failure.find("speed -32 % vs 'ref'"), std::string::npos) << rows[1].failure;
  ASSERT_TRUE(rows[2].pass.has_value());
  EXPECT_TRUE(*rows[2].pass) << rows[2].failure;
  EXPECT_NEAR(rows[2].force_toward / rows[0].force_toward, 0.45, 1e-9);
  ASSERT_TRUE(rows[3].pass.has_value());
  EXPECT_FALSE(*rows[3].pass);
  EXPECT_NE(rows[3].failure.find("reference row 'gone' not measured"), std::string::npos);
  EXPECT_EQ(rows[4].skipped, "device capsule1 not in the running plant");
  EXPECT_FALSE(allMagnetRowsPassed(rows));
  // The table and the JSON carry the same.
  const std::string table = formatMagnetTable(rows);
  EXPECT_NE(table.find("skipped: device capsule1 not in the running plant"), std::string::npos);
  EXPECT_NE(table.find("FAIL: speed -32 %"), std::string::npos);
  const auto j = magnetSummaryJson(sc, MagnetRunInfo{}, rows);
  EXPECT_EQ(j["rows"][4]["skipped"], "device capsule1 not in the running plant");
  EXPECT_EQ(j["all_passed"], false);
  EXPECT_NEAR(j["rows"][0]["mean_speed"].get<double>(), 5e-3, 1e-9);
}

// The picture: one panel per row; the device's path drawn in its colour, a skipped row's panel without it.
TEST(MagnetFigure, PanelsShowTheDevicePath) {
  const MagnetScenario sc = parseMagnetScenario(
      "segments:\n"
      "  - {name: a, duration: 10, task: " + kRoll + ", rows: [{name: roll, window: [1, 9]}]}\n"
      "  - {name: b, duration: 10, task: " + kRoll + ", rows: [{name: gone, window: [1, 9]}]}\n");
  const MagnetRecording rec = rolling(5e-3, 10, -Vec3::UnitY(), [](int) { return Vec3::Zero(); });
  const auto rows = magnetRowMetrics(sc, rec, {"", "device capsule1 not in the running plant"}, {Vec3::Zero(), Vec3::Zero()});
  const cv::Mat img = renderMagnetFigure(sc, rec, rows, {Vec3::Zero(), Vec3::Zero()});
  ASSERT_FALSE(img.empty());
  auto countDevicePixels = [&](int x0, int x1) {
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = x0; x < x1; ++x) {
        const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
        if (std::abs(p[0] - 170) < 8 && std::abs(p[1] - 90) < 8 && std::abs(p[2] - 20) < 8) ++n;
      }
    return n;
  };
  const int panel = img.cols / 3;
  EXPECT_GT(countDevicePixels(0, panel), 200);          // the 40 mm roll, 2 px wide
  EXPECT_LT(countDevicePixels(panel, 2 * panel), 40);   // skipped: at most the legend's swatch... none drawn
}

// A '|' in a row's name (e.g. "|p| = 150 mm") is escaped, so the Markdown row keeps its 11 cells.
TEST(MagnetReport, PipesInCellsAreEscaped) {
  MagnetRowMetrics m;
  m.name = "(d) |p| = 150 mm";
  m.skipped = "no plant";
  const std::string t = formatMagnetTable({m});
  EXPECT_NE(t.find("(d) \\|p\\| = 150 mm"), std::string::npos) << t;
  const std::string last = t.substr(t.rfind("\n", t.size() - 2) + 1);
  int cells = 0;
  for (std::size_t i = 0; i < last.size(); ++i)
    if (last[i] == '|' && (i == 0 || last[i - 1] != '\\')) ++cells;
  EXPECT_EQ(cells, 12) << last;  // 11 cells between 12 unescaped bars
}

// "rotamag calibrate dipole" (services/cli/dipole_calibration.h): a known moment recovered from noisy synthetic
// samples written as CSV (vector and the seed's axial scalar form, ch.4 sec. III), the written YAML accepted
// by the plant's field_sources reader, malformed CSV rejected naming the line, and the binary end to end.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_process.h"
#include "dipole_calibration.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/plant/plant_config.h"

namespace rotamag {
namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

// Samples of B = mu0 H(m, p) + N(0, sigma^2) per component at 40-140 mm in random directions, columns shuffled.
std::string vectorCsv(const Vec3& m, int n, double sigma, unsigned seed) {
  std::mt19937 g(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> r(0.04, 0.14);
  std::ostringstream os;
  os << std::setprecision(17) << "# synthetic samples\nbx, x, by, y, bz, z\n";
  for (int i = 0; i < n; ++i) {
    const Vec3 p = r(g) * randomUnit(g);
    const Vec3 b = magnet::dipoleFieldB(m, p) + Vec3(noise(g), noise(g), noise(g));
    os << b.x() << "," << p.x() << "," << b.y() << "," << p.y() << "," << b.z() << "," << p.z() << "\n";
  }
  return os.str();
}

DipoleSamples parse(const std::string& csv) {
  std::istringstream is(csv);
  return parseDipoleSamplesCsv(is, "samples.csv");
}

TEST(DipoleCalibration, RecoversAKnownMomentFromNoisyVectorSamples) {
  const Vec3 m_true(3.1, -7.4, 9.6);  // |m| = 12.51 A m^2
  // Exact samples: recovered to rounding.
  const DipoleCalibration exact = calibrateDipole(parse(vectorCsv(m_true, 50, 0.0, 1)));
  EXPECT_LT((exact.moment - m_true).norm(), 1e-9 * m_true.norm());
  EXPECT_NEAR(exact.r_squared, 1.0, 1e-12);
  EXPECT_LT(exact.residual_rms, 1e-15);
  // 20 µT per component (the seed's Hall sensors: 25 V/T), 2000 samples.
  const double sigma = 2e-5;
  const std::string path = test::scratchPath("vector.csv");
  std::ofstream(path) << vectorCsv(m_true, 2000, sigma, 2);
  const DipoleSamples s = loadDipoleSamplesCsv(path);
  std::remove(path.c_str());
  ASSERT_EQ(s.form, DipoleSamples::Form::kVector);
  ASSERT_EQ(s.size(), 2000u);
  const DipoleCalibration c = calibrateDipole(s);
  EXPECT_LT((c.moment - m_true).norm(), 0.05) << c.moment.transpose();
  EXPECT_NEAR(c.magnitude, m_true.norm(), 0.05);
  EXPECT_TRUE(c.direction_known);
  EXPECT_LT((c.direction - m_true.normalized()).norm(), 5e-3);
  EXPECT_GT(c.r_squared, 0.99);
  // The vector residual of pure noise: RMS = sigma sqrt(3) (3 dof lost to the fit of 6000 values).
  EXPECT_NEAR(c.residual_rms, sigma * std::sqrt(3.0), 0.05 * sigma * std::sqrt(3.0));
  // With the direction known (given reversed: the fit flips it back).
  DipoleCalibrationOptions o;
  o.direction = -2.0 * m_true.normalized();
  const DipoleCalibration d = calibrateDipole(s, o);
  EXPECT_NEAR(d.magnitude, m_true.norm(), 0.05);
  EXPECT_LT((d.direction - m_true.normalized()).norm(), 1e-12);
  EXPECT_NE(dipoleCalibrationReport(c).find("R^2"), std::string::npos);
}

TEST(DipoleCalibration, SeedAxialProtocolScalarSamples) {
  // Seed ch.4 sec. III: 100 samples per mm, 30-140 mm from the centre on the spin axis (m ⟂ the line), -> 12.7.
  std::mt19937 g(3);
  std::normal_distribution<double> noise(0.0, 2e-5);
  std::ostringstream os;
  os << std::setprecision(17) << "r,b\n";
  const Vec3 m(12.7, 0, 0);
  for (int i = 0; i <= 11000; ++i) {
    const Vec3 p(0, 0, 0.030 + i * 1e-5);
    os << p.z() << "," << std::abs(magnet::dipoleFieldB(m, p).norm() + noise(g)) << "\n";
  }
  const DipoleSamples s = parse(os.str());
  ASSERT_EQ(s.form, DipoleSamples::Form::kLine);
  ASSERT_EQ(s.size(), 11001u);
  const DipoleCalibration c = calibrateDipole(s);
  EXPECT_NEAR(c.magnitude, 12.7, 0.01);
  EXPECT_GT(c.r_squared, 0.999);  // the seed's R^2 = 0.999
  EXPECT_NEAR(c.residual_rms, 2e-5, 2e-6);
  EXPECT_FALSE(c.direction_known);
  EXPECT_EQ(dipoleCalibrationYaml(c, "s.csv").find("\nmoment_direction:"), std::string::npos);
  // Read as if taken along the moment (|B| twice as large there), the same data give half the moment.
  DipoleCalibrationOptions along;
  along.line = DipoleLine::kAlongMoment;
  EXPECT_NEAR(calibrateDipole(s, along).magnitude, 6.35, 0.01);
}

TEST(DipoleCalibration, WrittenYamlIsAPlantFieldSource) {
  const Vec3 m_true(0.5, 12.6, -1.2);
  DipoleCalibration c = calibrateDipole(parse(vectorCsv(m_true, 200, 1e-5, 4)));
  const std::string cal = test::scratchPath("dipole.yaml");
  saveDipoleCalibration(c, cal, "samples.csv");
  const YAML::Node y = YAML::LoadFile(cal);
  ASSERT_TRUE(y.IsMap());
  ASSERT_EQ(y.size(), 2u);
  EXPECT_NEAR(y["moment"].as<double>(), c.magnitude, 1e-8 * c.magnitude);
  // Merge into a rotating_dipole entry of a plant file and load it with the plant's reader (rejects unknown keys).
  YAML::Node entry = YAML::Clone(y);
  entry["type"] = "rotating_dipole";
  entry["position"] = std::vector<double>{0, 0, 0.15};
  YAML::Node plant;
  plant["field_sources"].push_back(entry);
  YAML::Node dev;
  dev["file"] = std::string(ROTAMAG_TEST_SOURCE_DIR) + "/deploy/config/devices/rolling_sphere.yaml";
  dev["initial_position"] = std::vector<double>{0, 0, 6.35e-3};
  plant["devices"].push_back(dev);
  const std::string plant_path = test::scratchPath("plant.yaml");
  std::ofstream(plant_path) << plant;
  const plant::PlantConfig pc = plant::loadPlantConfig(plant_path);
  std::remove(cal.c_str());
  std::remove(plant_path.c_str());
  ASSERT_EQ(pc.field_sources.size(), 1u);
  EXPECT_NEAR(pc.field_sources[0].magnet.moment, m_true.norm(), 0.01);
  EXPECT_LT((pc.field_sources[0].magnet.moment_direction.normalized() - m_true.normalized()).norm(), 1e-3);
}

void expectBadCsv(const std::string& csv, const std::string& where, const std::string& what) {
  try {
    parse(csv);
    ADD_FAILURE() << "accepted:\n" << csv;
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(DipoleCalibration, MalformedCsvIsRejectedNamingTheLine) {
  const std::string head = "# hand-written\nx,y,z,bx,by,bz\n0.05,0,0,2.0e-2,0,0\n\n0.06,0,0,1.2e-2,0,0\n";
  EXPECT_EQ(parse(head).size(), 2u);  // comment and blank lines skipped
  expectBadCsv(head + "0.07,0,0,abc,0,0\n", "samples.csv:6:", "column 'bx'");
  expectBadCsv(head + "0.07,0,0,1e-3,0\n", "samples.csv:6:", "expected 6 values, got 5");
  expectBadCsv(head + "0.07,0,0,1e-3,0,0,\n", "samples.csv:6:", "expected 6 values, got 7");
  expectBadCsv(head + "0.07,0,0,nan,0,0\n", "samples.csv:6:", "not a finite number");
  expectBadCsv(head + "0.07,0,0,1e999,0,0\n", "samples.csv:6:", "not a finite number");
  expectBadCsv(head + "0.07,,0,1e-3,0,0\n", "samples.csv:6:", "column 'y'");
  expectBadCsv(head + "0,0,0,1e-3,0,0\n", "samples.csv:6:", "magnet centre");
  expectBadCsv(head + "0.07 0 0 1e-3 0 0\n", "samples.csv:6:", "expected 6 values, got 1");
  expectBadCsv("x,y,z,bx,by\n0.05,0,0,1,0\n", "samples.csv:1:", "missing column 'bz'");
  expectBadCsv("x,y,z,bx,by,bz,t\n", "samples.csv:1:", "unknown column 't'");
  expectBadCsv("x,y,z,bx,by,bz,x\n", "samples.csv:1:", "appears twice");
  expectBadCsv("0.05,0.01,0.02,1e-3,2e-3,3e-3\n", "samples.csv:1:", "header must name x,y,z,bx,by,bz or r,b");
  expectBadCsv("r,b\n0.05,1e-3\n0,1e-3\n", "samples.csv:3:", "'r' must be > 0");
  expectBadCsv("r,b\n0.05,1e-3\n0.06,-1e-3\n", "samples.csv:3:", "'b' is a magnitude");
  expectBadCsv("# only a comment\n", "samples.csv", "no header row");
  expectBadCsv("x,y,z,bx,by,bz\n0.05,0,0,1e-3,0,0\n", "samples.csv", "at least 2 samples");
}

TEST(DipoleCalibration, RotamagBinaryCalibratesAndRejects) {
  if (!test::cliAvailable()) GTEST_SKIP() << "rotamag binary not built";
  const Vec3 m_true(12.7, 0, 0);
  const std::string csv = test::scratchPath("cli.csv"), out = test::scratchPath("cli.yaml");
  std::ofstream(csv) << vectorCsv(m_true, 300, 1e-5, 5);
  const test::CliRun ok = test::runCli("calibrate dipole --samples '" + csv + "' --out '" + out + "'", "");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("|m|"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("R^2"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("residual"), std::string::npos) << ok.out;
  const YAML::Node y = YAML::LoadFile(out);
  EXPECT_NEAR(y["moment"].as<double>(), 12.7, 0.02);
  EXPECT_NEAR(y["moment_direction"][0].as<double>(), 1.0, 1e-3);
  // --direction with scalar samples goes into the YAML.
  std::ofstream(csv) << "r,b\n0.05,2.032e-2\n0.1,2.54e-3\n";
  const test::CliRun line = test::runCli("calibrate dipole --samples '" + csv + "' --out '" + out + "' --direction 0,0,2", "");
  EXPECT_EQ(line.exit_code, 0) << line.err;
  const YAML::Node yl = YAML::LoadFile(out);
  EXPECT_NEAR(yl["moment"].as<double>(), 25.4, 0.01);  // mu0 m / (4 pi r^3) = 2.54e-3 T at 0.1 m: 25.4 A m^2
  EXPECT_NEAR(yl["moment_direction"][2].as<double>(), 1.0, 1e-12);
  std::ofstream(csv) << "x,y,z,bx,by,bz\n0.05,0,0,1e-3,0,0\n0.06,0,0,1e-3,0,oops\n";
  const test::CliRun bad = test::runCli("calibrate dipole --samples '" + csv + "'", "");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find(csv + ":3:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("column 'bz'"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
  std::remove(csv.c_str());
  std::remove(out.c_str());
}

}  // namespace
}  // namespace rotamag

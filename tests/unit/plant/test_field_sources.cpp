// The plant's applied field comes from its field sources (plant.yaml `field_sources:`, default the coils): the coils
// as before (exactly), a static rotating-dipole source exerting the closed-form dipole field, force (seed ch.4 eqs 3,
// 21) and torque on a device, and the config reader's checks.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "plant_test_util.h"

namespace rotamag::plant {
namespace {

// Seed ch.4 eq 3 and eq 21 written out (B = mu0 h).
Vec3 eq3B(const Vec3& m_a, const Vec3& p) {
  const Vec3 u = p.normalized();
  return kMu0 * (3.0 * u * u.transpose() - Mat3::Identity()) * m_a / (4.0 * kPi * std::pow(p.norm(), 3));
}
Vec3 eq21Force(const Vec3& m_a, const Vec3& m_d, const Vec3& p) {
  const Vec3 u = p.normalized();
  const Mat3 Z = Mat3::Identity() - 5.0 * u * u.transpose();
  return 3.0 * kMu0 / (4.0 * kPi * std::pow(p.norm(), 4)) *
         (u * m_d.transpose() + m_d * u.transpose() + m_d.dot(u) * Z) * m_a;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

FieldSourceConfig staticDipole() {
  FieldSourceConfig f;
  f.kind = FieldSourceConfig::Kind::kRotatingDipole;
  f.magnet.moment = 12.6;                       // ch.5's actuator magnet
  f.magnet.moment_direction = Vec3::UnitZ();
  f.magnet.spin_axis = Vec3::UnitX();
  f.state.position = Vec3(0.02, -0.01, 0.07);   // ~7 cm from the swimmer (ch.4 works at >= 36 mm)
  f.state.orientation = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 1, 0).normalized()));
  f.state.spin_angle = 1.1;
  return f;
}

// Evaluates the right-hand side once at the initial state with the given coil currents in the state vector.
struct Evaluated {
  std::vector<double> y, ydot;
  PlantWorkspace ws;
};
// State layout: y[0..2] currents, device 0 at 3: position y[3..5], quaternion (w, x, y, z) y[6..9].
Evaluated evaluate(const PlantModel& model, const Vec3& currents) {
  Evaluated e{std::vector<double>(model.stateSize()), std::vector<double>(model.stateSize()), model.makeWorkspace()};
  model.initialState(e.y.data());
  for (int c = 0; c < 3; ++c) e.y[c] = currents[c];
  PlantInputs in;
  model.derivative(0.0, e.y.data(), in, e.ws, e.ydot.data());
  return e;
}

TEST(PlantFieldSources, DefaultIsTheCoilsWithTodaysNumbers) {
  const PlantConfig cfg = testing::seedPlant(Vec3(1, 0.3, 0.2).normalized(), 0.4);
  ASSERT_EQ(cfg.field_sources.size(), 1u);
  EXPECT_EQ(cfg.field_sources[0].kind, FieldSourceConfig::Kind::kCoils);
  const PlantModel model(cfg);
  const Vec3 currents(1.5, -0.7, 2.0);
  const Evaluated e = evaluate(model, currents);
  const DeviceOutputs& o = e.ws.devices[0];
  const FieldSample ref = model.coils().field(currents, o.magnet_position);
  EXPECT_TRUE(o.field == ref.b);
  const Mat3 R = Quat(e.y[6], e.y[7], e.y[8], e.y[9]).normalized().toRotationMatrix();
  const Vec3 m_w = R * model.device(0).dynamics().dipole;
  EXPECT_TRUE(o.magnetic_force == Vec3(ref.grad.transpose() * m_w));
  EXPECT_TRUE(o.magnetic_torque == m_w.cross(ref.b));
}

TEST(PlantFieldSources, StaticDipoleAloneExertsTheDipolesForceAndTorque) {
  PlantConfig cfg = testing::seedPlant(Vec3(0.2, 1.0, -0.3).normalized(), 0.8);
  cfg.devices[0].initial_position = Vec3(0.004, 0.003, -0.002);
  cfg.field_sources = {staticDipole()};  // no coils: the currents apply no field
  const PlantModel model(cfg);
  const Evaluated e = evaluate(model, Vec3(3.0, -2.0, 1.0));
  const DeviceOutputs& o = e.ws.devices[0];

  const field::RotatingDipoleSource src(cfg.field_sources[0].magnet, cfg.field_sources[0].state);
  const Mat3 R = Quat(e.y[6], e.y[7], e.y[8], e.y[9]).normalized().toRotationMatrix();
  const device::BodyDynamics& d = model.device(0).dynamics();
  const Vec3 pm = cfg.devices[0].initial_position + R * d.magnet_offset;
  const Vec3 m_d = R * d.dipole;
  const Vec3 rel = pm - cfg.field_sources[0].state.position;
  const Vec3 b = eq3B(src.moment(), rel);
  const Vec3 f = eq21Force(src.moment(), m_d, rel);
  EXPECT_LT((o.magnet_position - pm).norm(), 1e-15);
  EXPECT_LT((o.field - b).norm(), 1e-13 * b.norm());
  EXPECT_LT((o.magnetic_force - f).norm(), 1e-12 * f.norm());
  EXPECT_LT((o.magnetic_torque - m_d.cross(b)).norm(), 1e-13 * m_d.norm() * b.norm());
  EXPECT_GT(b.norm(), 1e-3);  // mT-scale at 7 cm: the check is not vacuous
  EXPECT_GT(f.norm(), 1e-5);  // tens of uN

  // The dynamics take that wrench: [v; omega]_h = mobility6 [f + W; tau + k x f + c x W]_h.
  Vec6 wrench_h;
  wrench_h.head<3>() = R.transpose() * (f + d.net_weight);
  wrench_h.tail<3>() = R.transpose() * (m_d.cross(b) + (R * d.magnet_offset).cross(f) + (R * d.com_offset).cross(d.net_weight));
  const Vec6 twist = d.mobility6 * wrench_h;
  EXPECT_LT((o.velocity - R * twist.head<3>()).norm(), 1e-9 * o.velocity.norm());
  EXPECT_LT((o.angular_velocity - R * twist.tail<3>()).norm(), 1e-9 * o.angular_velocity.norm());
}

TEST(PlantFieldSources, CoilsAndDipoleAdd) {
  PlantConfig cfg = testing::seedPlant();
  cfg.field_sources = {FieldSourceConfig{}, staticDipole()};
  const PlantModel model(cfg);
  const Vec3 currents(1.0, 2.0, -1.0);
  const Evaluated e = evaluate(model, currents);
  const DeviceOutputs& o = e.ws.devices[0];
  const field::RotatingDipoleSource src(cfg.field_sources[1].magnet, cfg.field_sources[1].state);
  const Vec3 ref = model.coils().field(currents, o.magnet_position).b + src.sample(o.magnet_position).b;
  EXPECT_LT((o.field - ref).norm(), 1e-15 * ref.norm());
}

TEST(PlantFieldSources, YamlRotatingDipoleIsReadAndChecked) {
  const std::string dev = configPath("devices/swimmer.yaml");
  const std::string head = "coils: " + configPath("coils.yaml") + "\ndevices: [{file: " + dev + "}]\n";
  const std::string ok = writeTemp("plant_dipole.yaml", head +
                                                           "field_sources:\n"
                                                           "  - type: coils\n"
                                                           "  - type: rotating_dipole\n"
                                                           "    moment: 12.6\n"
                                                           "    moment_direction: [0, 1, 0]\n"
                                                           "    spin_axis: [0, 0, 1]\n"
                                                           "    position: [0, 0, 0.09]\n"
                                                           "    orientation: [1, 0, 0, 0]\n"
                                                           "    spin_angle: 0.5\n");
  const PlantConfig c = loadPlantConfig(ok);
  ASSERT_EQ(c.field_sources.size(), 2u);
  EXPECT_EQ(c.field_sources[1].kind, FieldSourceConfig::Kind::kRotatingDipole);
  EXPECT_EQ(c.field_sources[1].magnet.moment, 12.6);
  EXPECT_EQ(c.field_sources[1].magnet.moment_direction, Vec3::UnitY());
  EXPECT_EQ(c.field_sources[1].state.position, Vec3(0, 0, 0.09));
  EXPECT_EQ(c.field_sources[1].state.spin_angle, 0.5);
  EXPECT_NO_THROW(PlantModel{c});

  const std::string unknown =
      writeTemp("plant_src_unknown.yaml", head + "field_sources: [{type: electromagnet}]\n");
  EXPECT_NE(errorOf([&] { loadPlantConfig(unknown); })
                .find("field_sources[0].type: unknown field source 'electromagnet' (accepted: coils, rotating_dipole)"),
            std::string::npos)
      << errorOf([&] { loadPlantConfig(unknown); });
  const std::string twice = writeTemp("plant_src_twice.yaml", head + "field_sources: [{type: coils}, {type: coils}]\n");
  EXPECT_NE(errorOf([&] { loadPlantConfig(twice); }).find("the coils may be listed once"), std::string::npos);
  const std::string no_pos =
      writeTemp("plant_src_nopos.yaml", head + "field_sources: [{type: rotating_dipole, moment: 1}]\n");
  EXPECT_NE(errorOf([&] { loadPlantConfig(no_pos); }).find("position"), std::string::npos);
  const std::string typo =
      writeTemp("plant_src_typo.yaml", head + "field_sources: [{type: rotating_dipole, moment: 1, position: [0, 0, 1], "
                                              "spin: 1}]\n");
  EXPECT_NE(errorOf([&] { loadPlantConfig(typo); }).find("spin"), std::string::npos);
}

}  // namespace
}  // namespace rotamag::plant

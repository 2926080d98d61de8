// The magnet rig's JSON calculators (services/cli/magnet_solve.h) against independent computations: the field
// as minus the gradient of the dipole's scalar potential, the force as the gradient of the energy, forward-map
// round trips, brute-force sampling over a revolution, finite differences of h(t), the integrated device phase,
// quadrature of the spin law and an independent integration of its reduced lag equation; the seed's numbers
// (fig.2(b) positions, the fields at 100 mm of fig.5, f ≈ 0.41 K, ch.5's lateral force of 94.3-100 %, eq 22's
// zero mean force); bad input; and the `rotamag` binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "cli_process.h"
#include "magnet_solve.h"
#include "rotamag/magnet/axis_map.h"
#include "rotamag/magnet/device_phase.h"
#include "rotamag/magnet/dipole_field.h"
#include "rotamag/magnet/field_rotation.h"
#include "rotamag/magnet/rk4.h"

namespace rotamag {
namespace {

using nlohmann::json;

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

Vec3 vec(const json& a) { return Vec3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()); }
json arr(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// Moment of a magnet spinning about w_a (m ⟂ w_a) at angle th.
Vec3 spinningMoment(const Vec3& w_a, double m, double th) {
  const Vec3 a = w_a.normalized(), u = a.unitOrthogonal(), v = a.cross(u);
  return m * (std::cos(th) * u + std::sin(th) * v);
}

json field(const Vec3& m, const Vec3& p) { return solveDipoleFieldJson({{"moment", arr(m)}, {"position", arr(p)}}); }

TEST(MagnetSolveJson, DipoleFieldIsMinusTheGradientOfTheScalarPotential) {
  // H = -grad phi, phi = m·p / (4 pi |p|^3): an independent route to ch.4 eq 3.
  std::mt19937 g(901);
  for (int i = 0; i < 200; ++i) {
    const Vec3 m = 12.7 * randomUnit(g), p = (0.03 + 0.1 * i / 200.0) * randomUnit(g);
    auto phi = [&](const Vec3& q) { return m.dot(q) / (4 * kPi * std::pow(q.norm(), 3)); };
    Vec3 h_fd;
    const double e = 1e-5 * p.norm();
    for (int j = 0; j < 3; ++j) {
      const Vec3 d = e * Vec3::Unit(j);
      h_fd[j] = -(phi(p + d) - phi(p - d)) / (2 * e);
    }
    const json out = field(m, p);
    const Vec3 h = vec(out["field"]), b = vec(out["flux_density"]);
    EXPECT_LT((h - h_fd).norm(), 1e-8 * h.norm());
    EXPECT_LT((b - kMu0 * h).norm(), 1e-15 * b.norm());
  }
}

TEST(MagnetSolveJson, SeedFieldMagnitudesAt100mm) {
  // |m_a| = 12.7 A m^2 at 100 mm: 1.270 mT across the moment, 2.540 mT along it (fig.5 p1 = [0, 100, 0] mm);
  // over a revolution about x: 1.270..2.540 mT at p1, 1.270..1.796 mT at p2 = [81.61, 57.79, 0] mm.
  const Vec3 p1(0, 0.1, 0), p2(0.08161, 0.05779, 0);
  EXPECT_NEAR(vec(field(12.7 * Vec3::UnitZ(), p1)["flux_density"]).norm(), 1.270e-3, 1e-6);
  EXPECT_NEAR(vec(field(12.7 * Vec3::UnitY(), p1)["flux_density"]).norm(), 2.540e-3, 1e-6);
  const json r1 = solveMagnetFieldRangeJson({{"position", arr(p1)}, {"actuator_axis", {1, 0, 0}}, {"moment_magnitude", 12.7}});
  EXPECT_NEAR(r1["flux_density_min"].get<double>(), 1.270e-3, 1e-6);
  EXPECT_NEAR(r1["flux_density_max"].get<double>(), 2.540e-3, 1e-6);
  const json r2 = solveMagnetFieldRangeJson({{"position", arr(p2)}, {"actuator_axis", {1, 0, 0}}, {"moment_magnitude", 12.7}});
  EXPECT_NEAR(r2["flux_density_min"].get<double>(), 1.270e-3, 1e-6);
  EXPECT_NEAR(r2["flux_density_max"].get<double>(), 1.796e-3, 1e-6);
  EXPECT_NEAR(r2["field_max"].get<double>() * kMu0, r2["flux_density_max"].get<double>(), 1e-15);
}

TEST(MagnetSolveJson, DipoleForceIsTheGradientOfTheEnergy) {
  // f = -grad U, U = -m_d · B(p): central difference of the dipole-field calculator's B.
  std::mt19937 g(902);
  for (int i = 0; i < 200; ++i) {
    const Vec3 m_a = 12.7 * randomUnit(g), m_d = 0.25 * randomUnit(g), p = (0.04 + 0.1 * i / 200.0) * randomUnit(g);
    const double e = 1e-5 * p.norm();
    Vec3 f_fd;
    for (int j = 0; j < 3; ++j) {
      const Vec3 d = e * Vec3::Unit(j);
      f_fd[j] = (m_d.dot(vec(field(m_a, p + d)["flux_density"])) - m_d.dot(vec(field(m_a, p - d)["flux_density"]))) /
                (2 * e);
    }
    const Vec3 f = vec(solveDipoleForceJson({{"moment", arr(m_a)}, {"device_moment", arr(m_d)}, {"position", arr(p)}})["force"]);
    EXPECT_LT((f - f_fd).norm(), 1e-7 * f.norm() + 1e-15);
  }
}

TEST(MagnetSolveJson, DipoleForceSeedLateralForceAndEq22) {
  // Ch.5 fig.2 frame, device 90° behind the field: the force is lateral (-y for a positive spin about +x), never
  // attractive, and its magnitude stays within 94.3-100 % of 3 mu0 |m||M| / (4 pi d^4) (ch.5 eq 4 and text).
  const double md = 0.05, mm = 12.6, d = 0.09;
  const double f0 = 3 * kMu0 * md * mm / (4 * kPi * std::pow(d, 4));
  double lo = 1e300, hi = 0;
  for (double th = 0; th < 2 * kPi; th += 0.01) {
    const Vec3 m_a = mm * Vec3(0, -std::sin(th), std::cos(th));
    const Vec3 b = vec(field(m_a, Vec3(0, 0, d))["flux_density"]);
    const double phi = std::atan2(b.y(), b.z()) - 0.5 * kPi;
    const Vec3 m_d = md * Vec3(0, std::sin(phi), std::cos(phi));
    const Vec3 f = vec(solveDipoleForceJson({{"moment", arr(m_a)}, {"device_moment", arr(m_d)}, {"position", {0, 0, d}}})["force"]);
    EXPECT_LT(std::abs(f.x()) + std::abs(f.z()), 1e-12 * f0);
    EXPECT_LT(f.y(), 0.0);
    lo = std::min(lo, f.norm() / f0);
    hi = std::max(hi, f.norm() / f0);
  }
  EXPECT_NEAR(lo, 0.943, 0.0005);
  EXPECT_NEAR(hi, 1.0, 1e-9);
  // Ch.4 eq 22: a device that stays still while the magnet turns feels no mean force over a revolution.
  std::mt19937 g(908);
  for (int i = 0; i < 20; ++i) {
    const Vec3 w_a = randomUnit(g), m_d = 0.25 * randomUnit(g), p = 0.1 * randomUnit(g);
    Vec3 mean = Vec3::Zero(), peak = Vec3::Zero();
    const int n = 64;
    for (int k = 0; k < n; ++k) {
      const Vec3 f = vec(solveDipoleForceJson({{"moment", arr(spinningMoment(w_a, 12.7, 2 * kPi * k / n))},
                                               {"device_moment", arr(m_d)}, {"position", arr(p)}})["force"]);
      mean += f / n;
      peak = peak.cwiseMax(f.cwiseAbs());
    }
    EXPECT_LT(mean.norm(), 1e-14 * peak.norm());
  }
}

TEST(MagnetSolveJson, MagnetAxisInverseThenForwardReproducesTheFieldAxis) {
  std::mt19937 g(903);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 w_h = randomUnit(g), p = (0.02 + 0.2 * i / 2000.0) * randomUnit(g);
    // Inputs need not be unit: scaled copies give the same answer.
    const json inv = solveMagnetAxisJson({{"position", arr(p)}, {"field_axis", arr(3.7 * w_h)}});
    const Vec3 w_a = vec(inv["actuator_axis"]);
    EXPECT_NEAR(w_a.norm(), 1.0, 1e-12);
    const json fwd = solveMagnetAxisJson({{"position", arr(p)}, {"actuator_axis", arr(0.2 * w_a)}});
    EXPECT_LT((vec(fwd["field_axis"]) - w_h).norm(), 1e-9);
    EXPECT_EQ(fwd.size(), 1u);
  }
  // Sense: spinning the magnet right-handed about the solved axis turns h right-handed about w_h (sampled).
  for (int i = 0; i < 50; ++i) {
    const Vec3 w_h = randomUnit(g), p = 0.1 * randomUnit(g);
    const Vec3 w_a = vec(solveMagnetAxisJson({{"position", arr(p)}, {"field_axis", arr(w_h)}})["actuator_axis"]);
    for (double th = 0; th < 2 * kPi; th += 0.7) {
      const Vec3 h0 = magnet::dipoleFieldH(spinningMoment(w_a, 12.7, th), p);
      const Vec3 h1 = magnet::dipoleFieldH(spinningMoment(w_a, 12.7, th + 1e-4), p);
      EXPECT_LT((h0.cross(h1).normalized() - w_h).norm(), 1e-6);
    }
  }
  // Seed fig.6(b): p = [0, -72.2, -102] mm, w_h = [0, -1, 0] -> w_a = [0, 0, -1] (the text prints [0, 0, 1]; see
  // docs/physics.md); fig.6(c): p = [0, 72.2, -102] mm -> [0, 0, 1].
  const Vec3 a6b = vec(solveMagnetAxisJson({{"position", {0, -0.0722, -0.102}}, {"field_axis", {0, -1, 0}}})["actuator_axis"]);
  const Vec3 a6c = vec(solveMagnetAxisJson({{"position", {0, 0.0722, -0.102}}, {"field_axis", {0, -1, 0}}})["actuator_axis"]);
  EXPECT_LT((a6b - Vec3(0, 0, -1)).norm(), 2e-3);
  EXPECT_LT((a6c - Vec3(0, 0, 1)).norm(), 2e-3);
}

TEST(MagnetSolveJson, MagnetPositionsAllGiveTheFieldAxis) {
  std::mt19937 g(904);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 w_h = randomUnit(g), w_a = randomUnit(g);
    const double d = 0.05 + 0.001 * i;
    const json out = solveMagnetPositionsJson({{"field_axis", arr(w_h)}, {"actuator_axis", arr(w_a)}, {"distance", d}});
    ASSERT_EQ(out["kind"], "general");
    ASSERT_EQ(out["positions"].size(), 2u);
    for (const json& pj : out["positions"]) {
      const Vec3 p = vec(pj);
      EXPECT_NEAR(p.norm(), d, 1e-14);
      const Vec3 w = vec(solveMagnetAxisJson({{"position", pj}, {"actuator_axis", arr(w_a)}})["field_axis"]);
      EXPECT_LT((w - w_h).norm(), 1e-9);
    }
  }
  // Seed fig.2(b): w_h = [0, -1, 0], |p| = 125 mm; w_a = [0, 0, -1]: p1, p2 = -p1; w_a = [0, 0, 1]: p3, p4 = -p3, with
  // p1 = [0, -72.2, -102] mm (fig.6(b)) and p4 = [0, 72.2, -102] mm (fig.6(c)).
  const json s1 = solveMagnetPositionsJson({{"field_axis", {0, -1, 0}}, {"actuator_axis", {0, 0, -1}}, {"distance", 0.125}});
  const json s2 = solveMagnetPositionsJson({{"field_axis", {0, -1, 0}}, {"actuator_axis", {0, 0, 1}}, {"distance", 0.125}});
  EXPECT_LT((vec(s1["positions"][0]) - Vec3(0, -0.0722, -0.102)).norm(), 1e-4);
  EXPECT_LT((vec(s1["positions"][1]) - Vec3(0, 0.0722, 0.102)).norm(), 1e-4);
  EXPECT_LT((vec(s2["positions"][0]) - Vec3(0, -0.0722, 0.102)).norm(), 1e-4);
  EXPECT_LT((vec(s2["positions"][1]) - Vec3(0, 0.0722, -0.102)).norm(), 1e-4);
  // Default distance 1.
  const json unit = solveMagnetPositionsJson({{"field_axis", {0, -1, 0}}, {"actuator_axis", {0, 0, -1}}});
  EXPECT_NEAR(vec(unit["positions"][0]).norm(), 1.0, 1e-15);
  // Degenerate cases: axial (w_h = w_a) and radial (w_h = -w_a, every direction ⟂ w_a).
  const Vec3 w_a = Vec3(0.3, -0.4, 0.8).normalized();
  const json ax = solveMagnetPositionsJson({{"field_axis", arr(w_a)}, {"actuator_axis", arr(2 * w_a)}, {"distance", 0.1}});
  EXPECT_EQ(ax["kind"], "axial");
  ASSERT_EQ(ax["positions"].size(), 2u);
  EXPECT_LT((vec(ax["positions"][0]) - 0.1 * w_a).norm(), 1e-15);
  EXPECT_FALSE(ax.contains("plane_normal"));
  const json rad = solveMagnetPositionsJson({{"field_axis", arr(-w_a)}, {"actuator_axis", arr(w_a)}, {"distance", 0.1}});
  EXPECT_EQ(rad["kind"], "radial");
  EXPECT_TRUE(rad["positions"].is_array());
  EXPECT_TRUE(rad["positions"].empty());
  const Vec3 n = vec(rad["plane_normal"]);
  for (double a = 0; a < 2 * kPi; a += 0.5) {
    const Vec3 p = std::cos(a) * n.unitOrthogonal() + std::sin(a) * n.cross(n.unitOrthogonal());
    EXPECT_LT((vec(solveMagnetAxisJson({{"position", arr(p)}, {"actuator_axis", arr(w_a)}})["field_axis"]) + w_a).norm(), 1e-12);
  }
}

TEST(MagnetSolveJson, FieldRangeVsSamplingARevolution) {
  std::mt19937 g(905);
  for (int i = 0; i < 20; ++i) {
    const Vec3 w_a = randomUnit(g), p = (0.05 + 0.005 * i) * randomUnit(g);
    const double m = 12.7;
    double lo = 1e300, hi = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double h = magnet::dipoleFieldH(spinningMoment(w_a, m, 2 * kPi * k / n), p).norm();
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    const json out = solveMagnetFieldRangeJson({{"position", arr(p)}, {"actuator_axis", arr(w_a)}, {"moment_magnitude", m}});
    EXPECT_NEAR(out["field_min"].get<double>(), lo, 1e-6 * lo);
    EXPECT_NEAR(out["field_max"].get<double>(), hi, 1e-6 * hi);
    EXPECT_NEAR(out["flux_density_min"].get<double>(), kMu0 * lo, 1e-6 * kMu0 * lo);
    EXPECT_NEAR(out["flux_density_max"].get<double>(), kMu0 * hi, 1e-6 * kMu0 * hi);
  }
}

// Finite difference of the field direction while the magnet turns rigidly at w_a: w_h = ĥ x dĥ/dt.
Vec3 fieldRotationFd(const Vec3& p, const Vec3& m, const Vec3& w_a) {
  const double dt = 1e-5 / w_a.norm();
  auto h = [&](double t) {
    const Eigen::AngleAxisd r(w_a.norm() * t, w_a.normalized());
    return magnet::dipoleFieldH(r * m, p).normalized();
  };
  return h(0).cross((h(dt) - h(-dt)) / (2 * dt));
}

TEST(MagnetSolveJson, FieldRotationVsFiniteDifferenceOfH) {
  std::mt19937 g(906);
  std::uniform_real_distribution<double> u(0.5, 10.0);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = 0.1 * randomUnit(g), w_a = u(g) * randomUnit(g);
    // A general moment (any angle to w_a): the exact h x dh/dt / |h|^2.
    const Vec3 m = 12.7 * randomUnit(g);
    const Vec3 w = vec(solveMagnetFieldRotationJson({{"position", arr(p)}, {"moment", arr(m)},
                                                     {"actuator_angular_velocity", arr(w_a)}})["field_angular_velocity"]);
    const Vec3 fd = fieldRotationFd(p, m, w_a);
    EXPECT_LT((w - fd).norm(), 1e-7 * fd.norm() + 1e-9 * w_a.norm());
    // m ⟂ w_a: axis = forward map (eq 6), magnitude = eq 17.
    const Vec3 mp = spinningMoment(w_a, 12.7, 0.37 * i);
    const Vec3 wp = vec(solveMagnetFieldRotationJson({{"position", arr(p)}, {"moment", arr(mp)},
                                                      {"actuator_angular_velocity", arr(w_a)}})["field_angular_velocity"]);
    EXPECT_LT((wp.normalized() - magnet::fieldAxisFromActuatorAxis(w_a, p)).norm(), 1e-12);
    const double eq17 = magnet::fieldAngularSpeed(mp, w_a, p, w_a.norm());
    EXPECT_NEAR(wp.norm(), eq17, 1e-12 * eq17);
    EXPECT_LT((wp - fieldRotationFd(p, mp, w_a)).norm(), 1e-7 * eq17);
  }
  // A moment along the spin axis does not move: no field rotation; a still magnet neither.
  const json still = solveMagnetFieldRotationJson({{"position", {0.02, 0.05, 0.1}}, {"moment", {0, 0, 12.7}},
                                                   {"actuator_angular_velocity", {0, 0, 5}}});
  EXPECT_LT(vec(still["field_angular_velocity"]).norm(), 1e-15);
  const json stopped = solveMagnetFieldRotationJson({{"position", {0.02, 0.05, 0.1}}, {"moment", {3, 0, 12.7}},
                                                     {"actuator_angular_velocity", {0, 0, 0}}});
  EXPECT_EQ(vec(stopped["field_angular_velocity"]).norm(), 0.0);
}

TEST(MagnetSolveJson, SyncSpeedKeepsTheDeviceSynchronous) {
  // Eq 20 from the calculator vs the device-phase simulation (ch.4 eq 18 dynamics of the full dipole field).
  const double m_a = 12.7, m_d = 0.25, c = 2e-5;
  std::mt19937 g(907);
  for (int i = 0; i < 4; ++i) {
    const Vec3 p = 0.1 * randomUnit(g), w_a = randomUnit(g);
    const double w = solveSyncSpeedJson({{"position", arr(p)}, {"actuator_axis", arr(w_a)}, {"moment_magnitude", m_a},
                                         {"device_moment_magnitude", m_d}, {"rotational_drag", c}})["max_actuator_rate"];
    // Eq 20 from the field range (eqs 15, 16): mu0 |m_d| h_min^2 / (c h_max).
    const json r = solveMagnetFieldRangeJson({{"position", arr(p)}, {"actuator_axis", arr(w_a)}, {"moment_magnitude", m_a}});
    const double hmin = r["field_min"], hmax = r["field_max"];
    EXPECT_NEAR(w, kMu0 * m_d * hmin * hmin / (c * hmax), 1e-12 * w);
    magnet::ConstantSpinSetup s;
    s.p = p;
    s.w_a = w_a;
    s.m_a_norm = m_a;
    s.m_d_norm = m_d;
    s.c = c;
    const magnet::ConstantSpinResult sim = magnet::simulateConstantSpin(s, 0.99 * w, 30);
    EXPECT_FALSE(sim.stepped_out);
    EXPECT_LT(sim.max_lag, 0.5 * kPi);
  }
  // At an axial position eq 20 is the step-out itself: 2 % faster steps the device out.
  magnet::ConstantSpinSetup s;
  s.w_a = Vec3(0, 0.6, 0.8);
  s.p = 0.1 * s.w_a;
  s.m_a_norm = m_a;
  s.m_d_norm = m_d;
  s.c = c;
  const double w = solveSyncSpeedJson({{"position", arr(s.p)}, {"actuator_axis", arr(s.w_a)}, {"moment_magnitude", m_a},
                                       {"device_moment_magnitude", m_d}, {"rotational_drag", c}})["max_actuator_rate"];
  EXPECT_FALSE(magnet::simulateConstantSpin(s, 0.98 * w, 40).stepped_out);
  EXPECT_TRUE(magnet::simulateConstantSpin(s, 1.02 * w, 40).stepped_out);
}

TEST(MagnetSolveJson, LateralLawPeriodVsQuadratureAndTheSeedFrequency) {
  const double k = 2.5;
  const int n = 4096;
  json theta = json::array();
  for (int i = 0; i < n; ++i) theta.push_back(2 * kPi * i / n);
  const json out = solveLateralLawJson({{"K", k}, {"theta", theta}});
  ASSERT_EQ(out["theta_dot"].size(), static_cast<std::size_t>(n));
  double t = 0;  // period = ∮ dtheta / theta_dot, periodic trapezoid rule on the calculator's own rates
  for (int i = 0; i < n; ++i) {
    const double th = theta[i], r = out["theta_dot"][i];
    EXPECT_NEAR(r, k * std::pow(1 + 3 * std::cos(th) * std::cos(th), 1.5), 1e-12 * r);
    t += 2 * kPi / n / r;
  }
  EXPECT_NEAR(out["period"].get<double>(), t, 1e-12 * t);
  EXPECT_NEAR(out["mean_frequency"].get<double>(), 1.0 / t, 1e-12 / t);
  EXPECT_NEAR(out["mean_frequency"].get<double>(), 0.41 * k, 0.005 * k);  // seed ch.5: f ≈ 0.41 K_hat
  const json seed = solveLateralLawJson({{"K", 3.0}, {"theta", json::array()}});
  EXPECT_NEAR(seed["mean_frequency"].get<double>(), 1.23, 0.01);  // seed fig.4: K_hat = 3.0 <-> 1.23 Hz
  EXPECT_TRUE(seed["theta_dot"].empty());
}

TEST(MagnetSolveJson, LateralCoefficientIsTheFieldRateAtNinetyDegrees) {
  // In the ch.5 frame at theta = 90° the law turns at K; a device 90° behind the field turns at |m||B|/c; they
  // are synchronous iff the field's rate dpsi/dtheta * K equals that. dpsi/dtheta and |B| by finite
  // differences of the dipole-field calculator.
  const double md = 0.05, mm = 12.6, d = 0.09, c = 2e-6;
  const double k = solveLateralCoefficientJson({{"device_moment_magnitude", md}, {"actuator_moment_magnitude", mm},
                                                {"distance", d}, {"rotational_drag", c}})["K"];
  const Vec3 p(0, 0, d);
  auto b = [&](double th) { return vec(field(mm * Vec3(0, -std::sin(th), std::cos(th)), p)["flux_density"]); };
  const double th = 0.5 * kPi, e = 1e-6;
  const double dpsi = (std::atan2(b(th + e).y(), b(th + e).z()) - std::atan2(b(th - e).y(), b(th - e).z())) / (2 * e);
  EXPECT_NEAR(k, md * b(th).norm() / (c * dpsi), 1e-7 * k);
}

// Independent integration of the reduced lag equation (ch.5 eq 2 with eqs 1, 3), theta as the clock:
// d alpha / d theta = 2 (K_hat - K sin alpha) / (K_hat (1 + 3 cos^2 theta)).
double reducedLag(double k_hat, double k, double lag0, int cycles) {
  using Vec1 = Eigen::Matrix<double, 1, 1>;
  auto f = [&](double th, const Vec1& a) {
    return Vec1(2 * (k_hat - k * std::sin(a(0))) / (k_hat * (1 + 3 * std::cos(th) * std::cos(th))));
  };
  const int n = cycles * std::max(4000, static_cast<int>(400 * k / k_hat));
  const double h = 2 * kPi * cycles / n;
  Vec1 a(lag0);
  for (int i = 0; i < n; ++i) a = magnet::rk4Step(f, i * h, a, h);
  return a(0);
}

double wrap2Pi(double x) { return x - 2 * kPi * std::floor(x / (2 * kPi)); }

TEST(MagnetSolveJson, LateralPhaseSteadyLagIsAsinKhatOverK) {
  const double k = 4.0;
  for (double ratio : {0.3, 0.7, 0.95}) {
    const json out = solveLateralPhaseJson({{"K_hat", ratio * k}, {"K", k}, {"initial_lag", 1.0}, {"cycles", 40}});
    EXPECT_NEAR(out["steady_lag"].get<double>(), std::asin(ratio), 1e-15);
    EXPECT_FALSE(out["stepped_out"].get<bool>());
    EXPECT_NEAR(out["final_lag"].get<double>(), std::asin(ratio), 1e-6) << ratio;
  }
  // The transient (one cycle, far from steady) and a stepping-out device (K_hat > K) match the reduced equation.
  for (const auto& [k_hat, lag0, cycles] : {std::tuple{0.5 * k, 2.5, 1}, std::tuple{1.3 * k, 0.0, 5},
                                            std::tuple{0.1 * k, -4.0, 2}}) {
    const json out = solveLateralPhaseJson({{"K_hat", k_hat}, {"K", k}, {"initial_lag", lag0}, {"cycles", cycles}});
    const double ref = reducedLag(k_hat, k, lag0, cycles);
    const double got = out["final_lag"];
    EXPECT_GE(got, 0.0);
    EXPECT_LT(got, 2 * kPi);
    EXPECT_NEAR(std::remainder(got - wrap2Pi(ref), 2 * kPi), 0.0, 1e-6) << k_hat;
    EXPECT_EQ(out["stepped_out"].get<bool>(), std::abs(ref - lag0) > 2 * kPi) << k_hat;
    if (k_hat > k) {
      EXPECT_TRUE(out["steady_lag"].is_null());
      EXPECT_TRUE(out["stepped_out"].get<bool>());
    }
  }
}

void expectError(json (*f)(const json&), const json& in, const std::string& names) {
  try {
    f(in);
    ADD_FAILURE() << "no error for " << in.dump();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << in.dump() << " -> " << e.what();
  }
}

TEST(MagnetSolveJson, BadInputNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectError(solveDipoleFieldJson, json::array({1, 2}), "JSON object");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0, 0}}}, "'position'");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0}}, {"position", {1, 0, 0}}}, "'moment'");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0, "x"}}, {"position", {1, 0, 0}}}, "'moment'");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0, nan}}, {"position", {1, 0, 0}}}, "'moment' must be finite");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0, 0}}, {"position", {0, 0, 0}}}, "'position' must not be zero");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0, 0}}, {"position", {1e-200, 0, 0}}}, "'position'");
  expectError(solveDipoleFieldJson, {{"moment", {1, 0, 0}}, {"position", {1, 0, 0}}, {"postion", 1}}, "'postion'");
  expectError(solveDipoleForceJson, {{"moment", {1, 0, 0}}, {"position", {1, 0, 0}}}, "'device_moment'");
  expectError(solveMagnetAxisJson, {{"position", {1, 0, 0}}}, "neither");
  expectError(solveMagnetAxisJson, {{"position", {1, 0, 0}}, {"field_axis", {0, 1, 0}}, {"actuator_axis", {0, 1, 0}}},
              "both");
  expectError(solveMagnetAxisJson, {{"position", {1, 0, 0}}, {"field_axis", {0, 0, 0}}}, "'field_axis' must not be zero");
  expectError(solveMagnetAxisJson, {{"position", {1, 0, 0}}, {"actuator_axis", {1e-320, 0, 0}}}, "'actuator_axis'");
  expectError(solveMagnetPositionsJson, {{"field_axis", {0, 1, 0}}, {"actuator_axis", {0, 1, 0}}, {"distance", 0}},
              "'distance' must be > 0");
  expectError(solveMagnetPositionsJson, {{"field_axis", {0, 1, 0}}, {"actuator_axis", {0, 0, 0}}}, "'actuator_axis'");
  expectError(solveMagnetPositionsJson, {{"field_axis", {0, 1, 0}}, {"actuator_axis", {0, 0, 1}}, {"distance", "1"}},
              "'distance' must be a number");
  expectError(solveMagnetFieldRangeJson, {{"position", {1, 0, 0}}, {"actuator_axis", {0, 0, 1}}, {"moment_magnitude", -1}},
              "'moment_magnitude' must be > 0");
  expectError(solveMagnetFieldRotationJson, {{"position", {1, 0, 0}}, {"moment", {0, 0, 0}},
                                             {"actuator_angular_velocity", {0, 0, 1}}}, "'moment' must not be zero");
  expectError(solveMagnetFieldRotationJson, {{"position", {1, 0, 0}}, {"moment", {0, 0, 1}}}, "'actuator_angular_velocity'");
  const json sync = {{"position", {0.1, 0, 0}}, {"actuator_axis", {0, 0, 1}}, {"moment_magnitude", 12.7},
                     {"device_moment_magnitude", 0.25}, {"rotational_drag", 2e-5}};
  for (const char* f : {"moment_magnitude", "device_moment_magnitude", "rotational_drag"}) {
    json bad = sync;
    bad[f] = 0.0;
    expectError(solveSyncSpeedJson, bad, std::string("'") + f + "' must be > 0");
    bad.erase(f);
    expectError(solveSyncSpeedJson, bad, std::string("missing field '") + f + "'");
  }
  expectError(solveLateralLawJson, {{"K", 0}, {"theta", {0.1}}}, "'K' must be > 0");
  expectError(solveLateralLawJson, {{"K", 1}, {"theta", 0.1}}, "'theta' must be an array");
  expectError(solveLateralLawJson, {{"K", 1}, {"theta", {0.1, "a"}}}, "'theta[1]' must be a number");
  expectError(solveLateralCoefficientJson, {{"device_moment_magnitude", 0.05}, {"actuator_moment_magnitude", 12.6},
                                            {"distance", -0.09}, {"rotational_drag", 2e-6}}, "'distance' must be > 0");
  const json phase = {{"K_hat", 1.0}, {"K", 2.0}, {"initial_lag", 0.0}, {"cycles", 3}};
  for (const json& cycles : {json(0), json(2.5), json(-3), json(1e9), json("3"), json(nan)}) {
    json bad = phase;
    bad["cycles"] = cycles;
    expectError(solveLateralPhaseJson, bad, "'cycles'");
  }
  json stiff = phase;
  stiff["K_hat"] = 1e-4;  // K / K_hat = 2e4: millions of steps a cycle
  stiff["cycles"] = 1000;
  expectError(solveLateralPhaseJson, stiff, "'cycles', 'K_hat', 'K'");
  json lag = phase;
  lag["initial_lag"] = nan;
  expectError(solveLateralPhaseJson, lag, "'initial_lag' must be finite");
  expectError(solveLateralPhaseJson, {{"K_hat", 1.0}, {"K", 0.0}, {"initial_lag", 0.0}, {"cycles", 3}}, "'K' must be > 0");
}

TEST(MagnetSolveJson, EveryCalculatorIsListedOnce) {
  std::set<std::string> names;
  for (const MagnetCalculator& c : magnetCalculators()) EXPECT_TRUE(names.insert(c.name).second) << c.name;
  for (const char* n : {"dipole-field", "dipole-force", "magnet-axis", "magnet-positions", "magnet-field-range",
                        "magnet-field-rotation", "sync-speed", "lateral-law", "lateral-coefficient", "lateral-phase"})
    EXPECT_EQ(names.count(n), 1u) << n;
}

TEST(MagnetSolveJson, RotamagBinaryGoodAndBadRequests) {
  if (!test::cliAvailable()) GTEST_SKIP() << "rotamag binary not built";
  const json in = {{"moment", {0, 0, 12.7}}, {"position", {0, 0.1, 0}}};
  const test::CliRun ok = test::runCli("solve dipole-field", in.dump());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const json out = json::parse(ok.out);
  EXPECT_LT((vec(out["flux_density"]) - vec(solveDipoleFieldJson(in)["flux_density"])).norm(), 1e-18);
  EXPECT_NEAR(vec(out["flux_density"]).norm(), 1.270e-3, 1e-6);
  // Every calculator is reachable by name: a missing field is reported by that calculator.
  for (const MagnetCalculator& c : magnetCalculators()) {
    const test::CliRun r = test::runCli(std::string("solve ") + c.name, "{}");
    EXPECT_NE(r.exit_code, 0) << c.name;
    EXPECT_NE(r.err.find(std::string("rotamag solve ") + c.name + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("field"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  const test::CliRun bad = test::runCli("solve dipole-field", json{{"moment", {0, 0, 12.7}}, {"position", {0, 0, 0}}}.dump());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("'position' must not be zero"), std::string::npos) << bad.err;
  EXPECT_TRUE(bad.out.empty()) << bad.out;
  const test::CliRun garbage = test::runCli("solve magnet-axis", "{\"position\": [1, 0, ");
  EXPECT_NE(garbage.exit_code, 0);
  EXPECT_NE(garbage.err.find("invalid JSON"), std::string::npos) << garbage.err;
  EXPECT_TRUE(garbage.out.empty());
}

}  // namespace
}  // namespace rotamag

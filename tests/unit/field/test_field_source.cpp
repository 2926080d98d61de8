// Field sources (common/core/rotamag/field): the coil source gives today's coil numbers exactly; the rotating dipole
// against seed ch.4 eq 3 and eq 21 written out here independently, its gradient against central finite differences,
// the force m.grad(B) against eq 21 and against the finite-difference gradient of the energy m.B; the set sums and
// evaluates without allocating.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <new>
#include <random>

#include "rotamag/field/field_source.h"

// Counts heap allocations (this test executable only) to check that evaluation does not allocate.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace rotamag::field {
namespace {

Vec3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

// Seed ch.4 eq 3 as printed: h = H m_a / (4 pi |p|^3), H = 3 p^ p^T - I; B = mu0 h (ch.5 eq 1).
Vec3 eq3B(const Vec3& m_a, const Vec3& p) {
  const Vec3 u = p.normalized();
  const Mat3 H = 3.0 * u * u.transpose() - Mat3::Identity();
  return kMu0 * H * m_a / (4.0 * kPi * std::pow(p.norm(), 3));
}

// Seed ch.4 eq 21 as printed: f = 3 mu0 / (4 pi |p|^4) (p^ m_d^T + m_d p^T + (m_d^T p^) Z) m_a, Z = I - 5 p^ p^T.
Vec3 eq21Force(const Vec3& m_a, const Vec3& m_d, const Vec3& p) {
  const Vec3 u = p.normalized();
  const Mat3 Z = Mat3::Identity() - 5.0 * u * u.transpose();
  const Mat3 F = 3.0 * kMu0 / (4.0 * kPi * std::pow(p.norm(), 4)) *
                 (u * m_d.transpose() + m_d * u.transpose() + m_d.dot(u) * Z);
  return F * m_a;
}

Mat3 fdGradient(const FieldSource& s, const Vec3& p, double h) {
  Mat3 j;
  for (int k = 0; k < 3; ++k) {
    const Vec3 d = h * Vec3::Unit(k);
    j.col(k) = (s.sample(p + d).b - s.sample(p - d).b) / (2.0 * h);
  }
  return j;
}

RotatingDipoleSource randomDipole(std::mt19937& g) {
  DipoleMagnet m;
  m.moment = 12.6;  // ch.5's actuator magnet
  m.moment_direction = randomUnit(g);
  m.spin_axis = randomUnit(g);
  DipoleState s;
  s.position = 0.05 * randomUnit(g);
  s.orientation = Quat(Eigen::AngleAxisd(2.0, randomUnit(g)));
  s.spin_angle = 0.7;
  return RotatingDipoleSource(m, s);
}

TEST(CoilFieldSource, GivesTheCoilSystemsNumbersExactly) {
  const CoilSystem coils = CoilSystem::seedTable1();
  CoilFieldSource src(coils);
  std::mt19937 g(3);
  for (int i = 0; i < 20; ++i) {
    const Vec3 currents = 5.0 * randomUnit(g);
    const Vec3 p = 0.01 * randomUnit(g);
    src.setCurrents(currents);
    const FieldSample a = src.sample(p), b = coils.field(currents, p);
    EXPECT_TRUE(a.b == b.b);
    EXPECT_TRUE(a.grad == b.grad);
    // Through a set of one source: 0 + x = x, still exact.
    FieldSourceSet set;
    set.add(src.clone());
    const FieldSample c = set.sample(p);
    EXPECT_TRUE(c.b == b.b && c.grad == b.grad);
  }
}

TEST(RotatingDipoleSource, MomentFollowsPoseAndSpinAngle) {
  // Spin about x of a moment along z: ch.5 eq 1's M(theta) = |M| [0, -sin theta, cos theta].
  DipoleMagnet m;
  m.moment = 12.6;
  RotatingDipoleSource src(m);
  for (double th = 0.0; th < 6.3; th += 0.5) {
    DipoleState s;
    s.spin_angle = th;
    src.setState(s);
    EXPECT_LT((src.moment() - 12.6 * Vec3(0.0, -std::sin(th), std::cos(th))).norm(), 1e-12);
  }
  // A pose turns both the moment and the spin axis: magnet x -> world y.
  DipoleState s;
  s.orientation = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  s.spin_angle = kPi / 2;
  src.setState(s);
  EXPECT_LT((src.spinAxis() - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_LT((src.moment() - 12.6 * (s.orientation * Vec3(0, -1, 0))).norm(), 1e-12);
  EXPECT_THROW(RotatingDipoleSource(DipoleMagnet{0.0, Vec3::UnitZ(), Vec3::UnitX()}), std::invalid_argument);
  EXPECT_THROW(RotatingDipoleSource(DipoleMagnet{1.0, Vec3::Zero(), Vec3::UnitX()}), std::invalid_argument);
}

TEST(RotatingDipoleSource, FieldIsSeedCh4Eq3) {
  std::mt19937 g(4);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const RotatingDipoleSource src = randomDipole(g);
    const Vec3 x = src.state().position + (0.03 + 0.2 * i / 200.0) * randomUnit(g);
    const Vec3 ref = eq3B(src.moment(), x - src.state().position);
    worst = std::max(worst, (src.sample(x).b - ref).norm() / ref.norm());
  }
  std::cout << "[dipole] |B - eq 3| / |B| max over 200 points: " << worst << "\n";
  EXPECT_LT(worst, 1e-14);
}

TEST(RotatingDipoleSource, GradientMatchesFiniteDifferencesAndMaxwell) {
  std::mt19937 g(5);
  double worst = 0.0, worst_sym = 0.0, worst_trace = 0.0;
  for (int i = 0; i < 200; ++i) {
    const RotatingDipoleSource src = randomDipole(g);
    const double r = 0.03 + 0.2 * i / 200.0;
    const Vec3 x = src.state().position + r * randomUnit(g);
    const Mat3 grad = src.sample(x).grad;
    const Mat3 fd = fdGradient(src, x, 1e-5 * r);
    worst = std::max(worst, (grad - fd).norm() / grad.norm());
    worst_sym = std::max(worst_sym, (grad - grad.transpose()).norm() / grad.norm());  // curl B = 0
    worst_trace = std::max(worst_trace, std::abs(grad.trace()) / grad.norm());         // div B = 0
  }
  std::cout << "[dipole] |grad B - central FD (h = 1e-5 |p|)| / |grad B| max: " << worst
            << "; asymmetry " << worst_sym << "; |trace| " << worst_trace << "\n";
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(worst_sym, 1e-14);
  EXPECT_LT(worst_trace, 1e-14);
}

TEST(RotatingDipoleSource, ForceOnADeviceIsSeedCh4Eq21) {
  // The plant's force F_j = m_i dB_i/dx_j (grad^T m_d) against eq 21 as printed, and against the central-difference
  // gradient of the energy U = m_d . B (the force on a point dipole is grad U).
  std::mt19937 g(6);
  double worst21 = 0.0, worst_energy = 0.0;
  for (int i = 0; i < 200; ++i) {
    const RotatingDipoleSource src = randomDipole(g);
    const Vec3 m_d = 5e-4 * randomUnit(g);  // the seed swimmer's magnet, any direction
    const double r = 0.03 + 0.2 * i / 200.0;
    const Vec3 x = src.state().position + r * randomUnit(g);
    const Vec3 f = src.sample(x).grad.transpose() * m_d;
    const Vec3 f21 = eq21Force(src.moment(), m_d, x - src.state().position);
    Vec3 f_energy;
    const double h = 1e-5 * r;
    for (int k = 0; k < 3; ++k)
      f_energy(k) = (m_d.dot(src.sample(x + h * Vec3::Unit(k)).b) - m_d.dot(src.sample(x - h * Vec3::Unit(k)).b)) /
                    (2.0 * h);
    worst21 = std::max(worst21, (f - f21).norm() / f21.norm());
    worst_energy = std::max(worst_energy, (f - f_energy).norm() / f.norm());
  }
  std::cout << "[dipole] |m.grad B - eq 21| / |eq 21| max: " << worst21
            << "; |m.grad B - FD grad(m.B)| / |F| max: " << worst_energy << "\n";
  EXPECT_LT(worst21, 1e-13);
  EXPECT_LT(worst_energy, 1e-8);
}

TEST(FieldSourceSet, SumsItsSourcesAndCopiesByCloning) {
  std::mt19937 g(7);
  const CoilSystem coils = CoilSystem::seedTable1();
  FieldSourceSet set;
  EXPECT_TRUE(set.sample(Vec3(0.01, 0, 0)).b.isZero());
  auto coil = std::make_unique<CoilFieldSource>(coils);
  coil->setCurrents(Vec3(1.0, -2.0, 3.0));
  const int ic = set.add(std::move(coil));
  const RotatingDipoleSource dipole = randomDipole(g);
  set.add(dipole.clone());
  EXPECT_EQ(set.size(), 2);
  const Vec3 x = dipole.state().position + 0.08 * randomUnit(g);
  const FieldSample sum = set.sample(x);
  const FieldSample a = coils.field(Vec3(1.0, -2.0, 3.0), x), b = dipole.sample(x);
  EXPECT_LT((sum.b - (a.b + b.b)).norm(), 1e-15 * sum.b.norm() + 1e-20);
  EXPECT_LT((sum.grad - (a.grad + b.grad)).norm(), 1e-15 * sum.grad.norm() + 1e-20);

  FieldSourceSet copy = set;  // its own sources: the original's state is untouched
  static_cast<CoilFieldSource&>(copy.source(ic)).setCurrents(Vec3::Zero());
  EXPECT_TRUE(set.sample(x).b == sum.b);
  EXPECT_LT((copy.sample(x).b - b.b).norm(), 1e-15 * b.b.norm());
}

TEST(FieldSourceSet, EvaluationDoesNotAllocate) {
  std::mt19937 g(8);
  FieldSourceSet set;
  auto coil = std::make_unique<CoilFieldSource>(CoilSystem::seedTable1());
  CoilFieldSource* c = coil.get();
  set.add(std::move(coil));
  set.add(randomDipole(g).clone());
  const Vec3 x(0.01, 0.02, 0.03);
  const long before = g_allocations.load();
  double acc = 0.0;
  for (int i = 0; i < 100; ++i) {
    c->setCurrents(Vec3(i, 1.0, -1.0));
    acc += set.sample(x).b.norm();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(acc, 0.0);
}

}  // namespace
}  // namespace rotamag::field

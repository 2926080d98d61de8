// Point-dipole field + gradient throughput, single thread (= per core): ch.4 eq 3 and its analytic gradient
// (rotamag/magnet/dipole_field.h), and the plant's RotatingDipoleSource::sample (pose + spin angle -> moment,
// then B and grad B), at 1024 points spread over the magnet rig's workspace (30..200 mm from the magnet).
//   items_per_second = field+gradient evaluations per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "rotamag/field/field_source.h"
#include "rotamag/magnet/dipole_field.h"

namespace {

using namespace rotamag;
using namespace rotamag::magnet;

const std::vector<Vec3>& points() {
  static const std::vector<Vec3> pts = [] {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.03, 0.2);
    std::vector<Vec3> v;
    while (v.size() < 1024) {
      const Vec3 d(u(rng), u(rng), u(rng));
      if (d.norm() < 1e-3 || d.norm() > 1.0) continue;
      v.push_back(d.normalized() * r(rng));
    }
    return v;
  }();
  return pts;
}

void BM_DipoleFieldAndGradient(benchmark::State& state) {
  const std::vector<Vec3>& p = points();
  const Vec3 m(0.0, 3.0, 12.2);  // |m| ~ 12.6 A m^2
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec3 b = dipoleFieldB(m, p[i]);
    const Mat3 g = dipoleFieldGradientB(m, p[i]);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(g);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DipoleFieldAndGradient);

void BM_DipoleFieldOnly(benchmark::State& state) {
  const std::vector<Vec3>& p = points();
  const Vec3 m(0.0, 3.0, 12.2);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dipoleFieldB(m, p[i]));
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DipoleFieldOnly);

// The plant's path: a new spin angle every sample (setState recomputes the world moment), then B + grad B.
void BM_RotatingDipoleSourceSample(benchmark::State& state) {
  const std::vector<Vec3>& p = points();
  field::RotatingDipoleSource src(field::DipoleMagnet{});
  field::DipoleState s;
  s.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  std::size_t i = 0;
  for (auto _ : state) {
    s.spin_angle += 1e-3;
    src.setState(s);
    const FieldSample f = src.sample(p[i]);
    benchmark::DoNotOptimize(f);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RotatingDipoleSourceSample);

// The same at a fixed state (several devices / points per magnet state).
void BM_RotatingDipoleSourceSampleFixedState(benchmark::State& state) {
  const std::vector<Vec3>& p = points();
  field::RotatingDipoleSource src(field::DipoleMagnet{});
  std::size_t i = 0;
  for (auto _ : state) {
    const FieldSample f = src.sample(p[i]);
    benchmark::DoNotOptimize(f);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RotatingDipoleSourceSampleFixedState);

}  // namespace

BENCHMARK_MAIN();

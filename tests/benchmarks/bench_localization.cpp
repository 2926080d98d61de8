// Per-frame cost of the vision pipeline at 640x480 mono8 on one core: the silhouette renderer (the plant's
// simulated cameras) and the localizer (segmentation + stereo + tracking), full frame and with regions of
// interest around tracked devices. Google Benchmark; p50/p99 from the repetitions' per-frame timings printed
// by the custom counters. Results: docs/vision.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "rotamag/vision/blob_detector.h"
#include "rotamag/camera/camera_rig.h"
#include "rotamag/vision/localizer.h"
#include "rotamag/camera/silhouette_renderer.h"

using namespace rotamag::camera;
using namespace rotamag::vision;

namespace {

DevicePlacement swimmerAt(double t) {
  DevicePlacement d;
  d.position = {3e-3 * std::cos(0.7 * t), 2e-3 * std::sin(0.7 * t), 1e-3 * std::sin(0.3 * t)};
  const Eigen::Vector3d axis(std::cos(0.4 * t), 0.5, 0.3);
  d.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), axis.normalized()) *
                  Eigen::Quaterniond(Eigen::AngleAxisd(3.0 * t, Eigen::Vector3d::UnitX()));
  return d;
}

void percentiles(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}

// Renderer: one camera, `n` devices, with noise.
void BM_RenderFrame(benchmark::State& state) {
  const CameraRig rig = defaultCameraRig();
  SilhouetteRenderer r(rig.cameras[0].model, rig.render);
  cv::Mat frame;
  std::vector<DevicePlacement> devices;
  for (int i = 0; i < state.range(0); ++i) {
    devices.push_back(swimmerAt(i * 2.0));
    devices.back().position.x() += (i - 0.5 * (state.range(0) - 1)) * 3e-3;
  }
  std::vector<double> us;
  us.reserve(100000);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(devices, frame);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(frame.data);
  }
  percentiles(state, us);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Segmentation of one camera frame, full frame.
void BM_SegmentFullFrame(benchmark::State& state) {
  const CameraRig rig = defaultCameraRig();
  SilhouetteRenderer r(rig.cameras[0].model, rig.render);
  cv::Mat frame;
  r.render({swimmerAt(0.0)}, frame);
  BlobDetector det(rig.cameras[0].model, SegmentationSettings{});
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(det.detect(frame, {}).size());
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  percentiles(state, us);
}
BENCHMARK(BM_SegmentFullFrame)->Unit(benchmark::kMicrosecond);

// Whole pipeline per frame set (2 cameras) while tracking one swimmer (regions of interest, full-frame search
// every 15th set); frames pre-rendered so only localization is timed. Reported per camera frame as well.
void BM_LocalizeTracked(benchmark::State& state) {
  const CameraRig rig = defaultCameraRig();
  std::vector<SilhouetteRenderer> renderers;
  for (const auto& c : rig.cameras) renderers.emplace_back(c.model, rig.render);
  const int n_frames = 300;
  std::vector<std::vector<cv::Mat>> sets(n_frames, std::vector<cv::Mat>(2));
  for (int k = 0; k < n_frames; ++k)
    for (int c = 0; c < 2; ++c) renderers[c].render({swimmerAt(k / 30.0)}, sets[k][c]);
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  LocalizerSettings settings;
  settings.full_frame_interval = static_cast<int>(state.range(0));
  Localizer loc(rig.models(), {dev}, settings, rig.render);
  int64_t stamp = 1'000'000'000;
  int k = 0;
  for (int w = 0; w < 5; ++w, ++k) loc.process(stamp += 33'333'333, sets[k % n_frames]);  // confirm the track
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(loc.process(stamp += 33'333'333, sets[k++ % n_frames]).size());
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  percentiles(state, us);
  state.counters["per_camera_p50_us"] = state.counters["p50_us"] / 2;
  state.counters["per_camera_p99_us"] = state.counters["p99_us"] / 2;
  state.counters["full_frame_searches"] = static_cast<double>(loc.counters().full_frame_searches);
}
// 15: the shipped setting; 0: regions of interest only (after the first frames).
BENCHMARK(BM_LocalizeTracked)->Arg(15)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

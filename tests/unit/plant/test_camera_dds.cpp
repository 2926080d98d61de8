// The plant's cameras over DDS, in one process on a private domain: a CameraPublisher on one Node, readers on a
// second; then the whole PlantDdsService with its cameras, checking that every frame's stamp is the stamp of a
// ground-truth sample of the same instant.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "camera_publisher.h"
#include "plant_cameras.h"
#include "plant_dds.h"
#include "plant_test_util.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/plant/model_clock.h"

namespace rotamag::plant {
namespace {

using namespace std::chrono_literals;

// True if the sample was written by a participant of `node` (a test on a colliding domain cannot interfere).
bool from(const dds::Node& node, const eprosima::fastdds::dds::SampleInfo& info) {
  return info.sample_identity.writer_guid().guidPrefix == node.participant()->guid().guidPrefix;
}

class CameraDds : public ::testing::Test {
 protected:
  void SetUp() override {
    // A domain of its own (200..229): nothing else on this machine hears these participants.
    const std::string domain = std::to_string(200 + ::getpid() % 30);
    ::setenv("ROTAMAG_DOMAIN_ID", domain.c_str(), 1);
  }
};

TEST_F(CameraDds, FramesAndLatchedCalibrationsArrive) {
  const PlantModel model(testing::seedPlant(Vec3::UnitZ()));
  PlantConfig with_rig = model.config();
  with_rig.cameras_file = configPath("cameras.yaml");
  const PlantCameras cams = loadPlantCameras(with_rig);
  ASSERT_EQ(cams.rig.cameras.size(), 2u);
  const camera::CameraModel& cam0 = cams.rig.cameras[0].model;

  dds::Node plant_node("plant-camera-test");
  dds::Node viewer("viewer-camera-test");
  std::mutex mutex;
  std::map<std::string, msg::CameraFrame> frames;  // first frame of each camera
  auto frame_reader = viewer.makeReader<msg::CameraFramePubSubType>(
      dds::topic::kCameraFrame, "frame", [&](const msg::CameraFrame& f, const auto& info) {
        if (!from(plant_node, info)) return;
        std::lock_guard<std::mutex> lock(mutex);
        frames.emplace(f.camera_id().to_string(), f);
      });

  PlantSimulator sim(model);
  const double step = model.config().integration.step;
  CameraPublisher publisher(cams, step, plant_node);
  ASSERT_TRUE(frame_reader->waitForMatch(5000ms, 2));  // one frame writer per camera

  ModelClock clock;
  clock.start(dds::nowNs(), 0.0);
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  long tick = 0;
  std::set<int64_t> frame_stamps;  // stamps of the frame instants handed over
  for (;; ++tick) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (frames.size() == 2) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "no frame from both cameras";
    if (tick > 0) sim.step();
    if (publisher.onStep(tick, sim, clock.stampNs(sim.time()))) frame_stamps.insert(clock.stampNs(sim.time()));
    std::this_thread::sleep_for(1ms);
  }

  for (const auto& [id, f] : frames) {
    EXPECT_EQ(f.width(), 640u) << id;
    EXPECT_EQ(f.height(), 480u) << id;
    EXPECT_EQ(f.encoding().to_string(), "mono8") << id;
    EXPECT_DOUBLE_EQ(f.exposure_time(), 2e-3) << id;
    ASSERT_EQ(f.data().size(), 640u * 480u) << id;
    EXPECT_EQ(frame_stamps.count(f.header().stamp_ns()), 1u) << id << ": stamp is not a frame instant's";
  }
  // camera0: the head (centre k = -2.25 mm along the vertical axis) projects to a dark disc of ~15 px radius;
  // the image corner is backlight.
  const msg::CameraFrame& f0 = frames.at("camera0");
  const cv::Point2d head = cam0.project(Eigen::Vector3d(0, 0, -2.25e-3));
  auto at = [&](int u, int v) { return static_cast<int>(f0.data()[static_cast<std::size_t>(v) * 640 + u]); };
  int darkest = 255;
  for (int dv = -3; dv <= 3; ++dv)
    for (int du = -3; du <= 3; ++du) darkest = std::min(darkest, at(cvRound(head.x) + du, cvRound(head.y) + dv));
  EXPECT_LT(darkest, 80) << "head at pixel " << head;
  long dark = 0;
  for (uint8_t p : f0.data()) dark += p < 100;
  EXPECT_GT(dark, 500);       // the head alone is ~700 px, the helix more
  EXPECT_LT(dark, 640 * 48);  // but it is a small object on the backlight
  EXPECT_GT(at(20, 20), 150);
  EXPECT_GT(publisher.framesPublished(), 0u);
  EXPECT_LE(plant_node.counter("frames_published"), publisher.framesPublished());  // flushed at frame instants

  // A late joiner still gets both calibrations (transient-local, one writer per camera).
  std::map<std::string, msg::CameraCalibration> cals;
  auto cal_reader = viewer.makeReader<msg::CameraCalibrationPubSubType>(
      dds::topic::kCameraCalibration, "state", [&](const msg::CameraCalibration& c, const auto& info) {
        if (!from(plant_node, info)) return;
        std::lock_guard<std::mutex> lock(mutex);
        cals.emplace(c.camera_id().to_string(), c);
      });
  const auto cal_deadline = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (cals.size() == 2) break;
    }
    ASSERT_LT(std::chrono::steady_clock::now(), cal_deadline) << "calibrations missing at the late joiner";
    std::this_thread::sleep_for(5ms);
  }
  const msg::CameraCalibration& c0 = cals.at("camera0");
  EXPECT_EQ(c0.width(), 640u);
  EXPECT_EQ(c0.height(), 480u);
  for (int i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(c0.camera_matrix()[i], cam0.K.val[i]) << i;
    EXPECT_DOUBLE_EQ(c0.rotation()[i], cam0.R.val[i]) << i;
  }
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(c0.distortion()[i], cam0.distortion[i]) << i;
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(c0.translation()[i], cam0.t[i]) << i;
  // deploy/config/cameras/camera0.yaml as written: f = 8000 px, camera at (0, -0.25, 0).
  EXPECT_DOUBLE_EQ(c0.camera_matrix()[0], 8000.0);
  EXPECT_DOUBLE_EQ(c0.translation()[2], 0.25);
}

TEST_F(CameraDds, EveryFrameStampIsTheStampOfAGroundTruthSampleOfTheSameInstant) {
  PlantConfig cfg = testing::seedPlant(Vec3::UnitZ());
  cfg.cameras_file = configPath("cameras.yaml");
  const PlantModel model(cfg);
  const PlantCameras cams = loadPlantCameras(model.config());

  dds::Node plant_node("plant-stamp-test");
  dds::Node viewer("viewer-stamp-test");
  std::mutex mutex;
  std::map<int64_t, double> truth;  // stamp -> sim_time
  std::vector<int64_t> frame_stamps;
  auto truth_reader = viewer.makeReader<msg::DeviceStatePubSubType>(
      dds::topic::kGroundTruth, "stream", [&](const msg::DeviceState& s, const auto& info) {
        if (!from(plant_node, info)) return;
        std::lock_guard<std::mutex> lock(mutex);
        truth[s.header().stamp_ns()] = s.sim_time();
      });
  auto frame_reader = viewer.makeReader<msg::CameraFramePubSubType>(
      dds::topic::kCameraFrame, "frame", [&](const msg::CameraFrame& f, const auto& info) {
        if (!from(plant_node, info)) return;
        std::lock_guard<std::mutex> lock(mutex);
        if (f.camera_id().to_string() == "camera0") frame_stamps.push_back(f.header().stamp_ns());
      });
  {
    CameraPublisher publisher(cams, model.config().integration.step, plant_node);
    PlantDdsService service(model, plant_node, &publisher);
    ASSERT_TRUE(truth_reader->waitForMatch(5000ms));
    ASSERT_TRUE(frame_reader->waitForMatch(5000ms, 2));
    PlantRunOptions run;
    run.duration = 0.5;  // 16 frame instants at 30 frames/s
    run.realtime = true;
    ASSERT_EQ(service.run(run), 0);
  }
  std::this_thread::sleep_for(100ms);  // the last frames in flight
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(frame_stamps.size(), 3u) << truth.size() << " ground-truth samples";
  const FrameSchedule schedule(30.0, model.config().integration.step);
  std::size_t matched = 0;
  std::string unmatched;
  for (const int64_t stamp : frame_stamps) {
    // The same instant: within 1 us (a different model step would be 1 ms away). The stamp arithmetic
    // (wall epoch + model time in ns) may round the last nanosecond differently on the two paths.
    auto it = truth.lower_bound(stamp - 1000);
    if (it != truth.end() && std::llabs(it->first - stamp) > 1000) it = truth.end();
    if (it == truth.end()) {
      const auto next = truth.lower_bound(stamp);
      const std::string gap = next == truth.end() ? "none" : std::to_string(next->first - stamp) + " ns later";
      unmatched += " " + std::to_string(stamp) + " (next ground truth " + gap + ")";
      continue;
    }
    ++matched;
    // That ground-truth sample is of a frame instant: sim_time = tickOf(k) steps for some frame k.
    const long tick = std::lround(it->second / model.config().integration.step);
    const uint64_t k = static_cast<uint64_t>(std::floor(tick * model.config().integration.step * 30.0 + 1e-6));
    EXPECT_EQ(schedule.tickOf(k), tick) << "sim_time " << it->second;
  }
  // Best-effort delivery may lose a ground-truth sample now and then; a wrong stamp would match none.
  EXPECT_GE(matched, frame_stamps.size() * 9 / 10)
      << matched << " of " << frame_stamps.size() << " frames; unmatched:" << unmatched;
}

}  // namespace
}  // namespace rotamag::plant

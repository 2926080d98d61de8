// Recorded video: rendered frames written with cv::VideoWriter (FFV1, lossless, in .mkv — works with Debian's
// OpenCV 4.6 FFmpeg backend; MJPG loses up to ~60 grey levels on noise), read back through cv::VideoCapture
// (VideoSource) into the pipeline; the trajectory is recovered within the same 50 um bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/videoio.hpp>

#include "rotamag/vision/localizer.h"
#include "rotamag/vision/video_source.h"
#include "vision_test_util.h"

using namespace rotamag::camera;
using namespace rotamag::vision;
using rotamag::vision::test::Scene;

namespace {

void pathAt(double t, DevicePlacement& d) {
  d.position = {-4e-3 + 2e-3 * t, 1e-3 * std::sin(t), 0.5e-3 * t};
  d.orientation = test::orientationAlong({1, 0.4 * std::cos(t), 0.3}, 4.0 * t);
}

}  // namespace

TEST(VisionVideo, RecordedFfv1RoundTripRecoversTrajectory) {
  const std::string dir = std::string(ROTAMAG_VISION_TEST_TMP) + "/video";
  std::filesystem::create_directories(dir);
  Scene scene;
  const int frames = 90;
  const double fps = 30.0;
  std::vector<std::string> files;
  {
    std::vector<cv::VideoWriter> writers;
    for (const auto& c : scene.rig.cameras) {
      files.push_back(dir + "/" + c.model.camera_id + ".mkv");
      writers.emplace_back(files.back(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), fps,
                           cv::Size(c.model.width, c.model.height), false);
      ASSERT_TRUE(writers.back().isOpened()) << files.back();
    }
    for (int k = 0; k < frames; ++k) {
      DevicePlacement d;
      pathAt(k / fps, d);
      const auto& f = scene.render({d});
      for (size_t c = 0; c < writers.size(); ++c) writers[c].write(f[c]);
    }
  }
  std::vector<VideoInput> inputs;
  for (const auto& f : files) inputs.push_back({f, -1});
  const int64_t start = 1'700'000'000'000'000'000LL;
  VideoSource source(inputs, 0.0, start);
  EXPECT_DOUBLE_EQ(source.frameRate(), fps);
  DeviceConfig dev;
  dev.device_id = "swimmer1";
  Localizer loc(scene.rig.models(), {dev}, LocalizerSettings{}, scene.rig.render);
  std::vector<cv::Mat> in;
  int64_t stamp = 0;
  int k = 0, n = 0;
  double sq = 0;
  while (source.read(in, stamp)) {
    EXPECT_EQ(stamp, start + static_cast<int64_t>(k * 1e9 / fps));
    const auto& poses = loc.process(stamp, in);
    DevicePlacement d;
    pathAt(k / fps, d);
    if (k >= 3) {
      ASSERT_EQ(poses.size(), 1u) << "frame " << k;
      EXPECT_EQ(poses[0].frame_stamp_ns, stamp);
      sq += (poses[0].position - d.position).squaredNorm();
      ++n;
    }
    ++k;
  }
  EXPECT_EQ(k, frames);
  const double rms = std::sqrt(sq / n);
  std::printf("video (FFV1 .mkv) trajectory: O_h RMS %.1f um over %d frames\n", rms * 1e6, n);
  EXPECT_LT(rms, 50e-6);
}

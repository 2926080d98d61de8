// Recording and replay (issue 11, docs/recording.md) with the real `rotamag` executable as child processes:
//  - RoundTrip: a publisher in this test sends known samples (2 x 30 fps 640x480 frames, velocity commands, a
//    calibration, field setpoints); `rotamag record` writes them; an independent reader (@mcap/core and
//    @foxglove/omgidl-serialization under node, tests/mcap_reader) reads every channel, schema and message and
//    decodes each against its omgidl schema; the velocity commands' fields equal the sent values there and in
//    `rotamag export --csv`; `rotamag replay` publishes the same bytes on the next domain at the recorded pace,
//    holding back the field setpoints (actuation) unless --include-actuation.
//  - LocalizationReproducesPoses: frames recorded from the simulated bench, replayed into a second localization
//    on another domain, give the recorded poses again.
//  - PlannerReproducesSetpoints: poses and the goal recorded from a closed-loop hold, replayed into a second
//    planner, give its recorded field setpoints again.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rotamag/dds/node.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/record/mcap_reader.h"
#include "support/bench_stack.h"
#include "support/service_process.h"

namespace {

namespace msg = rotamag::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rotamag::testing::binDir;
using rotamag::testing::slurp;
using rotamag::testing::ddsEnvironment;
using rotamag::testing::scratchDir;
using rotamag::testing::ServiceProcess;
using rotamag::testing::sourceDir;

int domainId() {
  const char* d = std::getenv("ROTAMAG_DOMAIN_ID");
  return d ? std::atoi(d) : 0;
}

// A DDS node on another domain than the test's (the replay's), made with that domain in the environment.
std::unique_ptr<rotamag::dds::Node> nodeOnDomain(int domain, const std::string& name) {
  const std::string saved_domain = std::getenv("ROTAMAG_DOMAIN_ID") ? std::getenv("ROTAMAG_DOMAIN_ID") : "";
  const std::string saved_clock = std::getenv("ROTAMAG_CLOCK") ? std::getenv("ROTAMAG_CLOCK") : "";
  setenv("ROTAMAG_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  setenv("ROTAMAG_CLOCK", "wall", 1);  // the replay is paced on the wall clock
  auto node = std::make_unique<rotamag::dds::Node>(name);
  setenv("ROTAMAG_DOMAIN_ID", saved_domain.c_str(), 1);
  if (saved_clock.empty()) unsetenv("ROTAMAG_CLOCK"); else setenv("ROTAMAG_CLOCK", saved_clock.c_str(), 1);
  return node;
}

// Runs `rotamag args...` to the end (bounded), output in `log`; returns its exit status.
int runRotamag(const std::vector<std::string>& args, const std::string& log, std::map<std::string, std::string> env = {},
               double limit_s = 120) {
  std::vector<std::string> argv{binDir() + "/rotamag"};
  argv.insert(argv.end(), args.begin(), args.end());
  auto e = ddsEnvironment();
  for (const auto& [k, v] : env) e[k] = v;
  ServiceProcess p("rotamag " + args.front(), argv, e, log);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int64_t>(limit_s * 1000));
  while (p.running() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(50ms);
  return p.stop(1.0);
}

// Waits (bounded) until a log shows `pattern`.
bool waitForLog(const std::string& path, const std::string& pattern, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (slurp(path).find(pattern) != std::string::npos) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

// "recorded TOPIC: N messages, B bytes, L lost" from the recorder's summary.
std::pair<long, long> recordedCount(const std::string& log, const std::string& topic) {
  std::smatch m;
  const std::regex re("recorded " + topic + ": ([0-9]+) messages, [0-9]+ bytes, ([0-9]+) lost");
  if (!std::regex_search(log, m, re)) return {-1, -1};
  return {std::stol(m[1]), std::stol(m[2])};
}

// CPU time (user + system) a process has used so far [s], from /proc/PID/stat.
double cpuSeconds(pid_t pid) {
  std::istringstream in(slurp("/proc/" + std::to_string(pid) + "/stat"));
  std::string field;
  double ticks = 0;
  for (int i = 1; i <= 15 && in >> field; ++i)
    if (i == 14 || i == 15) ticks += std::stod(field);
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

template <class PubSub>
typename PubSub::type decode(const std::vector<uint8_t>& bytes) {
  PubSub ps;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  typename PubSub::type sample;
  if (!ps.deserialize(&payload, &sample)) throw std::runtime_error("recorded sample does not deserialize");
  return sample;
}

// Every message of `topic` in a recording, decoded with the generated type.
template <class PubSub>
std::vector<typename PubSub::type> recorded(const std::string& file, const std::string& topic) {
  rotamag::record::McapReader r(file);
  rotamag::record::McapMessage m;
  std::vector<typename PubSub::type> out;
  while (r.next(m)) {
    const auto* c = r.channelOf(topic);
    if (c != nullptr && c->id == m.channel_id) out.push_back(decode<PubSub>(m.data));
  }
  return out;
}

msg::CameraFrame makeFrame(int camera, int k) {
  msg::CameraFrame f;
  f.camera_id("camera" + std::to_string(camera));
  f.header().frame_id(f.camera_id());
  f.width(640);
  f.height(480);
  f.encoding("mono8");
  f.exposure_time(0.002);
  f.data().resize(640 * 480);
  for (size_t i = 0; i < f.data().size(); ++i) f.data()[i] = static_cast<uint8_t>((i * 7 + k * 13 + camera) & 0xff);
  return f;
}

msg::VelocityCommand velocity(int i) {
  msg::VelocityCommand v;
  v.device_id("swimmer1");
  v.velocity().x(1e-4 * i + 1.0 / 3.0 * 1e-5);  // not short decimals: the round trip must be exact
  v.velocity().y(-2e-4 * i);
  v.velocity().z(std::sqrt(2.0) * 1e-4);
  return v;
}

TEST(RecordReplay, RoundTripThroughAnIndependentReaderAndReplay) {
  const std::string scratch = scratchDir("RecordReplay.RoundTrip");
  const std::string file = scratch + "/run.mcap";
  const std::string plant_yaml = sourceDir() + "/deploy/config/plant.yaml";
  const std::string node_script = std::string(ROTAMAG_MCAP_READER_DIR) + "/check_recording.mjs";
  ASSERT_TRUE(fs::exists(std::string(ROTAMAG_MCAP_READER_DIR) + "/node_modules/@mcap/core"))
      << "the independent reader is not installed: npm ci in " << ROTAMAG_MCAP_READER_DIR
      << " (the ctest fixture mcap_reader_npm_ci does it)";

  rotamag::dds::Node pub("record-test-publisher");
  auto frames = pub.makeWriter<msg::CameraFramePubSubType>(rotamag::dds::topic::kCameraFrame, "frame");
  auto calibration = pub.makeWriter<msg::CameraCalibrationPubSubType>(rotamag::dds::topic::kCameraCalibration, "state");
  auto velocities = pub.makeWriter<msg::VelocityCommandPubSubType>(rotamag::dds::topic::kVelocityCommand, "command");
  auto setpoints = pub.makeWriter<msg::RotatingFieldSetpointPubSubType>(rotamag::dds::topic::kFieldSetpoint, "setpoint");

  const std::string record_log = scratch + "/record.log";
  auto recorder = std::make_unique<ServiceProcess>(
      "record", std::vector<std::string>{binDir() + "/rotamag", "record", "-o", file, "--config", plant_yaml},
      ddsEnvironment(), record_log);
  for (const char* t : {"camera/frame", "camera/calibration", "device/velocity_command", "field/setpoint"})
    ASSERT_TRUE(waitForLog(record_log, std::string("recording 'rotamag/") + t + "'", 30s)) << slurp(record_log);
  ASSERT_TRUE(frames->waitForMatch(10s) && calibration->waitForMatch(10s) && velocities->waitForMatch(10s) &&
              setpoints->waitForMatch(10s));

  msg::CameraCalibration cal;
  cal.camera_id("camera0");
  cal.width(640);
  cal.height(480);
  ASSERT_TRUE(calibration->write(cal));
  for (int i = 0; i < 2; ++i) {
    msg::RotatingFieldSetpoint sp;
    sp.magnitude(0.004 * (i + 1));
    sp.enable(true);
    ASSERT_TRUE(setpoints->write(sp));
  }
  // 3 s of two cameras at 30 fps, and ten velocity commands among them.
  constexpr int kFramesPerCamera = 90;
  const double cpu0 = cpuSeconds(recorder->pid());
  const auto t0 = std::chrono::steady_clock::now();
  int sent_velocities = 0;
  for (int k = 0; k < kFramesPerCamera; ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(k * 33333));
    for (int cam = 0; cam < 2; ++cam) {
      auto f = makeFrame(cam, k);
      ASSERT_TRUE(frames->write(f));
    }
    if (k % 9 == 0) {
      auto v = velocity(sent_velocities++);
      ASSERT_TRUE(velocities->write(v));
    }
  }
  std::this_thread::sleep_for(500ms);
  const double cpu = cpuSeconds(recorder->pid()) - cpu0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // docs/performance.md "Recording": the recorder's share of a core while 2 x 30 fps 640x480 frames come in.
  std::cout << "recorder CPU " << cpu << " s over " << wall << " s of 2 x 30 fps 640x480 (" << 100 * cpu / wall
            << " % of one core, " << 1e3 * cpu / (2 * kFramesPerCamera) << " ms per frame)" << std::endl;
  EXPECT_EQ(recorder->stop(10.0), 0) << slurp(record_log);
  recorder.reset();
  const std::string rec = slurp(record_log);
  const auto [frame_count, frame_lost] = recordedCount(rec, "rotamag/camera/frame");
  // Best-effort frames on this shared machine: every one is expected (docs/performance.md measures the margin);
  // the counts are judged on the sequence numbers the recorder saw.
  EXPECT_EQ(frame_count, 2 * kFramesPerCamera) << rec;
  EXPECT_EQ(frame_lost, 0) << rec;
  EXPECT_EQ(recordedCount(rec, "rotamag/device/velocity_command").first, sent_velocities) << rec;
  EXPECT_EQ(recordedCount(rec, "rotamag/field/setpoint").first, 2) << rec;

  // The independent reader.
  const std::string out = scratch + "/check.json", err = scratch + "/check.err";
  const std::string cmd = "node '" + node_script + "' '" + file + "' --dump rotamag/device/velocity_command > '" + out +
                          "' 2> '" + err + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(err);
  const nlohmann::json check = nlohmann::json::parse(slurp(out));
  const auto& ch = check["channels"];
  ASSERT_TRUE(ch.contains("rotamag/camera/frame")) << check.dump();
  EXPECT_EQ(ch["rotamag/camera/frame"]["schema"], "rotamag::msg::CameraFrame");
  EXPECT_EQ(ch["rotamag/camera/frame"]["count"], frame_count);
  EXPECT_EQ(ch["rotamag/camera/calibration"]["count"], 1);
  EXPECT_EQ(ch["rotamag/field/setpoint"]["count"], 2);
  const auto& dumped = ch["rotamag/device/velocity_command"]["dumped"];
  ASSERT_EQ(dumped.size(), static_cast<size_t>(sent_velocities));
  for (int i = 0; i < sent_velocities; ++i) {
    const msg::VelocityCommand v = velocity(i);
    const auto& got = dumped[i]["value"];
    EXPECT_EQ(got["device_id"], "swimmer1");
    EXPECT_EQ(got["velocity"]["x"].get<double>(), v.velocity().x()) << i;
    EXPECT_EQ(got["velocity"]["y"].get<double>(), v.velocity().y()) << i;
    EXPECT_EQ(got["velocity"]["z"].get<double>(), v.velocity().z()) << i;
    EXPECT_EQ(got["header"]["seq"], std::to_string(i + 1));  // the Node numbers its samples from 1
    // publish time = the source time stamp; log time = receive time, after it
    EXPECT_LE(std::stoull(dumped[i]["publishTime"].get<std::string>()), std::stoull(dumped[i]["logTime"].get<std::string>()));
  }
  ASSERT_TRUE(check["metadata"].contains("config"));
  EXPECT_EQ(check["metadata"]["config"]["content"], slurp(plant_yaml));
  EXPECT_EQ(check["metadata"]["rotamag"]["domain"], std::to_string(domainId()));

  // export --csv: the same values, exact (shortest round-trip decimals).
  const std::string csv = scratch + "/velocity.csv";
  ASSERT_EQ(runRotamag({"export", file, "--topic", "rotamag/device/velocity_command", "--csv", "-o", csv},
                       scratch + "/export.log"), 0) << slurp(scratch + "/export.log");
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("log_time_ns,publish_time_ns,header.stamp_ns,header.seq,header.frame_id,device_id,velocity.x,velocity.y,velocity.z", 0), 0u) << header;
  for (int i = 0; i < sent_velocities; ++i) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    ASSERT_GE(cells.size(), 9u) << line;
    EXPECT_EQ(std::stod(cells[6]), velocity(i).velocity().x()) << line;
    EXPECT_EQ(std::stod(cells[8]), velocity(i).velocity().z()) << line;
  }

  // replay onto the next domain (the default): same bytes, recorded pace, actuation held back.
  const int replay_domain = domainId() + 1;
  auto sub = nodeOnDomain(replay_domain, "replay-test-subscriber");
  std::mutex m;
  std::vector<std::pair<std::chrono::steady_clock::time_point, msg::CameraFrame>> got_frames;
  std::vector<msg::VelocityCommand> got_velocities;
  int got_setpoints = 0;
  auto rf = sub->makeReader<msg::CameraFramePubSubType>(rotamag::dds::topic::kCameraFrame, "frame",
      [&](const msg::CameraFrame& f, const auto&) {
        std::lock_guard<std::mutex> l(m);
        got_frames.emplace_back(std::chrono::steady_clock::now(), f);
      });
  auto rv = sub->makeReader<msg::VelocityCommandPubSubType>(rotamag::dds::topic::kVelocityCommand, "command",
      [&](const msg::VelocityCommand& v, const auto&) {
        std::lock_guard<std::mutex> l(m);
        got_velocities.push_back(v);
      });
  auto rs = sub->makeReader<msg::RotatingFieldSetpointPubSubType>(rotamag::dds::topic::kFieldSetpoint, "setpoint",
      [&](const msg::RotatingFieldSetpoint&, const auto&) {
        std::lock_guard<std::mutex> l(m);
        ++got_setpoints;
      });
  const std::string replay_log = scratch + "/replay.log";
  ASSERT_EQ(runRotamag({"replay", file, "--match-wait", "3"}, replay_log), 0) << slurp(replay_log);
  std::this_thread::sleep_for(300ms);
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_NE(slurp(replay_log).find("not replayed: rotamag/field/setpoint"), std::string::npos) << slurp(replay_log);
    EXPECT_EQ(got_setpoints, 0);
    ASSERT_EQ(got_velocities.size(), static_cast<size_t>(sent_velocities));
    for (int i = 0; i < sent_velocities; ++i) {
      EXPECT_EQ(got_velocities[i].velocity().x(), velocity(i).velocity().x());
      EXPECT_EQ(got_velocities[i].header().seq(), static_cast<uint64_t>(i + 1));  // the recorded bytes, not renumbered
    }
    EXPECT_EQ(static_cast<long>(got_frames.size()), frame_count);
    ASSERT_GE(got_frames.size(), 2u);
    for (size_t i = 0; i < got_frames.size(); i += 37) {  // pixels as sent
      const auto& f = got_frames[i].second;
      const int cam = f.camera_id() == "camera1" ? 1 : 0;
      const int k = (static_cast<int>(f.header().seq()) - 1) / 2;  // one writer numbers both cameras' frames
      EXPECT_TRUE(f.data() == makeFrame(cam, k).data()) << "frame " << i << " (" << f.camera_id() << ", k " << k << ")";
    }
    // The recorded pace: the frames were sent over (90 - 1) / 30 s.
    const double span = std::chrono::duration<double>(got_frames.back().first - got_frames.front().first).count();
    EXPECT_NEAR(span, (kFramesPerCamera - 1) / 30.0, 0.15) << "replayed frames span " << span << " s";
  }

  // Actuation only when asked for, and never by naming it alone.
  EXPECT_EQ(runRotamag({"replay", file, "--topics", "rotamag/field/setpoint"}, scratch + "/replay2.log"), 2);
  EXPECT_NE(slurp(scratch + "/replay2.log").find("--include-actuation"), std::string::npos);
  ASSERT_EQ(runRotamag({"replay", file, "--topics", "rotamag/field/setpoint", "--include-actuation", "--match-wait", "3",
                        "--rate", "4"}, scratch + "/replay3.log"), 0) << slurp(scratch + "/replay3.log");
  std::this_thread::sleep_for(300ms);
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(got_setpoints, 2);
}

// Starts `rotamag record` for `topics` on the test's domain and waits (bounded) until it records each.
std::unique_ptr<ServiceProcess> startRecorder(const std::string& file, const std::vector<std::string>& topics,
                                              const std::string& log) {
  std::vector<std::string> argv{binDir() + "/rotamag", "record", "-o", file, "--topics"};
  argv.insert(argv.end(), topics.begin(), topics.end());
  auto p = std::make_unique<ServiceProcess>("record", argv, ddsEnvironment(), log);
  for (const auto& t : topics)
    if (!waitForLog(log, "recording '" + t + "'", 60s)) throw std::runtime_error("recorder did not take up " + t + ":\n" + slurp(log));
  return p;
}

// A service of the bench started again on the replay domain, paced on the wall clock.
std::unique_ptr<ServiceProcess> serviceOnDomain(const std::string& exe, const std::string& config, int domain,
                                                const std::string& log) {
  auto env = ddsEnvironment();
  env["ROTAMAG_DOMAIN_ID"] = std::to_string(domain);
  env["ROTAMAG_CLOCK"] = "wall";
  return std::make_unique<ServiceProcess>(exe, std::vector<std::string>{binDir() + "/" + exe, "--config", config}, env, log);
}

// Frames recorded from the simulated bench (lock-step: the localization saw every frame set, and so did the
// recorder, which took up the topics before model time started) replayed at half speed into a second
// localization on the replay domain: its poses equal the recorded ones frame by frame. The pipeline (blob
// detection, triangulation, Kalman tracker on frame time stamps) is deterministic given the same frames in the
// same order, so the bound is 1 um and the difference is expected to be exactly 0.
TEST(RecordReplay, ReplayedFramesReproduceTheLocalizedPoses) {
  rotamag::testing::StackOptions o;
  o.name = "RecordReplay.Localization";
  o.start_planner = false;
  o.start_localization = true;
  rotamag::testing::BenchStack s(o);
  const std::string file = s.scratch() + "/frames.mcap";
  const std::string frame_topic = rotamag::dds::topic::kCameraFrame, pose_topic = rotamag::dds::topic::kDevicePose;
  auto recorder = startRecorder(file, {frame_topic, rotamag::dds::topic::kCameraCalibration, pose_topic},
                                s.scratch() + "/record.log");
  s.waitReady(60);
  s.advance(3.0);
  ASSERT_EQ(recorder->stop(10.0), 0) << slurp(s.scratch() + "/record.log");
  recorder.reset();
  const auto poses = recorded<msg::DevicePosePubSubType>(file, pose_topic);
  const size_t frames = recorded<msg::CameraFramePubSubType>(file, frame_topic).size();
  ASSERT_GE(poses.size(), 60u) << slurp(s.scratch() + "/record.log");  // 3 s at the rig's 30 frame sets/s
  ASSERT_GE(frames, 2 * poses.size());

  const int replay_domain = domainId() + 1;
  auto loc = serviceOnDomain("rotamag-localization", s.scratch() + "/localization.yaml", replay_domain,
                             s.scratch() + "/localization2.log");
  auto sub = nodeOnDomain(replay_domain, "replay-test-subscriber");
  std::mutex m;
  std::map<int64_t, msg::DevicePose> replayed;  // by frame stamp
  auto reader = sub->makeReader<msg::DevicePosePubSubType>(pose_topic, "stream", [&](const msg::DevicePose& p, const auto&) {
    std::lock_guard<std::mutex> l(m);
    replayed[p.frame_stamp_ns()] = p;
  });
  ASSERT_TRUE(reader->waitForMatch(30s)) << loc->logTail();
  const std::string log = s.scratch() + "/replay.log";
  // A quarter of the recorded pace: the frames are best effort into a keep-last reader on the wall clock, and beside
  // another test on 2 cores a localization at half pace skipped 9 of 118 frame sets (stop 18's suite).
  ASSERT_EQ(runRotamag({"replay", file, "--domain", std::to_string(replay_domain), "--rate", "0.25", "--topics", frame_topic,
                        rotamag::dds::topic::kCameraCalibration, "--match-wait", "3"}, log, {}, 600), 0) << slurp(log);
  std::this_thread::sleep_for(500ms);
  std::lock_guard<std::mutex> l(m);
  size_t matched = 0;
  double worst = 0;
  for (const auto& p : poses) {
    auto it = replayed.find(p.frame_stamp_ns());
    if (it == replayed.end()) continue;
    ++matched;
    const double d = std::hypot(p.position().x() - it->second.position().x(), p.position().y() - it->second.position().y(),
                                p.position().z() - it->second.position().z());
    worst = std::max(worst, d);
    EXPECT_EQ(p.device_id(), it->second.device_id());
  }
  std::cout << "replayed localization: " << matched << " of " << poses.size() << " recorded poses reproduced, worst "
            << worst * 1e6 << " um" << std::endl;
  EXPECT_GE(matched, poses.size() * 95 / 100) << "replayed " << replayed.size() << "\n" << loc->logTail();
  EXPECT_LE(worst, 1e-6);
}

// Poses, velocity commands and the goal recorded from a closed-loop move on the simulated bench, replayed at the
// recorded pace into a second planner on the replay domain: the setpoints it computes from each replayed pose
// (matched by the pose's frame stamp, which each closed-loop setpoint carries) equal the recorded ones within
// the stated tolerance. Not exactly: the planner integrates the position error over its own clock's time
// (model time on the bench, the wall clock in the replay), so the integral and the path follower's progress
// differ by the replay's timing jitter.
TEST(RecordReplay, ReplayedPosesReproduceThePlannerSetpoints) {
  rotamag::testing::StackOptions o;
  o.name = "RecordReplay.Planner";
  o.start_localization = true;
  rotamag::testing::BenchStack s(o);
  const std::string file = s.scratch() + "/poses.mcap";
  namespace topic = rotamag::dds::topic;
  auto recorder = startRecorder(file, {topic::kDevicePose, topic::kPositionGoal, topic::kVelocityCommand, topic::kFieldSetpoint},
                                s.scratch() + "/record.log");
  s.waitReady(60);
  s.sendVelocity(rotamag::Vec3::Zero());
  s.advance(1.0);
  const rotamag::Vec3 p0 = rotamag::testing::positionNow(s);
  rotamag::testing::sendPathAccepted(s, {{p0 + rotamag::Vec3(1e-3, 0, 0), 0.0}});
  s.advance(4.0);
  ASSERT_EQ(recorder->stop(10.0), 0) << slurp(s.scratch() + "/record.log");
  recorder.reset();
  std::map<int64_t, msg::RotatingFieldSetpoint> original;  // closed-loop setpoints by the frame stamp they used
  for (const auto& sp : recorded<msg::RotatingFieldSetpointPubSubType>(file, topic::kFieldSetpoint))
    if (sp.source_frame_stamp_ns() != 0) original[sp.source_frame_stamp_ns()] = sp;
  ASSERT_GE(original.size(), 60u) << slurp(s.scratch() + "/record.log");

  const int replay_domain = domainId() + 1;
  auto planner = serviceOnDomain("rotamag-field-planner", s.scratch() + "/planner.yaml", replay_domain,
                                 s.scratch() + "/planner2.log");
  auto sub = nodeOnDomain(replay_domain, "replay-test-subscriber");
  std::mutex m;
  std::map<int64_t, msg::RotatingFieldSetpoint> replayed;
  auto reader = sub->makeReader<msg::RotatingFieldSetpointPubSubType>(
      topic::kFieldSetpoint, "setpoint", [&](const msg::RotatingFieldSetpoint& sp, const auto&) {
        std::lock_guard<std::mutex> l(m);
        if (sp.source_frame_stamp_ns() != 0) replayed[sp.source_frame_stamp_ns()] = sp;
      });
  ASSERT_TRUE(reader->waitForMatch(30s)) << planner->logTail();
  const std::string log = s.scratch() + "/replay.log";
  // Everything recorded but the setpoints (actuation: held back by default).
  // Paced by the samples' stamps: model time, which on this machine runs faster or slower than the wall.
  ASSERT_EQ(runRotamag({"replay", file, "--domain", std::to_string(replay_domain), "--pace", "stamp", "--match-wait", "3"},
                       log, {}, 600), 0)
      << slurp(log);
  std::this_thread::sleep_for(500ms);
  std::lock_guard<std::mutex> l(m);
  std::vector<double> angles, omegas;  // per matched setpoint: axis angle [deg], |dOmega| / |Omega|
  double worst_magnitude = 0;
  for (const auto& [stamp, sp] : original) {
    auto it = replayed.find(stamp);
    if (it == replayed.end()) continue;
    const rotamag::Vec3 a(sp.axis().x(), sp.axis().y(), sp.axis().z());
    const rotamag::Vec3 b(it->second.axis().x(), it->second.axis().y(), it->second.axis().z());
    angles.push_back(rotamag::testing::angleBetweenDeg(a, b));
    omegas.push_back(std::abs(sp.angular_velocity() - it->second.angular_velocity()) / std::abs(sp.angular_velocity()));
    worst_magnitude = std::max(worst_magnitude, std::abs(sp.magnitude() - it->second.magnitude()));
  }
  ASSERT_FALSE(angles.empty()) << planner->logTail();
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * (v.size() - 1))];
  };
  std::cout << "replayed planner: " << angles.size() << " of " << original.size()
            << " closed-loop setpoints reproduced; axis difference median " << quantile(angles, 0.5) << " deg, 90 % "
            << quantile(angles, 0.9) << " deg, max " << quantile(angles, 1.0) << " deg; |dOmega|/Omega median "
            << quantile(omegas, 0.5) << ", 90 % " << quantile(omegas, 0.9) << "; |dB| max " << worst_magnitude << " T"
            << std::endl;
  // A replayed pose that reaches the planner together with the next one is stepped once (step on pose): some
  // setpoints may have no counterpart. Measured on this machine over five runs: 121 of 121 matched, axis difference
  // median 0.02-0.93 deg, 90 % 0.03-1.2 deg, |dOmega|/Omega 90 % 0.03-0.9 %; beside other tests (ctest -j2) median
  // 1.2 deg, 90 % 1.6 deg, 1.2 %: the wall-clock planner's steps slip with the machine's load. Paced by log time instead of the stamps the axis
  // drifted to 15 deg (median ~7 deg): the bounds tell the two apart.
  EXPECT_GE(angles.size(), original.size() * 60 / 100) << planner->logTail();
  EXPECT_LE(quantile(angles, 0.5), 2.0);
  EXPECT_LE(quantile(angles, 0.9), 4.0);
  EXPECT_LE(quantile(omegas, 0.9), 0.03);
  EXPECT_LE(worst_magnitude, 1e-12);  // the magnitude is the configured one, whatever the timing
}

}  // namespace

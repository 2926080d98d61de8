// A replayed topic looks to a DDS tool like the live one (docs/recording.md "Replay rules", docs/decisions.md
// "Replay announces the recorded types"): known samples of three rotamag types (VelocityCommand: nested structs;
// PositionGoal: a sequence of structs; DevicePose: arrays, int64, bool) are recorded by `rotamag record`, replayed
// onto the next domain by `rotamag replay`, and there
//  (a) `rotamag echo`, which learns a type only from the writer's discovery data and TypeLookup, prints samples
//      whose JSON equals, field by field, what the independent reader (tests/mcap_reader: @mcap/core +
//      @foxglove/omgidl-serialization, decoding from the recorded omgidl schema) reads from the first recording;
//  (b) a second `rotamag record` of the replay stores the same schema, type name, TypeIdentifier, TypeObjects and
//      QoS flags per channel, and the same messages (bytes and publish times), as the first recording.
// The replayed file also carries the goals a second time under a type name rotamag was not built with (a lab's
// own type: its channel as `rotamag record` writes one, without omgidl schema), which the replay announces from the
// recording's TypeObjects instead of the compiled ones; echo and the second recorder see that one the same way.
// Before the fix the replay's writers announced no TypeObject: echo gave up ("announce no TypeObject nor
// TypeInformation") and the second recorder recorded nothing.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rotamag/dds/node.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/record/mcap_reader.h"
#include "rotamag/record/mcap_writer.h"
#include "support/service_process.h"

namespace {

namespace msg = rotamag::msg;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using rotamag::testing::binDir;
using rotamag::testing::slurp;
using rotamag::testing::ddsEnvironment;
using rotamag::testing::scratchDir;
using rotamag::testing::ServiceProcess;

int domainId() {
  const char* d = std::getenv("ROTAMAG_DOMAIN_ID");
  return d ? std::atoi(d) : 0;
}

bool waitForLog(const std::string& path, const std::string& pattern, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    if (slurp(path).find(pattern) != std::string::npos) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

bool waitForExit(ServiceProcess& p, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (p.running() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(50ms);
  return !p.running();
}

const char* kTopics[] = {rotamag::dds::topic::kVelocityCommand, rotamag::dds::topic::kPositionGoal,
                         rotamag::dds::topic::kDevicePose};
constexpr int kSamples = 5;

// The goals once more, as a lab type that is not in rotamag's IDL (added to the replayed file by the test).
constexpr const char* kLabTopic = "rotamag/lab/goal";
constexpr const char* kLabType = "lab::msg::PositionGoal";

std::vector<std::string> recordArgs(const std::string& file, bool with_lab_topic) {
  std::vector<std::string> a{binDir() + "/rotamag", "record", "-o", file, "--topics"};
  for (const char* t : kTopics) a.push_back(t);
  if (with_lab_topic) a.push_back(kLabTopic);
  return a;
}

// `from` again, and every goal a second time on kLabTopic as kLabType: same TypeObjects, bytes, times, no schema.
void addLabChannel(const std::string& from, const std::string& to) {
  rotamag::record::McapReader r(from);
  rotamag::record::McapWriter w(to);
  std::map<uint16_t, uint16_t> channel_of;  // `from` channel id -> `to` channel id
  uint16_t goal_from = 0, lab = 0;
  rotamag::record::McapMessage m;
  while (r.next(m)) {
    if (!channel_of.count(m.channel_id)) {
      const auto& c = r.channels().at(m.channel_id);
      const auto& sc = r.schemas().at(c.schema_id);
      channel_of[m.channel_id] = w.addChannel(w.addSchema(sc.name, sc.encoding, sc.data), c.topic, c.message_encoding,
                                              c.metadata);
      if (c.topic == rotamag::dds::topic::kPositionGoal) {
        auto md = c.metadata;
        md["dds_type"] = kLabType;
        goal_from = m.channel_id;
        lab = w.addChannel(0, kLabTopic, c.message_encoding, md);
      }
    }
    w.write(channel_of[m.channel_id], m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
    if (m.channel_id == goal_from) w.write(lab, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
  }
  w.close();
}

// Known values that are not short decimals (an exact round trip is asked for).
msg::VelocityCommand velocity(int i) {
  msg::VelocityCommand v;
  v.device_id("swimmer1");
  v.velocity().x(1e-4 * i + 1.0 / 3.0 * 1e-5);
  v.velocity().y(-std::sqrt(2.0) * 1e-4);
  v.velocity().z(std::exp(-i) * 1e-5);
  v.command_id(1000 + i);
  v.timeout(0.25);
  return v;
}

msg::PositionGoal goal(int i) {
  msg::PositionGoal g;
  g.device_id("swimmer1");
  for (int k = 0; k <= i; ++k) {
    msg::Waypoint w;
    w.position().x(1e-3 * k / 7.0);
    w.position().y(-1e-3 * i / 3.0);
    w.position().z(2e-4);
    w.speed(k % 2 ? 1.0 / 9.0 * 1e-3 : 0.0);
    g.waypoints().push_back(w);
  }
  g.tolerance(5e-5);
  g.hold_last(i % 2 == 0);
  g.command_id(2000 + i);
  return g;
}

msg::DevicePose pose(int i) {
  msg::DevicePose p;
  p.frame_stamp_ns(1'700'000'000'123'456'789LL + i * 33'333'333LL);
  p.processing_latency(0.0041 + i * 1e-5);
  p.device_id("swimmer1");
  p.track_id(7);
  p.position().x(1e-3 / 3.0 * i);
  for (int k = 0; k < 9; ++k) p.position_covariance()[k] = (k % 4 == 0) ? 1e-10 * (i + 1) : 0.0;
  p.axis().x(1.0);
  p.axis_valid(i % 2 == 1);
  p.confidence(0.9 - 0.01 * i);
  return p;
}

// The independent reader's JSON of a value (BigInt as a decimal string, typed arrays by length) against echo's
// (64-bit integers as JSON integers): the same members, and each value the same.
void expectSameFields(const json& independent, const json& echoed, const std::string& path) {
  if (independent.is_object() && independent.contains("typed_array_length")) {
    ASSERT_TRUE(echoed.is_array()) << path;
    EXPECT_EQ(echoed.size(), independent["typed_array_length"].get<size_t>()) << path;
    return;
  }
  if (independent.is_object()) {
    ASSERT_TRUE(echoed.is_object()) << path << ": " << echoed.dump();
    EXPECT_EQ(echoed.size(), independent.size()) << path << ": " << echoed.dump();
    for (const auto& [k, v] : independent.items()) {
      ASSERT_TRUE(echoed.contains(k)) << path << "." << k << " missing in " << echoed.dump();
      expectSameFields(v, echoed[k], path + "." + k);
    }
  } else if (independent.is_array()) {
    ASSERT_TRUE(echoed.is_array()) << path;
    ASSERT_EQ(echoed.size(), independent.size()) << path;
    for (size_t i = 0; i < independent.size(); ++i) expectSameFields(independent[i], echoed[i], path + "[" + std::to_string(i) + "]");
  } else if (independent.is_string() && echoed.is_number_integer()) {
    EXPECT_EQ(echoed.dump(), independent.get<std::string>()) << path;  // a 64-bit integer
  } else if (independent.is_number()) {
    ASSERT_TRUE(echoed.is_number()) << path;
    EXPECT_EQ(echoed.get<double>(), independent.get<double>()) << path;  // exact
  } else {
    EXPECT_EQ(echoed, independent) << path;
  }
}

// The JSON lines of an echo log (its diagnostics start with "rotamag echo:").
std::vector<json> echoedSamples(const std::string& log) {
  std::vector<json> out;
  std::istringstream in(slurp(log));
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == '{') out.push_back(json::parse(line));
  }
  return out;
}

struct Recording {
  std::map<std::string, rotamag::record::McapChannel> channels;  // by topic
  std::map<std::string, rotamag::record::McapSchema> schemas;    // by topic
  std::map<std::string, std::vector<rotamag::record::McapMessage>> messages;
};

Recording readRecording(const std::string& file) {
  rotamag::record::McapReader r(file);
  Recording out;
  rotamag::record::McapMessage m;
  std::map<uint16_t, std::string> topic_of;
  while (r.next(m)) {
    if (!topic_of.count(m.channel_id)) topic_of[m.channel_id] = r.channels().at(m.channel_id).topic;
    out.messages[topic_of[m.channel_id]].push_back(m);
  }
  for (const auto& [id, c] : r.channels()) {
    out.channels[c.topic] = c;
    if (r.schemas().count(c.schema_id)) out.schemas[c.topic] = r.schemas().at(c.schema_id);
  }
  return out;
}

TEST(ReplayTypes, EchoAndASecondRecordSeeTheRecordedTypes) {
  const std::string scratch = scratchDir("ReplayTypes");
  const std::string first = scratch + "/first.mcap", second = scratch + "/second.mcap";
  const std::string reader_dir = ROTAMAG_MCAP_READER_DIR;
  ASSERT_TRUE(fs::exists(reader_dir + "/node_modules/@mcap/core"))
      << "the independent reader is not installed: npm ci in " << reader_dir << " (ctest fixture mcap_reader_npm_ci)";

  // 1. The live stream, recorded.
  rotamag::dds::Node pub("replay-types-publisher");
  auto velocities = pub.makeWriter<msg::VelocityCommandPubSubType>(rotamag::dds::topic::kVelocityCommand, "command");
  auto goals = pub.makeWriter<msg::PositionGoalPubSubType>(rotamag::dds::topic::kPositionGoal, "command");
  auto poses = pub.makeWriter<msg::DevicePosePubSubType>(rotamag::dds::topic::kDevicePose, "stream");
  {
    ServiceProcess recorder("record", recordArgs(first, false), ddsEnvironment(), scratch + "/record1.log");
    for (const char* t : kTopics)
      ASSERT_TRUE(waitForLog(recorder.logPath(), std::string("recording '") + t + "'", 15s)) << recorder.logTail();
    ASSERT_TRUE(velocities->waitForMatch(5s) && goals->waitForMatch(5s) && poses->waitForMatch(5s));
    for (int i = 0; i < kSamples; ++i) {
      auto v = velocity(i);
      auto g = goal(i);
      auto p = pose(i);
      ASSERT_TRUE(velocities->write(v) && goals->write(g) && poses->write(p));
      std::this_thread::sleep_for(30ms);
    }
    std::this_thread::sleep_for(300ms);
    ASSERT_EQ(recorder.stop(10.0), 0) << recorder.logTail();
  }
  const Recording a = readRecording(first);
  for (const char* t : kTopics) ASSERT_EQ(a.messages.count(t) ? a.messages.at(t).size() : 0u, size_t{kSamples}) << t;

  const std::string replayed = scratch + "/replayed.mcap";
  addLabChannel(first, replayed);

  // 2. On the replay domain: echo (three topics) and a second recorder, then the replay, which waits 5 s for them to
  // learn the types and match before its first sample.
  auto env = ddsEnvironment();
  env["ROTAMAG_DOMAIN_ID"] = std::to_string(domainId() + 1);
  const std::vector<std::string> echoed_topics{rotamag::dds::topic::kVelocityCommand, rotamag::dds::topic::kPositionGoal,
                                               kLabTopic};
  std::vector<std::unique_ptr<ServiceProcess>> echoes;
  for (size_t k = 0; k < echoed_topics.size(); ++k) {
    echoes.push_back(std::make_unique<ServiceProcess>(
        "echo", std::vector<std::string>{binDir() + "/rotamag", "echo", echoed_topics[k], "-n", std::to_string(kSamples),
                                         "--timeout", "15"},
        env, scratch + "/echo" + std::to_string(k) + ".log"));
  }
  auto recorder2 = std::make_unique<ServiceProcess>("record", recordArgs(second, true), env, scratch + "/record2.log");
  ServiceProcess replay("replay", {binDir() + "/rotamag", "replay", replayed, "--match-wait", "5"},
                        ddsEnvironment(), scratch + "/replay.log");
  ASSERT_TRUE(waitForExit(replay, 20s)) << slurp(replay.logPath());
  EXPECT_EQ(replay.stop(1.0), 0) << slurp(replay.logPath());
  // rotamag's types announced from the compiled TypeObjects, the lab's from the recording (replay_types.h).
  const std::string replay_log = slurp(replay.logPath());
  for (const char* t : kTopics) {
    EXPECT_NE(replay_log.find(std::string(t) + " as rotamag::msg::"), std::string::npos) << replay_log;
  }
  EXPECT_EQ(replay_log.find("(the recording's TypeObject"), replay_log.rfind("(the recording's TypeObject")) << replay_log;
  EXPECT_NE(replay_log.find(std::string(kLabTopic) + " as " + kLabType + " (the recording's TypeObject"),
            std::string::npos) << replay_log;
  for (auto& e : echoes) {
    EXPECT_TRUE(waitForExit(*e, 5s)) << e->logTail();
    EXPECT_EQ(e->stop(1.0), 0) << slurp(e->logPath());
  }
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(recorder2->stop(10.0), 0) << slurp(recorder2->logPath());
  recorder2.reset();

  // (a) echo's JSON = the independent reader's decoding of the first recording, field by field; and the sent values.
  const std::string out = scratch + "/check.json", err = scratch + "/check.err";
  std::string cmd = "node '" + reader_dir + "/check_recording.mjs' '" + first + "'";
  for (const char* t : {rotamag::dds::topic::kVelocityCommand, rotamag::dds::topic::kPositionGoal}) cmd += " --dump " + std::string(t);
  ASSERT_EQ(std::system((cmd + " > '" + out + "' 2> '" + err + "'").c_str()), 0) << slurp(err);
  const json check = json::parse(slurp(out));
  for (size_t k = 0; k < echoed_topics.size(); ++k) {
    const std::string dumped_topic = echoed_topics[k] == kLabTopic ? rotamag::dds::topic::kPositionGoal : echoed_topics[k];
    const auto& dumped = check["channels"][dumped_topic]["dumped"];
    const std::vector<json> echoed = echoedSamples(scratch + "/echo" + std::to_string(k) + ".log");
    ASSERT_EQ(dumped.size(), size_t{kSamples}) << echoed_topics[k];
    ASSERT_EQ(echoed.size(), size_t{kSamples}) << echoed_topics[k] << ": " << slurp(scratch + "/echo" + std::to_string(k) + ".log");
    for (int i = 0; i < kSamples; ++i) {
      SCOPED_TRACE(echoed_topics[k] + " sample " + std::to_string(i));
      expectSameFields(dumped[i]["value"], echoed[i], "");
    }
  }
  const std::vector<json> v = echoedSamples(scratch + "/echo0.log"), g = echoedSamples(scratch + "/echo1.log");
  for (int i = 0; i < kSamples && i < static_cast<int>(v.size()) && i < static_cast<int>(g.size()); ++i) {
    EXPECT_EQ(v[i]["velocity"]["x"].get<double>(), velocity(i).velocity().x());
    EXPECT_EQ(v[i]["command_id"].get<uint64_t>(), velocity(i).command_id());
    EXPECT_EQ(v[i]["header"]["seq"].get<uint64_t>(), static_cast<uint64_t>(i + 1));  // recorded bytes
    ASSERT_EQ(g[i]["waypoints"].size(), goal(i).waypoints().size());
    EXPECT_EQ(g[i]["waypoints"][i]["position"]["x"].get<double>(), goal(i).waypoints()[i].position().x());
    EXPECT_EQ(g[i]["hold_last"].get<bool>(), goal(i).hold_last());
  }

  // (b) the second recording: same schema, type and QoS per channel, same messages.
  const Recording b = readRecording(second);
  ASSERT_TRUE(b.channels.count(kLabTopic)) << slurp(scratch + "/record2.log");
  EXPECT_EQ(b.channels.at(kLabTopic).schema_id, 0);  // not in rotamag's IDL, as recorded live
  EXPECT_EQ(b.channels.at(kLabTopic).metadata.at("dds_type"), kLabType);
  for (const char* key : {"dds_type_identifier", "dds_type_objects", "dds_reliable", "dds_transient_local"}) {
    EXPECT_EQ(b.channels.at(kLabTopic).metadata.at(key), a.channels.at(rotamag::dds::topic::kPositionGoal).metadata.at(key))
        << key;
  }
  ASSERT_TRUE(b.messages.count(kLabTopic));
  ASSERT_EQ(b.messages.at(kLabTopic).size(), size_t{kSamples});
  for (int i = 0; i < kSamples; ++i) {
    EXPECT_TRUE(b.messages.at(kLabTopic)[i].data == a.messages.at(rotamag::dds::topic::kPositionGoal)[i].data) << i;
  }
  for (const char* t : kTopics) {
    SCOPED_TRACE(t);
    ASSERT_TRUE(b.channels.count(t)) << slurp(scratch + "/record2.log");
    ASSERT_TRUE(a.schemas.count(t) && b.schemas.count(t));
    EXPECT_EQ(b.schemas.at(t).name, a.schemas.at(t).name);
    EXPECT_EQ(b.schemas.at(t).encoding, "omgidl");
    EXPECT_EQ(b.schemas.at(t).data, a.schemas.at(t).data);
    for (const char* key : {"dds_type", "dds_type_identifier", "dds_type_objects", "dds_reliable", "dds_transient_local"}) {
      EXPECT_EQ(b.channels.at(t).metadata.at(key), a.channels.at(t).metadata.at(key)) << key;
    }
    const auto& ma = a.messages.at(t);
    ASSERT_TRUE(b.messages.count(t));
    const auto& mb = b.messages.at(t);
    ASSERT_EQ(mb.size(), ma.size());
    for (size_t i = 0; i < ma.size(); ++i) {
      EXPECT_TRUE(mb[i].data == ma[i].data) << "message " << i;
      // The replay's source time stamps: as recorded, except operator commands, which go out as new commands
      // (stamped by the replay: later than the first recording's; header.seq renumbered, here equal to the recorded).
      const std::string topic(t);
      if (topic == rotamag::dds::topic::kVelocityCommand || topic == rotamag::dds::topic::kPositionGoal) {
        EXPECT_GT(mb[i].publish_time, ma[i].publish_time) << "message " << i;
      } else {
        EXPECT_EQ(mb[i].publish_time, ma[i].publish_time) << "message " << i;
      }
    }
  }
}

}  // namespace

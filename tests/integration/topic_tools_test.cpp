// The monitoring commands as an operator runs them: the real `rotamag` executable as a child process (stopped by
// its PID if it overruns) against a publisher in this test on the test's own domain. The publisher uses the
// generated types (and is a TypeLookup server, as every rotamag participant); the CLI learns the types on the
// wire. echo: a known sample of every rotamag topic type comes back field by field (rotamag_samples.h builds the
// expected JSON while filling the sample). hz: a 50 Hz writer measures 50 Hz within 2 %, judged on the RTPS
// sequence numbers so this machine's scheduling jitter does not enter. topics: the publisher's topic, type and
// participant are listed.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "rotamag/dds/node.h"
#include "rotamag_samples.h"
#include "support/service_process.h"

namespace {

namespace s = rotamag::testing::samples;
namespace msg = rotamag::msg;
using namespace std::chrono_literals;
using rotamag::testing::binDir;
using rotamag::testing::slurp;
using rotamag::testing::ddsEnvironment;
using rotamag::testing::scratchDir;
using rotamag::testing::udpOnlyProfiles;

struct CliResult {
  int exit_code = -1;  // -signal if killed
  std::string out, err;
};

// Runs build/bin/rotamag with `args` (environment: this process's, then ddsEnvironment(), then `extra_env`),
// stdout and stderr to files; waits at most `limit`, then SIGKILLs it by PID. Everything the child needs is
// prepared before fork(): this process has DDS threads, so the child may only exec.
CliResult runCli(const std::vector<std::string>& args, std::chrono::seconds limit, const std::string& scratch,
                 const std::map<std::string, std::string>& extra_env = {},
                 const std::vector<std::string>& prefix = {}) {
  static int n = 0;
  const std::string out = scratch + "/cli" + std::to_string(++n) + ".out", err = scratch + "/cli" + std::to_string(n) + ".err";
  const std::string exe = binDir() + "/rotamag";
  std::map<std::string, std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : ddsEnvironment()) env[k] = v;
  for (const auto& [k, v] : extra_env) env[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, argv;
  for (const auto& a : prefix) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (auto& kv : env_strings) envp.push_back(kv.data());
  envp.push_back(nullptr);
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(o, STDOUT_FILENO);
    dup2(e, STDERR_FILENO);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  close(o);
  close(e);
  CliResult r;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (true) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(20ms);
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string topicOf(const std::string& type) { return "rotamag/test/" + type; }

// Writes one known sample of every type on its own topic ("state" role: reliable, transient-local, so the echo
// started afterwards gets it), keeps the writers alive, records the expected JSON.
struct PublishEveryType {
  rotamag::dds::Node& node;
  std::vector<std::shared_ptr<void>> writers;
  std::map<std::string, nlohmann::json> expected;
  template <class P>
  void operator()(const char* name) {
    typename P::type sample;
    s::Gen g;
    g.k = static_cast<int>(expected.size()) * 100;
    nlohmann::json j = s::fill(sample, g);
    auto w = std::shared_ptr<rotamag::dds::Writer<typename P::type>>(node.makeWriter<P>(topicOf(name), "state"));
    ASSERT_TRUE(w->write(sample)) << name;
    j["header"]["seq"] = sample.header().seq();  // the Node's writer numbers the samples
    expected[name] = j;
    writers.push_back(w);
  }
};

TEST(TopicTools, EchoPrintsEveryTypeFieldByField) {
  const std::string scratch = scratchDir("TopicTools.Echo");
  rotamag::dds::Node node("topic-tools-publisher");
  PublishEveryType pub{node, {}, {}};
  s::forEachTopicType(pub);
  ASSERT_EQ(pub.expected.size(), 22u);
  for (const auto& [name, expected] : pub.expected) {
    SCOPED_TRACE(name);
    const bool yaml = name == "MagnetTask";  // one type through --yaml too (checked below), the rest JSON
    const auto r = runCli({"echo", topicOf(name), "--count", "1", "--timeout", "30"}, 45s, scratch);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto line = r.out.substr(0, r.out.find('\n'));
    nlohmann::json got;
    ASSERT_NO_THROW(got = nlohmann::json::parse(line)) << r.out;
    EXPECT_EQ(got, expected) << "JSON patch from expected: " << nlohmann::json::diff(expected, got).dump();
    if (yaml) {
      const auto y = runCli({"echo", topicOf(name), "--count", "1", "--timeout", "30", "--yaml"}, 45s, scratch);
      ASSERT_EQ(y.exit_code, 0) << y.err;
      EXPECT_NE(y.out.find("placement: \"PLACEMENT_FIXED_AXIS\""), std::string::npos) << y.out;
      EXPECT_NE(y.out.find("frame_id: \"" + expected["header"]["frame_id"].get<std::string>() + "\""), std::string::npos)
          << y.out;
    }
  }
}

int shell(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// Two "hosts": network namespaces joined by a veth pair (10.231.P.1 and .2/24, P from this PID), nothing else
// between them. Removed on destruction.
struct TwoHosts {
  std::string a, b, ip_a, ip_b;
  bool ok = false;
  TwoHosts() {
    const int p = static_cast<int>(getpid() % 200) + 20;
    a = "i11e_a_" + std::to_string(getpid());
    b = "i11e_b_" + std::to_string(getpid());
    ip_a = "10.231." + std::to_string(p) + ".1";
    ip_b = "10.231." + std::to_string(p) + ".2";
    const std::string va = "i11va" + std::to_string(getpid() % 100000), vb = "i11vb" + std::to_string(getpid() % 100000);
    ok = shell("ip netns add " + a) == 0 && shell("ip netns add " + b) == 0 &&
         shell("ip link add " + va + " type veth peer name " + vb) == 0 &&
         shell("ip link set " + va + " netns " + a) == 0 && shell("ip link set " + vb + " netns " + b) == 0 &&
         shell("ip -n " + a + " addr add " + ip_a + "/24 dev " + va) == 0 &&
         shell("ip -n " + b + " addr add " + ip_b + "/24 dev " + vb) == 0 &&
         shell("ip -n " + a + " link set " + va + " up") == 0 && shell("ip -n " + b + " link set " + vb + " up") == 0 &&
         shell("ip -n " + a + " link set lo up") == 0 && shell("ip -n " + b + " link set lo up") == 0;
  }
  ~TwoHosts() {
    shell("ip netns del " + a);  // takes the veth pair with it
    shell("ip netns del " + b);
  }
  // This host's profiles: unicast discovery to the other host, every locator on this host's address.
  static std::string profiles(const std::string& own, const std::string& peer) {
    std::string x = udpOnlyProfiles();
    const std::regex peer_address("(<initialPeersList>\\s*<locator>\\s*<udpv4>\\s*<address>)127\\.0\\.0\\.1");
    x = std::regex_replace(x, peer_address, "$1PEER_ADDRESS");  // "$1" + "10.…" would name group 11
    x = std::regex_replace(x, std::regex("127\\.0\\.0\\.1"), own);
    return std::regex_replace(x, std::regex("PEER_ADDRESS"), peer);
  }
};

// As between two hosts: no shared-memory transport (the profiles copied without it), so discovery, TypeLookup and
// samples all go over UDP. The publisher is a real rotamag program, `rotamag velocity`, run as a process: its
// health (a type with a sequence of structs) and, once `echo` subscribes, its velocity command.
TEST(TopicTools, EchoOverUdpOnlyFromAnotherProcess) {
  const std::string scratch = scratchDir("TopicTools.Udp");
  const std::string profiles = udpOnlyProfiles();
  const std::string udp_profiles = scratch + "/udp_only_profiles.xml";
  std::ofstream(udp_profiles) << profiles;
  auto env = ddsEnvironment();
  env["ROTAMAG_DDS_PROFILES"] = udp_profiles;
  rotamag::testing::ServiceProcess publisher(
      "velocity", {binDir() + "/rotamag", "velocity", "0.001", "-0.002", "0.003", "--device", "udp-dev", "--wait", "60",
       "--no-ack"},
      env, scratch + "/velocity.log");

  const auto health = runCli({"echo", "rotamag/health", "--count", "1", "--timeout", "30"}, 45s, scratch,
                             {{"ROTAMAG_DDS_PROFILES", udp_profiles}});
  ASSERT_EQ(health.exit_code, 0) << health.err;
  const auto h = nlohmann::json::parse(health.out.substr(0, health.out.find('\n')));
  EXPECT_EQ(h["service"], "rotamag-cli");
  EXPECT_EQ(h["pid"], publisher.pid());
  EXPECT_EQ(h["state"].get<std::string>().rfind("HEALTH_", 0), 0u) << h;
  EXPECT_TRUE(h["counters"].is_array());

  // The publisher offers UDP locators only (as a peer on another host would).
  const auto topics = runCli({"topics", "--wait", "2", "--json"}, 30s, scratch, {{"ROTAMAG_DDS_PROFILES", udp_profiles}});
  ASSERT_EQ(topics.exit_code, 0) << topics.err;
  bool publisher_listed = false;
  const auto listed = nlohmann::json::parse(topics.out);
  for (const auto& p : listed["participants"]) {
    if (p["name"] != "rotamag-cli") continue;
    publisher_listed = true;
    EXPECT_EQ(p["addresses"], nlohmann::json::array({"127.0.0.1"})) << p;
  }
  EXPECT_TRUE(publisher_listed) << topics.out;

  const auto velocity = runCli({"echo", "rotamag/device/velocity_command", "--count", "1", "--timeout", "30"}, 45s,
                               scratch, {{"ROTAMAG_DDS_PROFILES", udp_profiles}});
  ASSERT_EQ(velocity.exit_code, 0) << velocity.err;
  const auto v = nlohmann::json::parse(velocity.out.substr(0, velocity.out.find('\n')));
  EXPECT_EQ(v["device_id"], "udp-dev");
  EXPECT_EQ(v["velocity"], (nlohmann::json{{"x", 0.001}, {"y", -0.002}, {"z", 0.003}}));
  EXPECT_EQ(v["header"]["seq"], 1);
  // `rotamag velocity` exits by itself once its command is delivered (300 ms after the write).
  const auto exit_deadline = std::chrono::steady_clock::now() + 10s;
  while (publisher.running() && std::chrono::steady_clock::now() < exit_deadline) std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(publisher.running());
  EXPECT_EQ(publisher.stop(), 0) << publisher.logTail();
  EXPECT_NE(slurp(scratch + "/velocity.log").find("sent velocity command"), std::string::npos);
}

// As between two machines: two network namespaces, a veth pair, UDP only. `rotamag velocity` on host A, the
// monitor on host B: topics sees A's participant at A's address, echo decodes A's health (types over TypeLookup
// across the link) and the velocity command.
TEST(TopicTools, EchoAcrossTwoNetworkNamespaces) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for network namespaces (ip netns)";
  TwoHosts hosts;
  if (!hosts.ok) GTEST_SKIP() << "cannot create network namespaces and a veth pair here (ip netns / ip link failed)";
  const std::string scratch = scratchDir("TopicTools.Netns");
  const std::string profiles_a = scratch + "/host_a.xml", profiles_b = scratch + "/host_b.xml";
  std::ofstream(profiles_a) << TwoHosts::profiles(hosts.ip_a, hosts.ip_b);
  std::ofstream(profiles_b) << TwoHosts::profiles(hosts.ip_b, hosts.ip_a);
  ASSERT_EQ(slurp(profiles_b).find("127.0.0.1"), std::string::npos);
  auto env = ddsEnvironment();
  env["ROTAMAG_DDS_PROFILES"] = profiles_a;
  rotamag::testing::ServiceProcess publisher(
      "velocity", {"/usr/sbin/ip", "netns", "exec", hosts.a, binDir() + "/rotamag", "velocity", "0.004", "0.005",
                   "-0.006", "--device", "far-dev", "--wait", "60", "--no-ack"},
      env, scratch + "/velocity.log");
  const std::vector<std::string> on_b = {"/usr/sbin/ip", "netns", "exec", hosts.b};
  const std::map<std::string, std::string> env_b = {{"ROTAMAG_DDS_PROFILES", profiles_b}};

  const auto topics = runCli({"topics", "--wait", "3", "--json"}, 30s, scratch, env_b, on_b);
  ASSERT_EQ(topics.exit_code, 0) << topics.err;
  const auto listed = nlohmann::json::parse(topics.out);
  bool publisher_listed = false;
  for (const auto& p : listed["participants"]) {
    if (p["name"] != "rotamag-cli") continue;
    publisher_listed = true;
    EXPECT_EQ(p["addresses"], nlohmann::json::array({hosts.ip_a})) << p;
  }
  EXPECT_TRUE(publisher_listed) << topics.out << topics.err;

  const auto health = runCli({"echo", "rotamag/health", "--count", "1", "--timeout", "30"}, 45s, scratch, env_b, on_b);
  ASSERT_EQ(health.exit_code, 0) << health.err;
  const auto h = nlohmann::json::parse(health.out.substr(0, health.out.find('\n')));
  EXPECT_EQ(h["service"], "rotamag-cli");
  EXPECT_EQ(h["pid"], publisher.pid());

  const auto velocity =
      runCli({"echo", "rotamag/device/velocity_command", "--count", "1", "--timeout", "30"}, 45s, scratch, env_b, on_b);
  ASSERT_EQ(velocity.exit_code, 0) << velocity.err;
  const auto v = nlohmann::json::parse(velocity.out.substr(0, velocity.out.find('\n')));
  EXPECT_EQ(v["device_id"], "far-dev");
  EXPECT_EQ(v["velocity"], (nlohmann::json{{"x", 0.004}, {"y", 0.005}, {"z", -0.006}}));
}

TEST(TopicTools, EchoOfAnAbsentTopicTimesOutClearly) {
  const std::string scratch = scratchDir("TopicTools.Absent");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = runCli({"echo", "rotamag/test/nobody", "--count", "1", "--timeout", "2"}, 20s, scratch);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("no writer of 'rotamag/test/nobody'"), std::string::npos) << r.err;
  EXPECT_LT(took, 10.0);  // bounded by --timeout (2 s) plus start-up
}

TEST(TopicTools, HzMeasuresAKnownRate) {
  const std::string scratch = scratchDir("TopicTools.Hz");
  rotamag::dds::Node node("topic-tools-50hz");
  auto w = node.makeWriter<msg::CoilStatePubSubType>("rotamag/test/hz", "stream");
  std::atomic<bool> stop{false};
  // 50 Hz on absolute deadlines: over the window the writer's own rate is 50 Hz whatever a single wake-up does.
  std::thread writer([&] {
    auto next = std::chrono::steady_clock::now();
    msg::CoilState st;
    while (!stop) {
      st.header().stamp_ns(0);
      w->write(st);
      next += 20ms;
      std::this_thread::sleep_until(next);
    }
  });
  const auto r = runCli({"hz", "rotamag/test/hz", "--window", "5", "--timeout", "30", "--json"}, 60s, scratch);
  stop = true;
  writer.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["writers"].size(), 1u) << r.out;
  const auto& wr = j["writers"][0];
  const double rate = wr["rate_hz"].get<double>();
  std::printf("hz: rate %.4f Hz (sequence numbers), received %.4f Hz, jitter %.3f ms, %d samples, %d lost\n", rate,
              wr["received_hz"].get<double>(), wr["jitter_s"].get<double>() * 1e3, wr["samples"].get<int>(),
              wr["lost"].get<int>());
  EXPECT_NEAR(rate, 50.0, 1.0);  // 2 %
  EXPECT_EQ(j["type"], "rotamag::msg::CoilState");
  // Internally consistent: every sequence number in the window was received or counted lost.
  EXPECT_EQ(wr["samples"].get<uint64_t>() + wr["lost"].get<uint64_t>(),
            wr["last_sequence"].get<uint64_t>() - wr["first_sequence"].get<uint64_t>() + 1);
  // ~250 samples in 5 s; a loaded machine may lose a few on the best-effort stream, not most.
  EXPECT_GT(wr["samples"].get<int>(), 200);
}

TEST(TopicTools, TopicsListsThePublisher) {
  const std::string scratch = scratchDir("TopicTools.Topics");
  rotamag::dds::Node node("topic-tools-lister");
  auto w = node.makeWriter<msg::DriveStatusPubSubType>("rotamag/test/topics", "state");
  auto rd = node.makeReader<msg::VelocityCommandPubSubType>("rotamag/test/topics_in", "command");
  const auto r = runCli({"topics", "--wait", "3", "--json"}, 30s, scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::string host;
  for (const auto& p : j["participants"]) {
    if (p["name"] == "topic-tools-lister") host = p["host"].get<std::string>();
  }
  ASSERT_FALSE(host.empty()) << r.out;
  bool writer_seen = false, reader_seen = false;
  for (const auto& t : j["topics"]) {
    if (t["name"] == "rotamag/test/topics") {
      EXPECT_EQ(t["types"], nlohmann::json::array({"rotamag::msg::DriveStatus"}));
      EXPECT_EQ(t["hosts"][host]["writers"], 1);
      writer_seen = true;
    }
    if (t["name"] == "rotamag/test/topics_in") {
      EXPECT_EQ(t["types"], nlohmann::json::array({"rotamag::msg::VelocityCommand"}));
      EXPECT_EQ(t["hosts"][host]["readers"], 1);
      reader_seen = true;
    }
  }
  EXPECT_TRUE(writer_seen) << r.out;
  EXPECT_TRUE(reader_seen) << r.out;
  // The node's health writer is there too: every service publishes rotamag/health.
  const auto text = runCli({"topics", "--wait", "3"}, 30s, scratch);
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("rotamag/test/topics"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("topic-tools-lister"), std::string::npos) << text.out;
}

}  // namespace

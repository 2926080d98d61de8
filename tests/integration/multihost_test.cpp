// Multi-host deployment (issue 11 "Deployment", docs/dds.md "Lab network"): the closed-loop bench spread over three
// hosts of a lab network — rig (plant simulator + coil drive), vision (localization), operator (field planner and
// this test, the operator's tool) — each a Linux network namespace with one veth link to a bridge (the lab switch).
// The hosts share no memory transport: each namespace has its own addresses, so Fast DDS 2.9 gives each its own
// GUID host id and never offers shared memory across them (proved below: every cross-host stream is on the wire).
// Run with the shipped lab profile (SPDP multicast on the named interface) and with the shipped discovery-server
// profile (`fastdds discovery` on the vision host). A capture on the host side of every link proves nothing
// leaves the lab subnet, and tshark's RTPS dissector finds every topic and type name of the run in the discovery
// traffic and user data on the wire (issue 11 "Wireshark").
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/bench_stack.h"
#include "support/lab_network.h"
#include "support/packet_capture.h"

using namespace rotamag;
using namespace rotamag::testing;

namespace {

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

// The shipped profiles file as one host of this lab installs it: the lab interface's address (documented
// placeholder 192.168.50.10) set to the host's, and the discovery server's (placeholder 192.168.50.1) to the
// server host's. Nothing else changes: the participant blocks are the shipped ones.
std::string hostProfiles(const std::string& own_ip, const std::string& server_ip) {
  std::string x = slurp(sourceDir() + "/deploy/dds/rotamag_profiles.xml");
  const std::string lab = "<address>192.168.50.10</address>", server = "<address>192.168.50.1</address>";
  if (x.find(lab) == std::string::npos || x.find(server) == std::string::npos)
    throw std::runtime_error("rotamag_profiles.xml lost its lab / discovery-server placeholder addresses");
  replaceAll(x, lab, "<address>" + own_ip + "</address>");
  replaceAll(x, server, "<address>" + server_ip + "</address>");
  return x;
}

// The well-known RTPS ports of a domain: 7400 + 250 d + [0, 250) (participant ids up to 119).
std::pair<int, int> domainPorts() {
  const char* d = std::getenv("ROTAMAG_DOMAIN_ID");
  const int domain = d ? std::atoi(d) : 0;
  return {7400 + 250 * domain, 7400 + 250 * domain + 249};
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string hex(const std::string& s) {
  static const char* digits = "0123456789abcdef";
  std::string h;
  for (unsigned char c : s) h += {digits[c >> 4], digits[c & 15]};
  return h;
}

enum class Discovery { kLabMulticast, kDiscoveryServer };

void runThreeHosts(Discovery discovery, const std::string& name, int subnet) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root: the lab's hosts are network namespaces (ip netns), not available as uid "
                                   << geteuid();
  if (!PacketCapture::available()) FAIL() << "dumpcap/tshark missing: run deploy/setup.sh (installs tshark)";
  LabNetwork net({"rig", "vision", "operator"}, subnet);
  ASSERT_TRUE(net.ok()) << "cannot build the lab network: `" << net.error() << "` failed";
  const std::string scratch = scratchDir(name + "_net");
  // The discovery server on the vision host: then every client's discovery data crosses a link on its way to it
  // or from it (on the operator host, the planner's and the test's announcements would stay inside that host and
  // out of the capture).
  const std::string server_ip = net.ip("vision");
  for (const std::string h : {"rig", "vision", "operator"})
    std::ofstream(scratch + "/" + h + ".xml") << hostProfiles(net.ip(h), server_ip);
  // The monitor on the operator host: a discovery-server CLIENT hears only of endpoints matching its own (the
  // monitor has none), so monitoring tools use the same profile as SUPER_CLIENT, which the server tells everything
  // (docs/dds.md "Discovery server").
  {
    std::string monitor = hostProfiles(net.ip("operator"), server_ip);
    replaceAll(monitor, "<discoveryProtocol>CLIENT</discoveryProtocol>", "<discoveryProtocol>SUPER_CLIENT</discoveryProtocol>");
    std::ofstream(scratch + "/monitor.xml") << monitor;
  }
  const std::string profile =
      discovery == Discovery::kLabMulticast ? "rotamag.participant.lab" : "rotamag.participant.discovery_client";

  // Captures, on the root namespace's side: (1) every frame on every host link, headers only (the leak check and
  // the byte count of the rig -> vision camera stream); (2) whole packets for the RTPS dissector, without the IP
  // fragments of rig -> vision (the camera frames: ~0.6 MB/s per camera per frame/s would make the file huge);
  // (3) the machine's own interfaces (loopback, eth0) for anything of this domain or subnet: must stay empty.
  const std::vector<std::string> links{net.hostSideLink("rig"), net.hostSideLink("vision"), net.hostSideLink("operator")};
  PacketCapture headers(links, "", 128, scratch + "/headers.pcapng");
  PacketCapture full(links,
                     "not (src host " + net.ip("rig") + " and dst host " + net.ip("vision") +
                         " and (ip[6:2] & 0x3fff != 0))",
                     0, scratch + "/full.pcapng");
  const auto [port_lo, port_hi] = domainPorts();
  PacketCapture outside({"lo", "eth0"},
                        "udp portrange " + std::to_string(port_lo) + "-" + std::to_string(port_hi) + " or net " +
                            net.subnetPrefix() + "0/24",
                        128, scratch + "/outside.pcapng");

  std::unique_ptr<ServiceProcess> server;
  if (discovery == Discovery::kDiscoveryServer) {
    std::vector<std::string> argv = net.exec("vision");
    argv.insert(argv.end(), {"/usr/bin/fastdds", "discovery", "-i", "0", "-l", server_ip, "-p", "11811"});
    // Without rotamag's TypeObjects the stock server crashes on the first Health writer (typeobject_preload.cpp).
    server = std::make_unique<ServiceProcess>("discovery-server", argv,
                                              std::map<std::string, std::string>{{"LD_PRELOAD", ROTAMAG_TYPEOBJECT_PRELOAD}},
                                              scratch + "/discovery_server.log");
  }

  StackOptions o;
  o.name = name;
  o.start_localization = true;
  const std::map<std::string, std::string> where{
      {"plant", "rig"}, {"drive", "rig"}, {"localization", "vision"}, {"planner", "operator"}, {"test", "operator"}};
  for (const auto& [service, host] : where) {
    if (service != "test") o.service_prefix[service] = net.exec(host);
    o.service_env[service] = {{"ROTAMAG_DDS_PROFILES", scratch + "/" + host + ".xml"},
                              {"ROTAMAG_DDS_PARTICIPANT_PROFILE", profile}};
  }
  nlohmann::json listed;
  double worst = 0, rms = 0, duration = 0;
  size_t samples = 0;
  {
    LabNetwork::Enter on_operator(net, "operator");  // this test's node is the operator's tool
    BenchStack s(o);
    s.waitReady(60.0);
    // The operator's view of the run: every topic and its types (`rotamag topics` on the operator host).
    {
      const std::string cmd = "ROTAMAG_DDS_PROFILES=" + scratch + "/monitor.xml ROTAMAG_DDS_PARTICIPANT_PROFILE=" +
                              profile + " " + binDir() + "/rotamag topics --wait 3 --json 2>" + scratch + "/topics.err";
      const std::string out = shellOutput(cmd);
      ASSERT_NO_THROW(listed = nlohmann::json::parse(out)) << out << slurp(scratch + "/topics.err");
    }
    // As ClosedLoop (closed_loop_test.cpp): hover in open loop, hold the localized position in closed loop, let the
    // integral settle, then judge 15 s of ground truth against the single-host bound of 50 um.
    const Vec3 p0 = holdWhereItIs(s, 3);
    // The whole-packet capture ends once every stream of the closed loop has run for a few seconds (the RTPS checks
    // below need discovery and > 20 DATA per stream): its dissection by tshark took ~70 s of each test's wall time.
    // The headers capture (the leak check, the camera bytes) runs to the end.
    s.advance(4);
    full.stop();
    s.advance(8);
    const auto hold = s.record(15.0);
    ASSERT_GT(hold.size(), 1000u) << s.logs();
    double sq = 0;
    for (const auto& h : hold) {
      const double e = (h.p - p0).norm();
      sq += e * e;
      worst = std::max(worst, e);
    }
    samples = hold.size();
    rms = std::sqrt(sq / hold.size());
    duration = hold.back().t - hold.front().t;
  }
  if (server) {
    EXPECT_TRUE(server->running()) << "the discovery server died:\n" << server->logTail();
    ::kill(-server->pid(), SIGINT);  // `fastdds discovery` (python) and its fast-discovery-server child
    server->stop();
  }
  headers.stop();
  full.stop();
  outside.stop();
  std::printf("[%s] hover across three hosts: max |p - goal| = %.1f um, RMS %.1f um over %.1f s (%zu samples)\n",
              name.c_str(), worst * 1e6, rms * 1e6, duration, samples);
  EXPECT_LT(worst, 50e-6) << "hover not held as on one host (closed_loop_test.cpp bound)";

  // ---- Nothing leaves the lab subnet.
  const auto frames = tsharkFields(headers.file(), "", {"ip.src", "ip.dst", "arp.src.proto_ipv4", "arp.dst.proto_ipv4",
                                                        "eth.type", "frame.len", "udp.dstport"});
  size_t ip_frames = 0, foreign = 0, multicast = 0, to_server = 0;
  double rig_to_vision_bytes = 0;
  std::string first_foreign;
  for (const auto& f : frames) {
    bool inside = false;
    if (!f[0].empty()) {
      ++ip_frames;
      const std::string& dst = f[1];
      // Unicast inside the subnet; the SPDP group (TTL 1); link-local multicast (IGMP reports of that group).
      inside = net.inSubnet(f[0]) && (net.inSubnet(dst) || dst == "239.255.0.1" || dst.rfind("224.0.0.", 0) == 0);
      if (f[0] == net.ip("rig") && dst == net.ip("vision")) rig_to_vision_bytes += std::atof(f[5].c_str());
      if (dst == "239.255.0.1") ++multicast;
      if (dst == server_ip && f[6] == "11811") ++to_server;
    } else if (!f[2].empty()) {
      inside = net.inSubnet(f[2]) && net.inSubnet(f[3]);
    }
    if (!inside && foreign++ == 0) first_foreign = f[0] + " -> " + f[1] + " arp " + f[2] + " -> " + f[3] + " type " + f[4];
  }
  std::printf("[%s] capture on the host links: %zu frames (%zu IPv4), %zu outside the lab subnet; rig -> vision %.1f MB\n",
              name.c_str(), frames.size(), ip_frames, foreign, rig_to_vision_bytes / 2 / 1e6);
  EXPECT_GT(ip_frames, 1000u);
  std::printf("[%s] SPDP multicast frames: %zu; frames to the discovery server %s:11811: %zu\n", name.c_str(), multicast,
              server_ip.c_str(), to_server);
  if (discovery == Discovery::kDiscoveryServer) {
    EXPECT_EQ(multicast, 0u) << "discovery-server clients must not use multicast";
    EXPECT_GT(to_server, 10u) << "the clients did not talk to the server";
  } else {
    EXPECT_GT(multicast, 10u) << "the lab profile discovers by SPDP multicast";
  }
  EXPECT_EQ(foreign, 0u) << "first: " << first_foreign;
  const auto escaped = tsharkFields(outside.file(), "", {"ip.src", "ip.dst", "udp.dstport"});
  EXPECT_TRUE(escaped.empty()) << escaped.size() << " packets of domain ports " << port_lo << "-" << port_hi
                               << " or the lab subnet on lo/eth0, first " << escaped.front()[0] << " -> "
                               << escaped.front()[1] << ":" << escaped.front()[2];

  // ---- No shared memory between hosts: three distinct GUID host ids (Fast DDS offers SHM only to a participant
  // with its own host id), and every cross-host stream on the wire between the right addresses.
  const auto rtps = tsharkFields(full.file(), "rtps", {"ip.src", "ip.dst", "rtps.guidPrefix.src", "rtps.param.topicName",
                                                       "rtps.param.typeName", "_ws.col.Info", "rtps.issueData"});
  std::map<std::string, std::set<std::string>> host_ids;  // source address -> GUID prefix bytes 0-3
  std::set<std::string> wire_topics, wire_types;
  std::map<std::string, size_t> data_on;  // "topic src>dst" -> DATA submessages
  bool truth_payload = false;
  const std::string swimmer = hex("swimmer1");
  for (const auto& r : rtps) {
    // The discovery server's prefix is fixed by its id ("DS\0_EPROSIMA" for -i 0), not derived from a host id.
    for (const auto& g : split(r[2], ','))
      if (g.rfind("4453005f", 0) != 0) host_ids[r[0]].insert(g.substr(0, 8));
    for (const auto& t : split(r[3], ',')) wire_topics.insert(t);
    for (const auto& t : split(r[4], ',')) wire_types.insert(t);
    const std::string& info = r[5];
    for (size_t p = info.find("DATA -> "); p != std::string::npos; p = info.find("DATA -> ", p + 1)) {
      const size_t end = info.find_first_of(", ", p + 8);
      const std::string topic = info.substr(p + 8, end == std::string::npos ? std::string::npos : end - p - 8);
      ++data_on[topic + " " + r[0] + ">" + r[1]];
      if (topic == rotamag::dds::topic::kGroundTruth && r[6].find(swimmer) != std::string::npos) truth_payload = true;
    }
  }
  std::set<std::string> all_ids;
  for (const std::string h : {"rig", "vision", "operator"}) {
    ASSERT_EQ(host_ids[net.ip(h)].size(), 1u) << h << " sent RTPS with several or no GUID host ids";
    all_ids.insert(*host_ids[net.ip(h)].begin());
    std::printf("[%s] %s (%s): GUID prefix starts %s\n", name.c_str(), h.c_str(), net.ip(h).c_str(),
                host_ids[net.ip(h)].begin()->c_str());
  }
  EXPECT_EQ(all_ids.size(), 3u) << "two hosts share a GUID host id: Fast DDS would try shared memory between them";
  const std::vector<std::tuple<std::string, std::string, std::string>> streams{
      {rotamag::dds::topic::kGroundTruth, "rig", "operator"},   // plant -> the operator's test node
      {rotamag::dds::topic::kFieldSetpoint, "operator", "rig"}, // planner -> coil drive
      {rotamag::dds::topic::kDevicePose, "vision", "operator"}, // localization -> planner
  };
  for (const auto& [topic, from, to] : streams) {
    const size_t n = data_on[topic + " " + net.ip(from) + ">" + net.ip(to)];
    std::printf("[%s] %s %s -> %s: %zu DATA on the wire\n", name.c_str(), topic.c_str(), from.c_str(), to.c_str(), n);
    EXPECT_GT(n, 20u) << topic << " from " << from << " to " << to << " not on the wire";
  }
  // The camera frames (640 x 480 x 2 cameras at 30 frames/s) rig -> vision: counted once per link direction seen.
  EXPECT_GT(rig_to_vision_bytes / 2, 100 * 640.0 * 480.0) << "camera frames did not cross the lab link";

  // ---- Wireshark: every topic and type name the operator's `rotamag topics` lists is in the decoded discovery
  // (DATA(w)/DATA(r) PID_TOPIC_NAME / PID_TYPE_NAME), and user data (swimmer1's ground truth) is on the wire.
  ASSERT_FALSE(listed["topics"].empty()) << listed.dump();
  size_t names = 0;
  for (const auto& t : listed["topics"]) {
    ++names;
    EXPECT_TRUE(wire_topics.count(t["name"].get<std::string>())) << "topic " << t["name"] << " not in the capture";
    for (const auto& ty : t["types"])
      EXPECT_TRUE(wire_types.count(ty.get<std::string>())) << "type " << ty << " not in the capture";
  }
  for (const std::string t : {rotamag::dds::topic::kCameraFrame, rotamag::dds::topic::kCoilCommand, rotamag::dds::topic::kDevicePose})
    EXPECT_TRUE(wire_topics.count(t)) << t;
  std::printf("[%s] tshark: %zu topic names and %zu type names in the RTPS discovery; the operator lists %zu topics\n",
              name.c_str(), wire_topics.size(), wire_types.size(), names);
  EXPECT_TRUE(truth_payload) << "no ground-truth DATA carrying 'swimmer1' decoded";
  if (!::testing::Test::HasFailure()) {
    // A passed run leaves no capture behind (hundreds of MB).
    std::remove(headers.file().c_str());
    std::remove(full.file().c_str());
  }
}

}  // namespace

TEST(MultiHost, LabProfileHoverAcrossThreeHosts) { runThreeHosts(Discovery::kLabMulticast, "multihost_lab", 40 + getpid() % 50); }

TEST(MultiHost, DiscoveryServerHoverAcrossThreeHosts) {
  runThreeHosts(Discovery::kDiscoveryServer, "multihost_ds", 100 + getpid() % 50);
}

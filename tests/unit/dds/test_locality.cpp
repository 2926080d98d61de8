// The locality rule (ARCHITECTURE.md conventions): with the default profile every UDP socket THIS process binds
// is on 127.0.0.1 (not 0.0.0.0, no IPv6), no multicast group is joined on any other interface, and a clean Node
// destruction leaves no shared-memory files behind.
#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dds_test_env.h"
#include "rotamag/dds/node.h"
#include "rotamag/msg/camera.h"
#include "rotamag/msg/cameraPubSubTypes.h"
#include "rotamag/msg/coil.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/device.h"
#include "rotamag/msg/devicePubSubTypes.h"

namespace rotamag::dds {
namespace {

using namespace std::chrono_literals;

// fd -> socket inode, from /proc/self/fd (what `ss -p` reads).
std::map<int, unsigned long> socketFds() {
  std::map<int, unsigned long> out;
  DIR* d = opendir("/proc/self/fd");
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    char target[256] = {};
    const std::string path = "/proc/self/fd/" + name;
    const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
    if (n <= 0) continue;
    const std::string t(target, static_cast<std::size_t>(n));
    if (t.rfind("socket:[", 0) == 0) out[std::stoi(name)] = std::stoul(t.substr(8, t.size() - 9));
  }
  closedir(d);
  return out;
}

// inode -> "hexaddr:hexport" local address from /proc/net/udp or udp6.
std::map<unsigned long, std::string> procNet(const char* file) {
  std::map<unsigned long, std::string> out;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout;
    unsigned long inode = 0;
    s >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode;
    out[inode] = local;
  }
  return out;
}

// (device, group hex) -> users, from /proc/net/igmp.
std::map<std::pair<std::string, std::string>, int> igmpMemberships() {
  std::map<std::pair<std::string, std::string>, int> out;
  std::ifstream in("/proc/net/igmp");
  std::string line, device;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream s(line);
    if (line[0] != '\t' && line[0] != ' ') {
      std::string idx;
      s >> idx >> device;  // "1\tlo        :     1      V3"
      continue;
    }
    std::string group;
    int users = 0;
    s >> group >> users;
    out[{device, group}] = users;
  }
  return out;
}

std::set<std::string> shmFiles() {
  std::set<std::string> out;
  DIR* d = opendir("/dev/shm");
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    const std::string n = e->d_name;
    if (n.rfind("fastrtps_", 0) == 0 || n.rfind("fast_datasharing", 0) == 0) out.insert(n);
  }
  closedir(d);
  return out;
}

// /dev/shm files this process has mapped or open (attributes files to us even with other tests running).
std::set<std::string> shmFilesOfThisProcess() {
  std::set<std::string> out;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto p = line.find("/dev/shm/");
    if (p == std::string::npos) continue;
    std::string name = line.substr(p + 9);
    const auto del = name.find(" (deleted)");
    if (del != std::string::npos) name = name.substr(0, del);
    out.insert(name);
  }
  DIR* d = opendir("/proc/self/fd");
  while (d != nullptr) {
    dirent* e = readdir(d);
    if (e == nullptr) break;
    char target[512] = {};
    const std::string path = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
    if (n <= 0) continue;
    const std::string t(target, static_cast<std::size_t>(n));
    if (t.rfind("/dev/shm/", 0) == 0) out.insert(t.substr(9));
  }
  if (d != nullptr) closedir(d);
  return out;
}

bool mappedByAnotherProcess(const std::string& shm_name) {
  const std::string needle = "/dev/shm/" + shm_name;
  DIR* d = opendir("/proc");
  bool found = false;
  while (d != nullptr && !found) {
    dirent* e = readdir(d);
    if (e == nullptr) break;
    const std::string pid = e->d_name;
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (pid == std::to_string(::getpid())) continue;
    std::ifstream maps("/proc/" + pid + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      if (line.find(needle) != std::string::npos) {
        found = true;
        break;
      }
    }
  }
  if (d != nullptr) closedir(d);
  return found;
}

// Sockets created since `preexisting` that are not IPv4 UDP on 127.0.0.1 (checked both in /proc/net/* by inode,
// as `ss -uanp` does, and with getsockname on the fd).
std::vector<std::string> nonLoopbackSockets(const std::set<unsigned long>& preexisting, int* udp_sockets) {
  std::vector<std::string> bad;
  const auto udp4 = procNet("/proc/net/udp");
  const auto udp6 = procNet("/proc/net/udp6");
  const auto tcp4 = procNet("/proc/net/tcp");
  const auto tcp6 = procNet("/proc/net/tcp6");
  *udp_sockets = 0;
  for (const auto& [fd, inode] : socketFds()) {
    if (preexisting.count(inode) != 0) continue;
    const std::string id = "fd " + std::to_string(fd) + " (inode " + std::to_string(inode) + ")";
    if (udp6.count(inode) != 0) bad.push_back(id + " is an IPv6 UDP socket " + udp6.at(inode));
    if (tcp4.count(inode) + tcp6.count(inode) != 0) bad.push_back(id + " is a TCP socket");
    auto it = udp4.find(inode);
    if (it == udp4.end()) continue;  // e.g. a unix socket
    ++*udp_sockets;
    // /proc/net/udp prints the IPv4 address as the little-endian hex of the in-memory word: 127.0.0.1 = 0100007F.
    if (it->second.substr(0, 8) != "0100007F") bad.push_back(id + " bound to " + it->second);
    sockaddr_in sa{};
    socklen_t len = sizeof(sa);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len) != 0 || sa.sin_family != AF_INET) {
      bad.push_back(id + ": getsockname failed or not AF_INET");
      continue;
    }
    char ip[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &sa.sin_addr, ip, sizeof(ip));
    if (std::string(ip) != "127.0.0.1") bad.push_back(id + " getsockname " + ip + ":" + std::to_string(ntohs(sa.sin_port)));
  }
  return bad;
}

TEST(LocalityChecker, DetectsAWildcardBind) {
  // The checker must be able to fail: a socket bound to 0.0.0.0 (never used to send anything).
  std::set<unsigned long> preexisting;
  for (const auto& [fd, inode] : socketFds()) preexisting.insert(inode);
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_in any{};
  any.sin_family = AF_INET;
  any.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&any), sizeof(any)), 0);
  int n = 0;
  const auto bad = nonLoopbackSockets(preexisting, &n);
  ::close(s);
  EXPECT_EQ(n, 1);
  ASSERT_EQ(bad.size(), 2u);  // seen by /proc/net/udp and by getsockname
  EXPECT_NE(bad[0].find("00000000"), std::string::npos) << bad[0];
}

class LocalityTest : public testing::DdsTest {};

// The opt-in shm_only profile: two participants that discover each other and exchange a sample open no UDP socket.
TEST_F(LocalityTest, ShmOnlyParticipantsOpenNoSocket) {
  ::setenv("ROTAMAG_DDS_PARTICIPANT_PROFILE", "rotamag.participant.shm_only", 1);
  std::set<unsigned long> preexisting;
  for (const auto& [fd, inode] : socketFds()) preexisting.insert(inode);
  {
    Node a(testing::uniqueService("shm-only-a"));
    Node b(testing::uniqueService("shm-only-b"));
    const std::string t = testing::uniqueTopic("shm-only");
    auto w = a.makeWriter<rotamag::msg::VelocityCommandPubSubType>(t, "command");
    auto r = b.makeReader<rotamag::msg::VelocityCommandPubSubType>(t, "command");
    ASSERT_TRUE(w->waitForMatch(5s));
    rotamag::msg::VelocityCommand v;
    ASSERT_TRUE(w->write(v));
    ASSERT_TRUE(r->waitForSample(5s).has_value());
    // Fast DDS 2.9.1 leaves open the unbound AF_INET socket IPFinder::getAllMACAddress makes for its ioctls (GUID
    // generation; no address, never sent on). What must not exist is a socket with an address: one in /proc/net/*
    // or one getsockname shows bound to a port.
    int udp_sockets = 0;
    const auto offenders = nonLoopbackSockets(preexisting, &udp_sockets);
    EXPECT_EQ(udp_sockets, 0);
    EXPECT_TRUE(offenders.empty()) << offenders.front();
    int bound = 0;
    for (const auto& [fd, inode] : socketFds()) {
      if (preexisting.count(inode)) continue;
      sockaddr_storage ss{};
      socklen_t len = sizeof(ss);
      if (getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len) != 0) continue;
      if (ss.ss_family == AF_INET && reinterpret_cast<sockaddr_in&>(ss).sin_port != 0) ++bound;
      if (ss.ss_family == AF_INET6 && reinterpret_cast<sockaddr_in6&>(ss).sin6_port != 0) ++bound;
    }
    EXPECT_EQ(bound, 0) << "IP sockets bound by two shm_only participants";
  }
}

TEST_F(LocalityTest, EveryUdpSocketIsOnLoopbackAndNoMulticastIsJoined) {
  const auto igmp_before = igmpMemberships();
  std::set<unsigned long> preexisting;
  for (const auto& [fd, inode] : socketFds()) preexisting.insert(inode);

  auto a = std::make_unique<Node>(testing::uniqueService("local-a"));
  auto b = std::make_unique<Node>(testing::uniqueService("local-b"));
  const std::string t = testing::uniqueTopic("local");
  auto w = a->makeWriter<rotamag::msg::VelocityCommandPubSubType>(t, "command");
  auto r = b->makeReader<rotamag::msg::VelocityCommandPubSubType>(t, "command");
  ASSERT_TRUE(w->waitForMatch(5s));  // discovery really happened over these sockets
  rotamag::msg::VelocityCommand v;
  ASSERT_TRUE(w->write(v));
  ASSERT_TRUE(r->waitForSample(5s).has_value());

  int udp_sockets = 0;
  const auto offenders = nonLoopbackSockets(preexisting, &udp_sockets);
  EXPECT_TRUE(offenders.empty()) << offenders.front();
  std::printf("  %d UDP sockets of this process, all on 127.0.0.1\n", udp_sockets);
  // Two participants: metatraffic + user-data receivers and senders. Zero would mean this test saw nothing.
  EXPECT_GE(udp_sockets, 4);

  // Multicast: a membership that appeared while our participants lived and goes away when they are deleted is
  // ours. (Other processes on this machine may join groups meanwhile; those do not go away with our Nodes.)
  const auto igmp_during = igmpMemberships();
  r.reset();
  w.reset();
  a.reset();
  b.reset();
  const auto igmp_after = igmpMemberships();
  for (const auto& [key, users] : igmp_during) {
    const int before = igmp_before.count(key) ? igmp_before.at(key) : 0;
    const int after = igmp_after.count(key) ? igmp_after.at(key) : 0;
    if (users > before && after < users) {
      ADD_FAILURE() << "multicast group " << key.second << " joined on " << key.first << " by this process";
    }
  }
}

TEST_F(LocalityTest, CleanDestructionLeavesNoSharedMemoryFiles) {
  std::set<std::string> ours;
  {
    Node a(testing::uniqueService("shm-a"));
    Node b(testing::uniqueService("shm-b"));
    // stream and frame use data-sharing (its own /dev/shm pools), command goes over the SHM transport.
    const std::string t1 = testing::uniqueTopic("shm-stream");
    const std::string t2 = testing::uniqueTopic("shm-command");
    const std::string t3 = testing::uniqueTopic("shm-frame");
    auto w1 = a.makeWriter<rotamag::msg::CoilCommandPubSubType>(t1, "stream");
    auto r1 = b.makeReader<rotamag::msg::CoilCommandPubSubType>(t1, "stream");
    auto w2 = a.makeWriter<rotamag::msg::VelocityCommandPubSubType>(t2, "command");
    auto r2 = b.makeReader<rotamag::msg::VelocityCommandPubSubType>(t2, "command");
    auto w3 = a.makeWriter<rotamag::msg::CameraFramePubSubType>(t3, "frame");
    auto r3 = b.makeReader<rotamag::msg::CameraFramePubSubType>(t3, "frame");
    ASSERT_TRUE(w1->waitForMatch(5s));
    ASSERT_TRUE(w2->waitForMatch(5s));
    ASSERT_TRUE(w3->waitForMatch(5s));
    ASSERT_TRUE(r1->waitForMatch(5s));  // best effort: a sample sent before the reader matched is gone
    ASSERT_TRUE(r2->waitForMatch(5s));
    ASSERT_TRUE(r3->waitForMatch(5s));
    rotamag::msg::CoilCommand c;
    ASSERT_TRUE(w1->write(c));
    rotamag::msg::VelocityCommand v;
    ASSERT_TRUE(w2->write(v));
    rotamag::msg::CameraFrame f;
    f.data().resize(640u * 480u);
    ASSERT_TRUE(w3->write(f));
    ASSERT_TRUE(r1->waitForSample(5s).has_value());
    ASSERT_TRUE(r2->waitForSample(5s).has_value());
    ASSERT_TRUE(r3->waitForSample(5s).has_value());
    ours = shmFilesOfThisProcess();
    EXPECT_FALSE(ours.empty()) << "SHM transport / data-sharing not in use";
    for (const auto& n : ours) std::printf("  in use: /dev/shm/%s\n", n.c_str());
  }
  const auto now = shmFiles();
  for (const auto& name : ours) {
    if (now.count(name) == 0) continue;
    // Another process may legitimately still map one of these (a parallel test on the same domain that sent to
    // our SHM port); a file nobody maps any more is a leftover.
    EXPECT_TRUE(mappedByAnotherProcess(name)) << "left behind: /dev/shm/" << name;
  }
}

}  // namespace
}  // namespace rotamag::dds

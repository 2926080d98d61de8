#include "lab_network.h"

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <regex>
#include <sstream>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace rotamag::testing {

int shellQuiet(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

std::string shellOutput(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    if (status) *status = -1;
    return out;
  }
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int rc = ::pclose(p);
  if (status) *status = rc;
  return out;
}

LabNetwork::LabNetwork(std::vector<std::string> hosts, int subnet) : hosts_(std::move(hosts)) {
  // Interface names are at most 15 characters: "rm<pid>b" for the bridge, "rm<pid>h<i>" / "rm<pid>n<i>" for veths
  // (pid <= 4194304: 11 characters).
  tag_ = "rm" + std::to_string(getpid());
  bridge_ = tag_ + "b";
  prefix_ = "10.231." + std::to_string(subnet) + ".";
  // Namespaces and bridges of a run that was killed (SIGKILL, ctest timeout: no destructor ran), recognised by
  // the name "rm<pid>_<host>" / "rm<pid>b" of a process that is gone, and ours of an earlier run of this PID.
  std::istringstream listed(shellOutput("ip netns list 2>/dev/null; ip -o link show type bridge 2>/dev/null"));
  static const std::regex stale("^(?:\\d+: )?(rm(\\d+)(?:_[a-z]+|b))[ :@]");
  for (std::string line; std::getline(listed, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, stale)) continue;
    const pid_t owner = static_cast<pid_t>(std::stol(m[2].str()));
    if (owner != getpid() && ::kill(owner, 0) == 0) continue;  // a live run's
    shellQuiet((m[1].str().back() == 'b' ? "ip link del " : "ip netns del ") + m[1].str());
  }
  // No multicast snooping: without an IGMP querier on the segment a snooping bridge may stop forwarding the SPDP
  // group once its timers run out; a lab switch without snooping floods it, as here.
  if (!run("ip link add " + bridge_ + " type bridge mcast_snooping 0") ||
      !run("sysctl -qw net.ipv6.conf." + bridge_ + ".disable_ipv6=1") || !run("ip link set " + bridge_ + " up"))
    return;
  for (size_t i = 0; i < hosts_.size(); ++i) {
    const std::string ns = netns(hosts_[i]), h = tag_ + "h" + std::to_string(i), n = tag_ + "n" + std::to_string(i);
    const std::string in = "ip netns exec " + ns + " ";
    if (!run("ip netns add " + ns) || !run(in + "sysctl -qw net.ipv6.conf.all.disable_ipv6=1") ||
        !run(in + "sysctl -qw net.ipv6.conf.default.disable_ipv6=1") ||
        !run("ip link add " + h + " type veth peer name " + n) || !run("sysctl -qw net.ipv6.conf." + h + ".disable_ipv6=1") ||
        !run("ip link set " + n + " netns " + ns) || !run("ip link set " + h + " master " + bridge_) ||
        !run("ip link set " + h + " up") || !run("ip -n " + ns + " addr add " + ip(hosts_[i]) + "/24 dev " + n) ||
        !run("ip -n " + ns + " link set " + n + " up") || !run("ip -n " + ns + " link set lo up") ||
        // Multicast (the SPDP group 239.255.0.1) leaves through the lab link, as on a lab PC whose default
        // route is its lab NIC.
        !run("ip -n " + ns + " route add 224.0.0.0/4 dev " + n))
      return;
  }
}

LabNetwork::~LabNetwork() {
  for (const auto& h : hosts_) shellQuiet("ip netns del " + netns(h));  // takes its veth pair with it
  shellQuiet("ip link del " + bridge_);
}

bool LabNetwork::run(const std::string& cmd) {
  if (shellQuiet(cmd) == 0) return true;
  error_ = cmd;
  return false;
}

std::string LabNetwork::netns(const std::string& host) const { return tag_ + "_" + host; }

std::string LabNetwork::ip(const std::string& host) const {
  for (size_t i = 0; i < hosts_.size(); ++i)
    if (hosts_[i] == host) return prefix_ + std::to_string(10 + i);
  throw std::invalid_argument("LabNetwork: no host '" + host + "'");
}

std::string LabNetwork::hostSideLink(const std::string& host) const {
  for (size_t i = 0; i < hosts_.size(); ++i)
    if (hosts_[i] == host) return tag_ + "h" + std::to_string(i);
  throw std::invalid_argument("LabNetwork: no host '" + host + "'");
}

std::vector<std::string> LabNetwork::exec(const std::string& host) const {
  ip(host);  // throws for an unknown host
  return {"/usr/sbin/ip", "netns", "exec", netns(host)};
}

LabNetwork::Enter::Enter(const LabNetwork& net, const std::string& host) {
  home_fd_ = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
  const std::string path = "/run/netns/" + net.netns(host);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (home_fd_ < 0 || fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot enter network namespace " + path);
  }
  ::close(fd);
}

LabNetwork::Enter::~Enter() {
  if (home_fd_ >= 0) {
    ::setns(home_fd_, CLONE_NEWNET);
    ::close(home_fd_);
  }
}

}  // namespace rotamag::testing

#pragma once
// Test support: a lab network on this machine. Each "host" is a Linux network namespace with one veth link to a
// bridge in the root namespace (the lab switch); addresses 10.231.<subnet>.10+i/24 exist inside the namespaces
// only, the bridge has none, so nothing the hosts send can be routed anywhere else. IPv6 is off on every link
// (no router solicitations, no link-local chatter in the capture). Everything is removed on destruction, also
// when the test failed; a namespace left by a crashed run of the same PID is removed first.
#include <map>
#include <string>
#include <vector>

namespace rotamag::testing {

class LabNetwork {
 public:
  // `hosts`: short names ("rig", "vision", "operator"). `subnet`: third octet of 10.231.x.0/24.
  LabNetwork(std::vector<std::string> hosts, int subnet);
  ~LabNetwork();
  LabNetwork(const LabNetwork&) = delete;
  LabNetwork& operator=(const LabNetwork&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }  // the command that failed
  std::string netns(const std::string& host) const;    // the namespace's name (ip netns)
  std::string ip(const std::string& host) const;       // the host's address
  std::string hostSideLink(const std::string& host) const;  // the root-namespace end of its veth (on the bridge)
  std::string bridge() const { return bridge_; }
  std::string subnetPrefix() const { return prefix_; }  // "10.231.x."
  bool inSubnet(const std::string& ipv4) const { return ipv4.rfind(prefix_, 0) == 0; }
  // The argv prefix that runs a program on `host`.
  std::vector<std::string> exec(const std::string& host) const;

  // Moves the calling thread into `host`'s network namespace for its lifetime (sockets this thread and threads
  // it starts create belong to that host), and back on destruction.
  class Enter {
   public:
    Enter(const LabNetwork& net, const std::string& host);
    ~Enter();
    Enter(const Enter&) = delete;
    Enter& operator=(const Enter&) = delete;

   private:
    int home_fd_ = -1;
  };

 private:
  bool run(const std::string& cmd);
  std::vector<std::string> hosts_;
  std::string tag_, bridge_, prefix_, error_;
};

// A shell command's exit status, output discarded.
int shellQuiet(const std::string& cmd);
// A shell command's standard output (and its exit status in *status).
std::string shellOutput(const std::string& cmd, int* status = nullptr);

}  // namespace rotamag::testing

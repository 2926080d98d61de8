// DDS-Security (issue 11, docs/security.md): the receiving services accept nothing from a participant without a
// certificate, with a certificate of another CA, or with permissions signed by another CA; an enrolled identity's
// role bounds what it may write; the closed loop holds under the secure profile. Every certificate is made at test
// time by deploy/security/make_lab_ca.sh into this test's scratch folder (no private key is committed).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "rotamag/dds/node.h"
#include "rotamag/msg/coilPubSubTypes.h"
#include "rotamag/msg/devicePubSubTypes.h"
#include "rotamag/msg/healthPubSubTypes.h"
#include "support/bench_stack.h"
#include "support/service_process.h"

using namespace rotamag;
using namespace rotamag::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace rdds = rotamag::dds;

namespace {

constexpr const char* kSecure = "rotamag.participant.secure";
constexpr const char* kPlain = "rotamag.participant";

void run(const std::string& command) {
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system((command + " > /dev/null").c_str());
  if (rc != 0) throw std::runtime_error("failed (" + std::to_string(rc) + "): " + command);
  std::printf("[security] %.1f s: %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), command.c_str());
}

// The lab (every shipped identity, and this test as operator + planner: BenchStack's node sends velocity commands,
// goals and, in some tests, setpoints), a rogue CA that enrols "coil-drive" as drive + planner, and a forged
// folder: the lab's certificate of rotamag-cli (an operator) with permissions the rogue CA signed granting itself
// drive + planner writes.
struct Credentials {
  std::string lab, rogue, forged;
};

Credentials makeCredentials(const std::string& scratch) {
  const std::string script = sourceDir() + "/deploy/security/make_lab_ca.sh";
  Credentials c{scratch + "/lab", scratch + "/rogue", scratch + "/forged"};
  run(script + " lab " + c.lab);
  run(script + " enrol " + c.lab + " integration-test operator,planner");
  run(script + " init " + c.rogue);
  run(script + " enrol " + c.rogue + " coil-drive drive,planner");
  fs::create_directories(c.rogue + "/identities/rotamag-cli");
  for (const char* f : {"cert.pem", "key.pem"})
    fs::copy_file(c.lab + "/identities/rotamag-cli/" + f, c.rogue + "/identities/rotamag-cli/" + f);
  run(script + " grant " + c.rogue + " rotamag-cli drive,planner");
  fs::create_directories(c.forged + "/ca");
  fs::create_directories(c.forged + "/identities/rotamag-cli");
  fs::copy_file(c.lab + "/ca/identity_ca.pem", c.forged + "/ca/identity_ca.pem");  // its certificate is genuine
  fs::copy_file(c.rogue + "/ca/permissions_ca.pem", c.forged + "/ca/permissions_ca.pem");
  fs::copy_file(c.rogue + "/governance.p7s", c.forged + "/governance.p7s");
  for (const char* f : {"cert.pem", "key.pem"})
    fs::copy_file(c.lab + "/identities/rotamag-cli/" + f, c.forged + "/identities/rotamag-cli/" + f);
  fs::copy_file(c.rogue + "/identities/rotamag-cli/permissions.p7s", c.forged + "/identities/rotamag-cli/permissions.p7s");
  return c;
}

// A Node of this process with the given profile, security folder and identity (empty = unset).
std::unique_ptr<rdds::Node> nodeAs(const std::string& name, const std::string& profile, const std::string& dir = "",
                                  const std::string& identity = "") {
  for (const auto& [k, v] : ddsEnvironment()) setenv(k.c_str(), v.c_str(), 1);
  setenv("ROTAMAG_DDS_PARTICIPANT_PROFILE", profile.c_str(), 1);
  if (dir.empty()) unsetenv("ROTAMAG_SECURITY_DIR"); else setenv("ROTAMAG_SECURITY_DIR", dir.c_str(), 1);
  if (identity.empty()) unsetenv("ROTAMAG_SECURITY_IDENTITY"); else setenv("ROTAMAG_SECURITY_IDENTITY", identity.c_str(), 1);
  auto n = std::make_unique<rdds::Node>(name);
  unsetenv("ROTAMAG_DDS_PARTICIPANT_PROFILE");
  unsetenv("ROTAMAG_SECURITY_DIR");
  unsetenv("ROTAMAG_SECURITY_IDENTITY");
  return n;
}

// The environment of a service under the secure profile, enrolled under its own name.
std::map<std::string, std::string> secureServiceEnv(const std::string& lab) {
  auto env = ddsEnvironment();
  env["ROTAMAG_DDS_PARTICIPANT_PROFILE"] = kSecure;
  env["ROTAMAG_SECURITY_DIR"] = lab;
  env["ROTAMAG_CLOCK"] = "wall";
  return env;
}

// The newest health sample of each service, as an observer of the lab sees it.
class HealthWatch {
 public:
  explicit HealthWatch(rdds::Node& node)
      : reader_(node.makeReader<msg::HealthPubSubType>(rdds::topic::kHealth, "state",
                                                       [this](const msg::Health& h, const auto&) {
                                                         std::lock_guard<std::mutex> lock(mutex_);
                                                         latest_[h.service().to_string()] = h;
                                                       })) {}
  bool seen(const std::string& service) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_.count(service) != 0;
  }
  uint64_t counter(const std::string& service, const std::string& name) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = latest_.find(service);
    if (it == latest_.end()) throw std::runtime_error("no health from " + service);
    for (const auto& c : it->second.counters())
      if (c.name().to_string() == name) return c.value();
    return 0;
  }
  // Waits (bounded) until `service` has published health at least once more after now (its counters are fresh).
  bool waitFresh(const std::string& service, std::chrono::milliseconds timeout) const {
    uint64_t seq0 = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = latest_.find(service);
      if (it != latest_.end()) seq0 = it->second.header().seq();
    }
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = latest_.find(service);
        if (it != latest_.end() && it->second.header().seq() > seq0 + 1) return true;  // +1: one period started after now
      }
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, msg::Health> latest_;
  std::unique_ptr<rdds::Reader<msg::Health>> reader_;
};

// What every intruder tries for `seconds`: 2 A on coil x enabled (a plain command the plant would apply) and a
// 5 mT field about z at 10 rad/s (a setpoint the drive would accept), 100 times a second; `each` runs after every
// round (the judge looks at the receiver while the writes flow). A writer the identity may not create is skipped.
struct Attempt {
  uint64_t commands_written = 0, setpoints_written = 0;
};

Attempt writeActuation(rdds::Node& node, double seconds, bool commands_too, bool setpoints_too,
                       const std::function<void()>& each) {
  std::unique_ptr<rdds::Writer<msg::CoilCommand>> commands;
  std::unique_ptr<rdds::Writer<msg::RotatingFieldSetpoint>> setpoints;
  if (commands_too) commands = node.makeWriter<msg::CoilCommandPubSubType>(rdds::topic::kCoilCommand, "stream");
  if (setpoints_too)
    setpoints = node.makeWriter<msg::RotatingFieldSetpointPubSubType>(rdds::topic::kFieldSetpoint, "setpoint");
  Attempt a;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (commands) {
      msg::CoilCommand c;
      c.current({2.0, 0.0, 0.0});
      c.current_rate({0.0, 0.0, 0.0});
      c.enabled(true);
      if (commands->write(c)) ++a.commands_written;
    }
    if (setpoints) {
      msg::RotatingFieldSetpoint s;
      s.device_id("swimmer1");
      s.axis().z(1.0);
      s.angular_velocity(10.0);
      s.magnitude(0.005);
      s.enable(true);
      if (setpoints->write(s)) ++a.setpoints_written;
    }
    each();
    std::this_thread::sleep_for(10ms);
  }
  return a;
}

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Each intruder and how the receiver shows the rejection: the participant listener's "REJECTED" line and the
// health count security_rejected_participants when authentication fails (no certificate, another CA), or Fast DDS's
// own error line when the certificate is genuine but the permissions' signature is not the lab's (Fast DDS 2.9
// reports that case to no listener, docs/security.md).
struct Intruder {
  const char* what;
  std::function<std::unique_ptr<rdds::Node>()> make;
  bool counted;            // security_rejected_participants grows
  const char* log_text;    // in the receiver's log after the attempt
};

std::vector<Intruder> intruders(const Credentials& c) {
  return {
      {"no certificate (default profile)", [] { return nodeAs("intruder-plain", kPlain); }, true, "REJECTED"},
      {"certificate of another CA (posing as coil-drive)",
       [c] { return nodeAs("intruder-rogue-ca", kSecure, c.rogue, "coil-drive"); }, true, "REJECTED"},
      {"lab certificate, permissions signed by another CA",
       [c] { return nodeAs("intruder-forged-permissions", kSecure, c.forged, "rotamag-cli"); }, false,
       "Error validating remote permissions"},
  };
}

// One receiving service under the secure profile, the three intruders, then an enrolled writer of the role as the
// control that the same writes are accepted when the sender may make them. `received` is the service's health count
// of samples its readers delivered (rotamag/dds/node_impl.h).
void judgeAtReceiver(const std::string& scratch_name, const std::string& service, const std::string& exe,
                     const std::string& control_identity, bool writes_commands,
                     const std::function<void(rdds::Node&)>& attach_probe,
                     const std::function<bool()>& actuated, const std::function<std::string()>& describe) {
  const std::string scratch = scratchDir(scratch_name + "_" + std::to_string(rdds::domainFromEnvironment()));
  const Credentials creds = makeCredentials(scratch);
  ServiceProcess svc(service, {binDir() + "/" + exe}, secureServiceEnv(creds.lab), scratch + "/" + service + ".log");
  auto observer = nodeAs("integration-test", kSecure, creds.lab);
  HealthWatch health(*observer);
  attach_probe(*observer);
  ASSERT_TRUE(waitFor([&] { return health.seen(service); }, 20s))
      << "no health from " << service << " (the enrolled observer cannot read it)\n" << svc.logTail();
  ASSERT_EQ(health.counter(service, "received"), 0u) << svc.logTail();

  uint64_t rejected_before = health.counter(service, "security_rejected_participants");
  std::string log_before = slurp(svc.logPath());
  for (const Intruder& in : intruders(creds)) {
    auto node = in.make();
    bool actuated_once = false;
    const Attempt a = writeActuation(*node, 3.0, true, true, [&] { actuated_once = actuated_once || actuated(); });
    ASSERT_GT(a.commands_written + a.setpoints_written, 0u) << in.what;
    // The evidence, while the intruder is still there: a handshake the receiver began and the intruder refused is
    // reported once it has not completed for 5 s (rotamag/dds/security.cpp).
    waitFor([&] { return occurrences(slurp(svc.logPath()), in.log_text) > occurrences(log_before, in.log_text); }, 10s);
    ASSERT_TRUE(health.waitFresh(service, 5s)) << svc.logTail();
    const uint64_t rejected = health.counter(service, "security_rejected_participants");
    std::printf("[security] %s -> %s: %lu coil commands + %lu setpoints written; %s received %lu, "
                "rejected participants %lu -> %lu; %s\n", in.what, service.c_str(),
                static_cast<unsigned long>(a.commands_written), static_cast<unsigned long>(a.setpoints_written),
                service.c_str(), static_cast<unsigned long>(health.counter(service, "received")),
                static_cast<unsigned long>(rejected_before), static_cast<unsigned long>(rejected), describe().c_str());
    EXPECT_EQ(health.counter(service, "received"), 0u) << in.what << ": a sample reached " << service;
    EXPECT_FALSE(actuated_once) << in.what << ": " << describe();
    if (in.counted) {
      EXPECT_GT(rejected, rejected_before) << in.what << ": no rejection counted\n" << svc.logTail();
    }
    const std::string log = slurp(svc.logPath());
    EXPECT_GT(occurrences(log, in.log_text), occurrences(log_before, in.log_text))
        << in.what << ": no '" << in.log_text << "' in the log\n" << svc.logTail();
    log_before = log;
    rejected_before = rejected;
  }
  EXPECT_EQ(health.counter(service, "commands_applied"), 0u);
  EXPECT_EQ(health.counter(service, "commands_rejected"), 0u);
  EXPECT_EQ(health.counter(service, "rejected_setpoints"), 0u);

  // Control: the enrolled writer of the role, the same writes -> accepted and acted on.
  auto control = nodeAs("integration-control", kSecure, creds.lab, control_identity);
  bool actuated_once = false;
  const Attempt a = writeActuation(*control, 4.0, writes_commands, !writes_commands,
                                   [&] { actuated_once = actuated_once || actuated(); });
  EXPECT_TRUE(actuated_once) << "enrolled " << control_identity << " not accepted: " << describe() << "\n"
                                     << svc.logTail();
  ASSERT_TRUE(health.waitFresh(service, 5s));
  std::printf("[security] control %s -> %s: %lu written, %s received %lu; %s\n", control_identity.c_str(),
              service.c_str(), static_cast<unsigned long>(a.commands_written + a.setpoints_written), service.c_str(),
              static_cast<unsigned long>(health.counter(service, "received")), describe().c_str());
  EXPECT_GT(health.counter(service, "received"), 0u);
}

}  // namespace

// The plant (the amplifier side) applies no coil command from any intruder: its coil currents stay at 0 A; the
// lab's coil-drive identity drives them to 2 A with the same commands.
TEST(Security, PlantAcceptsNoCoilCommandsFromIntruders) {
  std::shared_ptr<rdds::Reader<msg::CoilState>> coils;
  auto probe = [&](rdds::Node& n) { coils = n.makeReader<msg::CoilStatePubSubType>(rdds::topic::kCoilState, "stream"); };
  auto current_x = [&] {
    const auto c = coils ? coils->latest() : std::nullopt;
    return c ? c->current()[0] : NAN;
  };
  judgeAtReceiver("security_plant", "plant-sim", "rotamag-plant-sim", "coil-drive", true, probe,
                  [&] { return std::abs(current_x()) > 1.0; },
                  [&] { return "plant coil x current " + std::to_string(current_x()) + " A"; });
}

// The coil drive accepts no field setpoint from any intruder: it stays idle at 0 T; the lab's field-planner
// identity makes it synthesise 5 mT with the same setpoints.
TEST(Security, DriveAcceptsNoSetpointsFromIntruders) {
  std::shared_ptr<rdds::Reader<msg::DriveStatus>> status;
  auto probe = [&](rdds::Node& n) { status = n.makeReader<msg::DriveStatusPubSubType>(rdds::topic::kDriveStatus, "stream"); };
  auto magnitude = [&] {
    const auto d = status ? status->latest() : std::nullopt;
    return d ? d->requested_magnitude() : NAN;
  };
  judgeAtReceiver("security_drive", "coil-drive", "rotamag-coil-drive", "field-planner", false, probe,
                  [&] { return std::abs(magnitude() - 0.005) < 1e-6; },
                  [&] { return "drive requested magnitude " + std::to_string(magnitude() * 1e3) + " mT"; });
}

// Roles bound an enrolled identity's own writers: an operator tool cannot even create a coil-command or setpoint
// writer (its local access control refuses), but may write operator commands; a drive may write coil commands and
// not setpoints.
TEST(Security, RolesBoundWhatAnIdentityMayWrite) {
  const std::string scratch = scratchDir("security_roles_" + std::to_string(rdds::domainFromEnvironment()));
  const std::string script = sourceDir() + "/deploy/security/make_lab_ca.sh";
  run(script + " init " + scratch + "/lab");
  run(script + " enrol " + scratch + "/lab rotamag-cli operator");
  run(script + " enrol " + scratch + "/lab coil-drive drive");
  auto op = nodeAs("rotamag-cli", kSecure, scratch + "/lab");
  EXPECT_THROW(op->makeWriter<msg::CoilCommandPubSubType>(rdds::topic::kCoilCommand, "stream"), std::runtime_error);
  EXPECT_THROW(op->makeWriter<msg::RotatingFieldSetpointPubSubType>(rdds::topic::kFieldSetpoint, "setpoint"),
               std::runtime_error);
  EXPECT_NO_THROW(op->makeWriter<msg::VelocityCommandPubSubType>(rdds::topic::kVelocityCommand, "command"));
  EXPECT_NO_THROW(op->makeWriter<msg::DriveControlPubSubType>(rdds::topic::kDriveControl, "command"));
  auto drive = nodeAs("coil-drive", kSecure, scratch + "/lab");
  EXPECT_NO_THROW(drive->makeWriter<msg::CoilCommandPubSubType>(rdds::topic::kCoilCommand, "stream"));
  EXPECT_THROW(drive->makeWriter<msg::RotatingFieldSetpointPubSubType>(rdds::topic::kFieldSetpoint, "setpoint"),
               std::runtime_error);
  // The secure profile without ROTAMAG_SECURITY_DIR: a clear error naming the variable.
  try {
    nodeAs("coil-drive", kSecure);
    ADD_FAILURE() << "a secure Node without ROTAMAG_SECURITY_DIR was made";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ROTAMAG_SECURITY_DIR"), std::string::npos) << e.what();
  }
  // An identity that was never enrolled: a clear error naming the file and how to enrol.
  try {
    nodeAs("field-planner", kSecure, scratch + "/lab");
    ADD_FAILURE() << "a Node without an enrolled identity was made";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("make_lab_ca.sh enrol"), std::string::npos) << e.what();
  }
}

namespace {

// CPU seconds (user + system) a process has used so far, from /proc/<pid>/stat; -1 if it cannot be read.
double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return -1;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// Open-loop hover, then the closed loop holds the localized position (plant with cameras, localization, coil drive,
// field planner and this test's node, on the simulated clock); returns max |p - goal| [m] over 10 s and prints
// each service's CPU seconds per model second over the hold (the cost of the profile).
double hoverUnder(const std::string& profile, const std::string& lab, const std::string& name,
                  const std::function<void()>& during_hold = {}) {
  setenv("ROTAMAG_DDS_PARTICIPANT_PROFILE", profile.c_str(), 1);
  if (lab.empty()) unsetenv("ROTAMAG_SECURITY_DIR"); else setenv("ROTAMAG_SECURITY_DIR", lab.c_str(), 1);
  unsetenv("ROTAMAG_SECURITY_IDENTITY");
  StackOptions o{name};
  o.start_localization = true;
  BenchStack s(o);
  s.waitReady(60.0);
  const Vec3 p0 = holdWhereItIs(s, 3);
  s.advance(8);
  const char* services[] = {"plant", "drive", "planner", "localization"};
  std::map<std::string, double> cpu0;
  for (const char* svc : services) cpu0[svc] = cpuSeconds(s.service(svc)->pid());
  const auto wall0 = std::chrono::steady_clock::now();
  std::thread side;
  if (during_hold) side = std::thread(during_hold);
  const auto hold = s.record(10.0);
  if (side.joinable()) side.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (hold.size() < 500) throw std::runtime_error("too few ground-truth samples\n" + s.logs());
  const double model = hold.back().t - hold.front().t;
  std::string cpu;
  for (const char* svc : services)
    cpu += std::string(" ") + svc + " " + std::to_string((cpuSeconds(s.service(svc)->pid()) - cpu0[svc]) / model).substr(0, 5);
  double worst = 0;
  for (const auto& h : hold) worst = std::max(worst, (h.p - p0).norm());
  std::printf("[security] %s closed-loop hover: max |p - goal| = %.1f um over %.1f s model time (%zu samples, %.1f s "
              "wall); CPU s per model s:%s\n", profile.c_str(), worst * 1e6, model, hold.size(), wall, cpu.c_str());
  for (const char* svc : services) {
    const std::string log = slurp(s.service(svc)->logPath());
    const bool secure = log.find("DDS-Security identity") != std::string::npos;
    EXPECT_EQ(secure, !lab.empty()) << svc << (secure ? " ran secure" : " did not run secure");
    if (!during_hold) {
      EXPECT_EQ(log.find("REJECTED"), std::string::npos) << svc << " rejected a lab participant";
    } else if (std::string(svc) == "plant" || std::string(svc) == "drive") {
      EXPECT_NE(log.find("REJECTED"), std::string::npos) << svc << ": no intruder rejected";
    }
  }
  unsetenv("ROTAMAG_DDS_PARTICIPANT_PROFILE");
  unsetenv("ROTAMAG_SECURITY_DIR");
  return worst;
}

}  // namespace

// The closed loop holds a hover under the secure profile (every service and this test's node authenticated and
// encrypted, 1.2 MB camera frames included), within the same +-50 um as tests/integration/closed_loop_test.cpp.
// While the hover is recorded the three intruders of the tests above, one after the other, write 2 A coil commands
// and 5 mT setpoints: the hover does not notice (the same bound; on the simulated clock the run is deterministic, so
// the figure equals the one without intruders, docs/performance.md), and the plant and the drive log the rejections.
TEST(Security, ClosedLoopHoverHoldsUnderTheSecureProfile) {
  const std::string scratch = scratchDir("security_closed_loop_" + std::to_string(rdds::domainFromEnvironment()));
  const Credentials creds = makeCredentials(scratch);
  auto intrude = [&] {
    for (const Intruder& in : intruders(creds)) {
      auto node = in.make();
      const Attempt a = writeActuation(*node, 3.0, true, true, [] {});
      std::printf("[security] during the hold: %s wrote %lu coil commands + %lu setpoints\n", in.what,
                  static_cast<unsigned long>(a.commands_written), static_cast<unsigned long>(a.setpoints_written));
    }
  };
  const double worst = hoverUnder(kSecure, creds.lab, "security_closed_loop", intrude);
  EXPECT_LT(worst, 50e-6) << "hover not held";
}

// A bench, not a test: the same hover on the default profile, for the CPU comparison in docs/security.md
// (--gtest_also_run_disabled_tests).
TEST(Security, DISABLED_ClosedLoopHoverPlainProfileForComparison) {
  EXPECT_LT(hoverUnder(kPlain, "", "security_closed_loop_plain"), 50e-6) << "hover not held";
}

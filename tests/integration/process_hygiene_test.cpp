// Process hygiene of the test support: a SIGKILLed service's Fast DDS data-sharing files are removed (only its
// own, only once nobody maps them; kept for profiles that turn data-sharing on), a killed service never takes a
// peer with it, and services die with a test process that is killed.
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "support/service_process.h"

using namespace rotamag::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

bool exists(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0;
}

// Every data-sharing mapping of `pid`, with " (deleted)" kept so a test can see unlinked-while-mapped files.
std::set<std::string> mappingsOf(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/maps");
  std::set<std::string> out;
  std::string line;
  while (std::getline(f, line)) {
    const size_t at = line.find("/dev/shm/fast_datasharing_");
    if (at != std::string::npos) out.insert(line.substr(at));
  }
  return out;
}

bool anyDeleted(const std::set<std::string>& maps) {
  for (const auto& m : maps)
    if (m.find(" (deleted)") != std::string::npos) return true;
  return false;
}

// Gone = no such process, or a zombie (it no longer runs; init reaps it).
bool processGone(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t close = s.rfind(')');
  return close != std::string::npos && close + 2 < s.size() && s[close + 2] == 'Z';
}

template <class Pred>
bool waitUntil(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// The cleanup can tell "unused" apart here: file leases work on /dev/shm, or every /proc entry is readable.
bool cleanupCanDecide() {
  const std::string probe = "/dev/shm/rotamag_lease_probe_" + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_RDWR | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) ::close(fd);
  const bool lease = datasharing::leaseCheck(probe) == datasharing::LeaseResult::kUnused;
  ::unlink(probe.c_str());
  bool complete = false;
  datasharing::filesInUse(&complete);
  return lease || complete;
}

// A data-sharing-like name whose GUID prefix carries `pid` (bytes 4-5, LE) and an entity id Fast DDS does not use.
std::string fakeName(pid_t pid, int n) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "/dev/shm/fast_datasharing_01.0f.ee.ee.%02x.%02x.52.4d.00.00.00.00_ff.ff.ff.%02x",
                static_cast<unsigned>(pid) & 0xFF, (static_cast<unsigned>(pid) >> 8) & 0xFF, n);
  return buf;
}

void createFile(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_EXCL, 0644);
  ASSERT_GE(fd, 0) << p << ": " << std::strerror(errno);
  ASSERT_EQ(::ftruncate(fd, 4096), 0);
  ::close(fd);
}

void* mapFile(const std::string& p) {
  const int fd = ::open(p.c_str(), O_RDWR);
  if (fd < 0) return nullptr;
  void* m = ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);  // the mapping alone keeps it in use
  return m == MAP_FAILED ? nullptr : m;
}

}  // namespace

// The cleanup rule without DDS: a forked child maps fake data-sharing files, is SIGKILLed; only the files it
// mapped and that carry its PID are candidates, and one the test process still maps is kept until unmapped.
TEST(ProcessHygiene, OnlyUnusedFilesOfTheKilledProcessAreRemoved) {
  if (!cleanupCanDecide()) GTEST_SKIP() << "no file leases and some /proc/<pid>/maps unreadable: the cleanup keeps everything";

  int to_child[2], to_parent[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(to_parent), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Maps every NUL-terminated name it is sent (async-signal-safe calls only), acks, then waits to be killed.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives a failed test
    ::close(to_child[1]);
    ::close(to_parent[0]);
    char buf[4096];
    size_t len = 0;
    for (;;) {
      const ssize_t n = ::read(to_child[0], buf + len, sizeof(buf) - 1 - len);
      if (n <= 0) break;
      len += static_cast<size_t>(n);
    }
    for (size_t i = 0; i < len;) {
      const char* name = buf + i;
      const int fd = ::open(name, O_RDWR);
      if (fd >= 0) {
        ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
        ::close(fd);
      }
      while (i < len && buf[i]) ++i;
      ++i;
    }
    const char ok = 'k';
    ssize_t ignored = ::write(to_parent[1], &ok, 1);
    (void)ignored;
    for (;;) ::pause();
  }
  ::close(to_child[0]);
  ::close(to_parent[1]);

  const std::string shared = fakeName(child, 1);     // mapped by child and by this test process
  const std::string own = fakeName(child, 2);        // mapped by the child only
  const std::string unmapped = fakeName(child, 3);   // carries its PID but it never maps it
  const std::string other = fakeName(child ^ 1, 4);  // mapped by the child, created by "another" PID
  for (const auto& p : {shared, own, unmapped, other}) createFile(p);
  void* mine = mapFile(shared);
  ASSERT_NE(mine, nullptr);
  std::string msg;
  for (const auto& p : {shared, own, other}) msg += p + '\0';
  ASSERT_EQ(::write(to_child[1], msg.data(), msg.size()), static_cast<ssize_t>(msg.size()));
  ::close(to_child[1]);
  char ack = 0;
  pollfd pfd{to_parent[0], POLLIN, 0};
  const bool acked = ::poll(&pfd, 1, 10000) == 1 && ::read(to_parent[0], &ack, 1) == 1;
  ::close(to_parent[0]);
  if (!acked) {
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    for (const auto& p : {shared, own, unmapped, other}) ::unlink(p.c_str());
    FAIL() << "mapping child did not answer";
  }

  std::set<std::string> candidates = datasharing::ownMappedFiles(child);
  EXPECT_EQ(candidates, (std::set<std::string>{shared, own}));
  ::kill(child, SIGKILL);
  int st = 0;
  ASSERT_EQ(::waitpid(child, &st, 0), child);

  auto removed = datasharing::unlinkUnused(candidates);
  EXPECT_EQ(removed, std::vector<std::string>{own});
  EXPECT_EQ(candidates, std::set<std::string>{shared}) << "still mapped here: kept for later";
  EXPECT_TRUE(exists(shared));
  EXPECT_FALSE(exists(own));
  EXPECT_TRUE(exists(unmapped)) << "never a candidate";
  EXPECT_TRUE(exists(other)) << "another PID's file";

  // The lease check sees the mapping too (it is what covers processes whose /proc entries are unreadable).
  EXPECT_EQ(datasharing::leaseCheck(shared), datasharing::LeaseResult::kInUse);
  ::munmap(mine, 4096);
  EXPECT_EQ(datasharing::leaseCheck(shared), datasharing::LeaseResult::kUnused);
  removed = datasharing::unlinkUnused(candidates);
  EXPECT_EQ(removed, std::vector<std::string>{shared});
  EXPECT_TRUE(candidates.empty());
  EXPECT_FALSE(exists(shared));
  for (const auto& p : {shared, own, unmapped, other}) ::unlink(p.c_str());
}

// Every /dev/shm/fastrtps_* segment `pid` maps (SHM transport: a receiver maps the sender's segment).
std::set<std::string> shmMappingsOf(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/maps");
  std::set<std::string> out;
  std::string line;
  while (std::getline(f, line)) {
    const size_t at = line.find("/dev/shm/fastrtps_");
    if (at != std::string::npos) out.insert(line.substr(at));
  }
  return out;
}

// Real services on this test's domain: plant simulator and coil drive. The drive streams its coil commands (121
// samples each, docs/drive.md) at 1 kHz and is SIGKILLed mid-stream, six times at random instants. With
// data-sharing a writer killed while it held its segment's interprocess mutex made the plant's reader throw
// ("owner died without unlocking") and the plant terminate (1 run in 4); the profiles keep every role off
// data-sharing for that reason (docs/decisions.md "No data-sharing"). The plant must outlive every kill, and no
// process of the pair maps a data-sharing file at all.
TEST(ProcessHygiene, KilledDriveNeverTakesThePlantWithIt) {
  const std::string scratch = scratchDir("process_hygiene_killed_drive");
  const fs::path config_dir = fs::path(sourceDir()) / "deploy" / "config";
  auto abs = [&](const std::string& p) { return (fs::path(p).is_relative() ? config_dir / p : fs::path(p)).string(); };
  YAML::Node plant = YAML::LoadFile((config_dir / "plant.yaml").string());
  if (plant["coils"]) plant["coils"] = abs(plant["coils"].as<std::string>());
  for (auto d : plant["devices"]) d["file"] = abs(d["file"].as<std::string>());
  plant.remove("cameras");
  YAML::Node drive = YAML::LoadFile((config_dir / "drive.yaml").string());
  drive["port"] = "sim";
  {
    std::ofstream(scratch + "/plant.yaml") << plant;
    std::ofstream(scratch + "/drive.yaml") << drive;
  }
  const auto env = ddsEnvironment();
  const std::string bin = binDir();
  ServiceProcess p("plant", {bin + "/rotamag-plant-sim", "--config", scratch + "/plant.yaml"}, env, scratch + "/plant.log");
  ASSERT_TRUE(waitUntil([&] { return !shmMappingsOf(p.pid()).empty(); }, 30s)) << p.logTail();

  std::srand(static_cast<unsigned>(::getpid()));
  for (int round = 0; round < 6; ++round) {
    const std::set<std::string> before = shmMappingsOf(p.pid());
    ServiceProcess d("drive",
                     {bin + "/rotamag-coil-drive", "--config", scratch + "/drive.yaml", "--coils",
                      (config_dir / "coils.yaml").string()},
                     env, scratch + "/drive_" + std::to_string(round) + ".log");
    // The plant has mapped the drive's SHM segment: the drive's samples reach it.
    const bool reached = waitUntil(
        [&] {
          for (const auto& m : shmMappingsOf(p.pid()))
            if (!before.count(m)) return true;
          return false;
        },
        30s);
    ASSERT_TRUE(reached) << "round " << round << "\n" << d.logTail() << "\n" << p.logTail();
    std::this_thread::sleep_for(std::chrono::milliseconds(300 + std::rand() % 700));  // mid-stream, any phase
    EXPECT_TRUE(mappingsOf(d.pid()).empty()) << "the drive maps a data-sharing file: " << *mappingsOf(d.pid()).begin();
    EXPECT_TRUE(mappingsOf(p.pid()).empty()) << "the plant maps a data-sharing file: " << *mappingsOf(p.pid()).begin();
    d.kill9();
    std::this_thread::sleep_for(200ms);
    ASSERT_TRUE(p.running()) << "the plant died with the drive in round " << round << "\n" << p.logTail();
  }
  // Still serving after the dead drives' leases (3 s) ran out.
  std::this_thread::sleep_for(3500ms);
  EXPECT_TRUE(p.running()) << p.logTail();
  EXPECT_EQ(p.stop(), 0) << p.logTail();
}

// A test process that is SIGKILLed takes its services with it (PR_SET_PDEATHSIG in ServiceProcess's child).
TEST(ProcessHygiene, ServiceDiesWithKilledTestProcess) {
  const std::string scratch = scratchDir("process_hygiene_pdeathsig");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t helper = ::fork();
  ASSERT_GE(helper, 0);
  if (helper == 0) {  // stands in for a test process: starts a service, then is killed
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::close(fds[0]);
    auto* s = new ServiceProcess("sleeper", {"/bin/sleep", "60"}, {}, scratch + "/sleeper.log");
    const pid_t pid = s->pid();
    ssize_t ignored = ::write(fds[1], &pid, sizeof(pid));
    (void)ignored;
    for (;;) ::pause();
  }
  ::close(fds[1]);
  pid_t service = -1;
  const ssize_t n = ::read(fds[0], &service, sizeof(service));
  ::close(fds[0]);
  ASSERT_EQ(n, static_cast<ssize_t>(sizeof(service)));
  ASSERT_GT(service, 0);
  EXPECT_FALSE(processGone(service));

  ::kill(helper, SIGKILL);
  int st = 0;
  ASSERT_EQ(::waitpid(helper, &st, 0), helper);
  const bool gone = waitUntil([&] { return processGone(service); }, 5000ms);
  if (!gone) ::kill(service, SIGKILL);  // by PID: nothing left behind even when the test fails
  EXPECT_TRUE(gone) << "service pid " << service << " outlived its killed parent";
}

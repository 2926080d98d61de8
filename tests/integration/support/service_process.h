#pragma once
// Test support: start a service executable as a child process (own process group, log to a file), and stop
// it by its PID (SIGTERM, then SIGKILL after a grace period). Never by name.
//
// A SIGKILLed Fast DDS process leaves its data-sharing segments (/dev/shm/fast_datasharing_<guid>) behind;
// `fastdds shm clean` does not remove those. Whenever this class SIGKILLs a service it removes them itself
// (datasharing:: below): only files the killed process had mapped *and* created (its PID is in their GUID
// prefix), and only once no live process maps or holds them open. Files still in use are retried after each
// later stop() and at program exit.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace rotamag::testing {

// Polls `pred` every `poll` until it holds or `timeout` has passed (a bounded wait); returns its last value.
template <class Pred>
bool waitFor(Pred pred, std::chrono::milliseconds timeout,
             std::chrono::milliseconds poll = std::chrono::milliseconds(20)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(poll);
  }
  return pred();
}

class ServiceProcess {
 public:
  ServiceProcess(std::string name, std::vector<std::string> argv, std::map<std::string, std::string> env,
                 std::string log_path);
  ~ServiceProcess();  // stop()
  ServiceProcess(const ServiceProcess&) = delete;
  ServiceProcess& operator=(const ServiceProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();                       // reaps if it exited
  int stop(double grace_s = 5.0);       // SIGTERM, wait, SIGKILL; returns exit status (or -signal)
  void kill9();                         // SIGKILL now (crash simulation), reaped, its data-sharing files removed
  const std::string& logPath() const { return log_path_; }
  std::string logTail(size_t bytes = 4000) const;

 private:
  void killAndReap(pid_t target);       // SIGKILL to `target` (PID or -group), reap, clean data-sharing files

  std::string name_;
  std::string log_path_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

// Cleanup of Fast DDS data-sharing segments of killed processes. Fast DDS 2.9 names them
// /dev/shm/fast_datasharing_<GUID prefix, 12 bytes "01.0f.hh.hh.PP.PP.rr.rr.ii.ii.ii.ii">_<entity id>, one per
// data-sharing writer (its payload pool) and reader (its notification segment). Prefix bytes 4-5 are the low
// 16 bits of the creator's PID, least significant byte first; bytes 6-7 are random (rtps/common/GuidUtils.hpp).
namespace datasharing {

// True if `path` is /dev/shm/fast_datasharing_* and its GUID prefix carries `pid` (low 16 bits, LE).
bool namedForPid(const std::string& path, pid_t pid);
// The data-sharing files `pid` maps now that it created itself. Read *before* killing it.
std::set<std::string> ownMappedFiles(pid_t pid);
// Every /dev/shm/fast_datasharing_* file some live process maps or holds open now (a "(deleted)" mapping
// counts under its name). `complete` is false when some process's /proc entries could not be read.
std::set<std::string> filesInUse(bool* complete = nullptr);
// Whether any process at all has `path` open or mapped, by trying a write lease (fcntl F_SETLEASE F_WRLCK, which
// the kernel grants only when no other open file description of it exists; works for processes whose /proc
// entries we cannot read). kUnknown: no lease possible (not our file, leases disabled). With unlink_if_unused the
// file is unlinked while the lease is held.
enum class LeaseResult { kUnused, kInUse, kGone, kUnknown };
LeaseResult leaseCheck(const std::string& path, bool unlink_if_unused = false);
// Unlinks each candidate that exists and that no live process maps or has open: none in the /proc scan *and*
// the lease granted (without a lease, only if the /proc scan was complete). Keeps the others; drops candidates
// that are gone. Returns the files it unlinked.
std::vector<std::string> unlinkUnused(std::set<std::string>& candidates);
// Process-wide list of candidates still in use after a kill; sweepDeferred() retries them (after every
// ServiceProcess::stop(), and at exit). Returns how many are still pending.
void defer(const std::set<std::string>& candidates);
size_t sweepDeferred();

}  // namespace datasharing

// The binaries folder (build/bin) and source folder, from compile definitions.
std::string binDir();
std::string sourceDir();
// The whole file as a string (empty if it cannot be read): logs and outputs for assertions and failure messages.
std::string slurp(const std::string& path);
// A fresh scratch folder for this test (under the build tree), created empty.
std::string scratchDir(const std::string& test_name);
// Every DDS participant in tests stays on this machine: the project profile (SHM + 127.0.0.1).
std::map<std::string, std::string> ddsEnvironment();

// The shipped profiles as seen from another host: the SHM transport taken out of every participant's user transports
// (the descriptor stays defined, unused), and the opt-in shm_only participant, which would have none left, dropped.
// Throws if the shipped file no longer has that shape.
std::string udpOnlyProfiles();

}  // namespace rotamag::testing

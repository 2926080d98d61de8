#include "service_process.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace rotamag::testing {

namespace datasharing {

namespace {

constexpr const char* kShmPrefix = "/dev/shm/fast_datasharing_";
constexpr const char* kDeleted = " (deleted)";

// Whole file through read(2): distinguishes "process gone" (ENOENT/ESRCH) from "not allowed" (EACCES).
bool readProcFile(const std::string& path, std::string& out, int& err) {
  out.clear();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    err = errno;
    return false;
  }
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n > 0) {
      out.append(buf, static_cast<size_t>(n));
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      err = errno;
      ::close(fd);
      return false;
    }
  }
  ::close(fd);
  return true;
}

// The data-sharing file named in one maps line or fd link ("" if none); a " (deleted)" suffix is stripped and
// reported through `deleted`.
std::string dataSharingPath(const std::string& text, bool* deleted = nullptr) {
  const size_t at = text.find(kShmPrefix);
  if (at == std::string::npos) return "";
  std::string p = text.substr(at);
  const size_t dl = std::strlen(kDeleted);
  const bool del = p.size() > dl && p.compare(p.size() - dl, dl, kDeleted) == 0;
  if (del) p.resize(p.size() - dl);
  if (deleted) *deleted = del;
  return p;
}

bool goneError(int err) { return err == ENOENT || err == ESRCH; }

struct Deferred {
  std::mutex mutex;
  std::set<std::string> files;
  // Last chance at exit: by then the test's own participants and every service it started are gone.
  ~Deferred() {
    std::set<std::string> left;
    {
      std::lock_guard<std::mutex> lock(mutex);
      left.swap(files);
    }
    const auto removed = unlinkUnused(left);
    if (!removed.empty() || !left.empty())
      std::fprintf(stderr, "[service_process] at exit: removed %zu data-sharing file(s) of killed services, %zu still in use\n",
                   removed.size(), left.size());
  }
};
Deferred g_deferred;

}  // namespace

bool namedForPid(const std::string& path, pid_t pid) {
  const size_t n = std::strlen(kShmPrefix);
  if (path.compare(0, n, kShmPrefix) != 0) return false;
  // 12 prefix bytes "xx." x11 + "xx", then '_'.
  unsigned b[12];
  int used = 0;
  if (std::sscanf(path.c_str() + n, "%2x.%2x.%2x.%2x.%2x.%2x.%2x.%2x.%2x.%2x.%2x.%2x_%n", &b[0], &b[1], &b[2], &b[3],
                  &b[4], &b[5], &b[6], &b[7], &b[8], &b[9], &b[10], &b[11], &used) != 12 || used == 0)
    return false;
  const unsigned p = static_cast<unsigned>(pid);
  return b[4] == (p & 0xFFu) && b[5] == ((p >> 8) & 0xFFu);
}

std::set<std::string> ownMappedFiles(pid_t pid) {
  std::set<std::string> files;
  std::string maps;
  int err = 0;
  if (!readProcFile("/proc/" + std::to_string(pid) + "/maps", maps, err)) return files;
  std::istringstream lines(maps);
  std::string line;
  while (std::getline(lines, line)) {
    bool deleted = false;
    const std::string p = dataSharingPath(line, &deleted);
    // Mapped and named after this PID: it created the file (a pool of another process it reads from carries that
    // process's PID). A PID alone is not enough: 16 bits of it, and a later process may reuse it.
    if (!p.empty() && !deleted && namedForPid(p, pid)) files.insert(p);
  }
  return files;
}

std::set<std::string> filesInUse(bool* complete) {
  std::set<std::string> used;
  bool all = true;
  DIR* proc = ::opendir("/proc");
  if (!proc) {
    if (complete) *complete = false;
    return used;
  }
  while (dirent* e = ::readdir(proc)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (pid <= 0 || !end || *end != '\0') continue;
    const std::string dir = std::string("/proc/") + e->d_name;
    std::string maps;
    int err = 0;
    if (!readProcFile(dir + "/maps", maps, err)) {
      if (!goneError(err)) all = false;
      continue;
    }
    std::istringstream lines(maps);
    std::string line;
    while (std::getline(lines, line)) {
      const std::string p = dataSharingPath(line);
      if (!p.empty()) used.insert(p);
    }
    // Open descriptors too: between shm_open and mmap a file is only open.
    DIR* fds = ::opendir((dir + "/fd").c_str());
    if (!fds) {
      if (!goneError(errno)) all = false;
      continue;
    }
    while (dirent* f = ::readdir(fds)) {
      if (f->d_name[0] == '.') continue;
      char target[4096];
      const ssize_t n = ::readlinkat(::dirfd(fds), f->d_name, target, sizeof(target) - 1);
      if (n <= 0) continue;
      const std::string p = dataSharingPath(std::string(target, static_cast<size_t>(n)));
      if (!p.empty()) used.insert(p);
    }
    ::closedir(fds);
  }
  ::closedir(proc);
  if (complete) *complete = all;
  return used;
}

LeaseResult leaseCheck(const std::string& path, bool unlink_if_unused) {
  // A write lease is granted only while no other open file description of the file exists, in any process or
  // namespace; a mapping keeps its file description alive, so this also sees mappings we cannot read in /proc.
  // O_NONBLOCK: do not wait on someone else's lease.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return errno == ENOENT ? LeaseResult::kGone : LeaseResult::kUnknown;
  LeaseResult r;
  if (::fcntl(fd, F_SETLEASE, F_WRLCK) == 0) {
    r = LeaseResult::kUnused;
    // Unlinked while we hold the lease: nobody can have opened it meanwhile (an open would break the lease first).
    if (unlink_if_unused && ::unlink(path.c_str()) != 0 && errno != ENOENT) r = LeaseResult::kUnknown;
    ::fcntl(fd, F_SETLEASE, F_UNLCK);
  } else {
    r = errno == EAGAIN ? LeaseResult::kInUse : LeaseResult::kUnknown;  // EACCES (not ours), EINVAL (no leases)
  }
  ::close(fd);
  return r;
}

std::vector<std::string> unlinkUnused(std::set<std::string>& candidates) {
  std::vector<std::string> removed;
  if (candidates.empty()) return removed;
  bool complete = false;
  const std::set<std::string> used = filesInUse(&complete);
  for (auto it = candidates.begin(); it != candidates.end();) {
    struct stat st;
    if (::lstat(it->c_str(), &st) != 0 && errno == ENOENT) {
      it = candidates.erase(it);  // gone already (its creator or someone else removed it)
      continue;
    }
    if (used.count(*it)) {  // a process we can see maps it or has it open
      ++it;
      continue;
    }
    const LeaseResult lease = leaseCheck(*it, true);
    bool gone = lease == LeaseResult::kUnused || lease == LeaseResult::kGone;
    if (lease == LeaseResult::kUnknown && complete) {
      // No lease possible here: the /proc scan alone decides, and only when it saw every process.
      gone = ::unlink(it->c_str()) == 0 || errno == ENOENT;
    }
    if (gone) {
      if (lease != LeaseResult::kGone) removed.push_back(*it);
      it = candidates.erase(it);
    } else {
      ++it;
    }
  }
  return removed;
}

void defer(const std::set<std::string>& candidates) {
  std::lock_guard<std::mutex> lock(g_deferred.mutex);
  g_deferred.files.insert(candidates.begin(), candidates.end());
}

size_t sweepDeferred() {
  std::lock_guard<std::mutex> lock(g_deferred.mutex);
  unlinkUnused(g_deferred.files);
  return g_deferred.files.size();
}

}  // namespace datasharing

ServiceProcess::ServiceProcess(std::string name, std::vector<std::string> argv, std::map<std::string, std::string> env,
                               std::string log_path)
    : name_(std::move(name)), log_path_(std::move(log_path)) {
  if (argv.empty()) throw std::invalid_argument("ServiceProcess: empty argv");
  // Everything the child needs is built before fork: the test process has threads (DDS), so the child may only
  // make async-signal-safe calls (no setenv/malloc) until exec.
  std::map<std::string, std::string> merged;
  for (char** e = environ; e && *e; ++e) {
    const char* eq = std::strchr(*e, '=');
    if (eq) merged[std::string(*e, static_cast<size_t>(eq - *e))] = eq + 1;
  }
  for (const auto& [k, v] : env) merged[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : merged) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, args;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t parent = ::getpid();

  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Die with the test: a crashed or SIGKILLed test must not leave services running. (The death signal comes
    // when the forking *thread* exits; tests start services from the test's main thread.) Checking the parent
    // after prctl closes the race with a parent that died before it.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) _exit(127);
    setpgid(0, 0);
    sigset_t none;  // a test that called shutdown::install() blocks SIGTERM/SIGINT; the service must not inherit it
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    int fd = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    int devnull = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  setpgid(pid_, pid_);
}

ServiceProcess::~ServiceProcess() { stop(); }

bool ServiceProcess::running() {
  if (pid_ <= 0 || reaped_) return false;
  pid_t r = waitpid(pid_, &status_, WNOHANG);
  if (r == pid_) reaped_ = true;
  return !reaped_;
}

void ServiceProcess::killAndReap(pid_t target) {
  // Its mappings must be read while it lives; they vanish with it.
  std::set<std::string> files = datasharing::ownMappedFiles(pid_);
  ::kill(target, SIGKILL);
  while (waitpid(pid_, &status_, 0) < 0 && errno == EINTR) {
  }
  reaped_ = true;
  const size_t found = files.size();
  const auto removed = datasharing::unlinkUnused(files);
  // The rest is still mapped by peers that have not yet noticed the death (lease 3 s): retried later.
  datasharing::defer(files);
  if (found)
    std::fprintf(stderr, "[service_process] %s (pid %d) killed: removed %zu of its %zu data-sharing file(s), %zu still in use\n",
                 name_.c_str(), static_cast<int>(pid_), removed.size(), found, files.size());
}

int ServiceProcess::stop(double grace_s) {
  if (pid_ <= 0) return 0;
  if (running()) {
    ::kill(pid_, SIGTERM);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (running() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (running()) killAndReap(-pid_);  // its own process group
  }
  // A service that stopped may have been the last user of a killed one's files.
  datasharing::sweepDeferred();
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return -WTERMSIG(status_);
  return 0;
}

void ServiceProcess::kill9() {
  if (running()) killAndReap(pid_);
}

std::string ServiceProcess::logTail(size_t bytes) const {
  std::ifstream f(log_path_);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  return s.size() > bytes ? s.substr(s.size() - bytes) : s;
}

std::string binDir() { return ROTAMAG_TEST_BIN_DIR; }
std::string sourceDir() { return ROTAMAG_TEST_SOURCE_DIR; }

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string scratchDir(const std::string& test_name) {
  std::filesystem::path p = std::filesystem::path(ROTAMAG_TEST_SCRATCH_DIR) / test_name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

std::string udpOnlyProfiles() {
  std::ifstream in(sourceDir() + "/deploy/dds/rotamag_profiles.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string x = text.str();
  const std::string shm_only = "<participant profile_name=\"rotamag.participant.shm_only\">";
  const size_t from = x.find(shm_only);
  const size_t to = from == std::string::npos ? from : x.find("</participant>", from);
  if (to == std::string::npos) throw std::runtime_error("udpOnlyProfiles: no rotamag.participant.shm_only");
  x.erase(from, to + std::string("</participant>").size() - from);
  const std::regex shm_user("(<userTransports>\\s*)<transport_id>rotamag\\.shm</transport_id>");
  const std::string udp_only = std::regex_replace(x, shm_user, "$1");
  if (udp_only == x || std::regex_search(udp_only, shm_user)) throw std::runtime_error("udpOnlyProfiles: SHM not removed");
  return udp_only;
}

std::map<std::string, std::string> ddsEnvironment() {
  std::map<std::string, std::string> env;
  const char* domain = std::getenv("ROTAMAG_DOMAIN_ID");
  if (domain) env["ROTAMAG_DOMAIN_ID"] = domain;
  env["ROTAMAG_DDS_PROFILES"] = sourceDir() + "/deploy/dds/rotamag_profiles.xml";
  env["ROTAMAG_CONFIG_DIR"] = sourceDir() + "/deploy/config";
  return env;
}

}  // namespace rotamag::testing

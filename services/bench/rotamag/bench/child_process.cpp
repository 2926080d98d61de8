#include "rotamag/bench/child_process.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/eventfd.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <initializer_list>

extern char** environ;

namespace rotamag::bench {

namespace {

void closeFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Only async-signal-safe calls between fork and exec (the launcher has threads: DDS, readers).
[[noreturn]] void execChild(char* const* argv, char* const* envp, int out_w, int err_w, int errpipe_w, pid_t parent) {
  // Die with the launcher: if it crashes or is SIGKILLed (no stopAll), the kernel sends SIGTERM, which every
  // service handles as a clean shutdown. The signal comes when the forking *thread* exits, so children are
  // spawned from the launcher's main thread. A parent that died before prctl is caught by the getppid check.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(127);
  ::setpgid(0, 0);  // own process group: the terminal's Ctrl-C reaches only the launcher, which stops us in order
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  ::dup2(out_w, STDOUT_FILENO);
  ::dup2(err_w, STDERR_FILENO);
  // Dispositions set to "ignore" survive exec: give the child the defaults back.
  struct sigaction dfl;
  std::memset(&dfl, 0, sizeof(dfl));
  dfl.sa_handler = SIG_DFL;
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT, SIGCHLD}) ::sigaction(s, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  // No inherited descriptor (DDS sockets, other children's pipes) outlives exec; the error pipe closes at exec.
  if (::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC) != 0) {
    for (int fd = 3; fd < 4096; ++fd) ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }
  ::execvpe(argv[0], argv, envp);
  const int err = errno;
  ssize_t ignored = ::write(errpipe_w, &err, sizeof(err));
  (void)ignored;
  ::_exit(127);
}

}  // namespace

ChildProcess::ChildProcess(const ChildSpec& spec, OutputSink& sink) : spec_(spec), sink_(sink) {
  if (spec_.argv.empty()) throw SpawnError(spec_.name + ": empty command");

  // Everything the child needs is built before fork.
  std::map<std::string, std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const char* eq = std::strchr(*e, '=');
    if (eq) env[std::string(*e, static_cast<size_t>(eq - *e))] = eq + 1;
  }
  for (const auto& [k, v] : spec_.environment) env[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, argv;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = spec_.argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int out[2], err[2], errpipe[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw SpawnError(spec_.name + ": pipe: " + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]), ::close(out[1]);
    throw SpawnError(spec_.name + ": pipe: " + std::strerror(errno));
  }
  if (::pipe2(errpipe, O_CLOEXEC) != 0) {
    ::close(out[0]), ::close(out[1]), ::close(err[0]), ::close(err[1]);
    throw SpawnError(spec_.name + ": pipe: " + std::strerror(errno));
  }

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    for (int fd : {out[0], out[1], err[0], err[1], errpipe[0], errpipe[1]}) ::close(fd);
    throw SpawnError(spec_.name + ": fork: " + std::strerror(e));
  }
  if (pid == 0) execChild(argv.data(), envp.data(), out[1], err[1], errpipe[1], parent);

  pid_ = pid;
  ::setpgid(pid, pid);  // also from the parent, so the group exists before we ever signal it
  ::close(out[1]);
  ::close(err[1]);
  ::close(errpipe[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];

  int exec_errno = 0;
  ssize_t n;
  do {
    n = ::read(errpipe[0], &exec_errno, sizeof(exec_errno));
  } while (n < 0 && errno == EINTR);
  ::close(errpipe[0]);
  if (n == static_cast<ssize_t>(sizeof(exec_errno))) {
    int st = 0;
    ::waitpid(pid_, &st, 0);
    status_ = st;
    closeFd(out_fd_);
    closeFd(err_fd_);
    throw SpawnError(spec_.name + ": cannot execute '" + spec_.argv[0] + "': " + std::strerror(exec_errno));
  }

  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  reader_ = std::thread([this] { readLoop(); });
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) stop(std::chrono::milliseconds(2000));
  finishOutput();
  closeFd(wake_fd_);
}

void ChildProcess::readLoop() {
  LinePrefixer out_lines([this](const std::string& l) { sink_.line(spec_.name, false, l); });
  LinePrefixer err_lines([this](const std::string& l) { sink_.line(spec_.name, true, l); });
  bool out_open = true, err_open = true;
  char buf[4096];
  while (out_open || err_open) {
    pollfd fds[3] = {{out_open ? out_fd_ : -1, POLLIN, 0}, {err_open ? err_fd_ : -1, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    const int r = ::poll(fds, 3, -1);
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[2].revents) break;  // asked to give up (a grandchild keeps the pipe open)
    for (int i = 0; i < 2; ++i) {
      if (!fds[i].revents) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof(buf));
      if (n > 0) {
        (i == 0 ? out_lines : err_lines).feed(buf, static_cast<size_t>(n));
      } else if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
        (i == 0 ? out_open : err_open) = false;
      }
    }
  }
  out_lines.flush();
  err_lines.flush();
  reader_done_ = true;
}

void ChildProcess::finishOutput() {
  if (!reader_.joinable()) return;
  // Let the reader drain what the process wrote before it exited, then wake it if the pipe stays open.
  for (int i = 0; i < 100 && !reader_done_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!reader_done_) {
    const uint64_t one = 1;
    ssize_t ignored = ::write(wake_fd_, &one, sizeof(one));
    (void)ignored;
  }
  reader_.join();
  closeFd(out_fd_);
  closeFd(err_fd_);
}

std::optional<int> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) status_ = st;
  return status_;
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return 0;
  if (!poll()) {
    ::kill(pid_, SIGTERM);
    if (!wait(grace)) {
      killed_ = true;
      ::killpg(pid_, SIGKILL);
      int st = 0;
      while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
      }
      status_ = st;
    }
  }
  // The leader is gone; if its group still exists it is still ours (a group id is not reused while any
  // member lives), so nothing it forked is left behind.
  if (::killpg(pid_, 0) == 0) ::killpg(pid_, SIGKILL);
  finishOutput();
  return *status_;
}

std::string describeStatus(int st) {
  if (WIFEXITED(st)) return "exited with code " + std::to_string(WEXITSTATUS(st));
  if (WIFSIGNALED(st)) {
    const int s = WTERMSIG(st);
    return "killed by signal " + std::to_string(s) + " (" + strsignal(s) + ")";
  }
  return "stopped (status " + std::to_string(st) + ")";
}

int exitCodeOf(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return 1;
}

std::optional<int> runToCompletion(const ChildSpec& spec, OutputSink& sink, std::chrono::milliseconds timeout) {
  try {
    ChildProcess p(spec, sink);
    if (auto st = p.wait(timeout)) {
      p.stop(std::chrono::milliseconds(0));  // reaped already; drains the output
      return st;
    }
    return p.stop(std::chrono::milliseconds(1000));
  } catch (const SpawnError&) {
    return std::nullopt;
  }
}

}  // namespace rotamag::bench

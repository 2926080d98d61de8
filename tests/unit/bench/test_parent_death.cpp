// A launcher that crashes or is SIGKILLed takes its services with it: ChildProcess sets PR_SET_PDEATHSIG in
// the child. A forked helper stands in for the launcher (starts children through ChildProcess, reports their
// PIDs, is SIGKILLed); the children must be gone within a bounded wait.
#include <errno.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rotamag/bench/child_process.h"
#include "rotamag/bench/log_output.h"

using namespace rotamag::bench;
using namespace std::chrono_literals;

namespace {

class NullSink : public OutputSink {
 public:
  void line(const std::string&, bool, const std::string&) override {}
};

// Gone = no such process, or a zombie waiting for init (it no longer runs).
bool gone(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t close = s.rfind(')');
  return close != std::string::npos && close + 2 < s.size() && s[close + 2] == 'Z';
}

// Forks a stand-in launcher that starts `scripts` as children and sends their PIDs; returns its PID.
pid_t startLauncher(const std::vector<std::string>& scripts, std::vector<pid_t>& children) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t launcher = ::fork();
  if (launcher == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the stand-in never outlives a failed test
    ::close(fds[0]);
    static NullSink sink;
    std::vector<ChildProcess*> kids;  // leaked on purpose: the helper never stops them, it is killed
    for (size_t i = 0; i < scripts.size(); ++i) {
      kids.push_back(new ChildProcess(ChildSpec{"svc" + std::to_string(i), {"/bin/sh", "-c", scripts[i]}, {}}, sink));
      const pid_t pid = kids.back()->pid();
      ssize_t ignored = ::write(fds[1], &pid, sizeof(pid));
      (void)ignored;
    }
    for (;;) ::pause();
  }
  ::close(fds[1]);
  for (size_t i = 0; i < scripts.size(); ++i) {
    pid_t pid = -1;
    if (::read(fds[0], &pid, sizeof(pid)) != static_cast<ssize_t>(sizeof(pid))) break;
    children.push_back(pid);
  }
  ::close(fds[0]);
  return launcher;
}

bool waitAllGone(const std::vector<pid_t>& pids, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (pid_t p : pids) all = all && gone(p);
    if (all) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
}

}  // namespace

TEST(ChildProcess, ChildrenDieWhenLauncherIsKilled) {
  std::vector<pid_t> children;
  // exec: the PID is the sleep itself; the second one traps SIGTERM into a clean exit like a service does.
  const pid_t launcher = startLauncher({"exec sleep 60", "trap 'exit 0' TERM; while :; do sleep 0.05; done"}, children);
  ASSERT_GT(launcher, 0);
  ASSERT_EQ(children.size(), 2u);
  for (pid_t c : children) EXPECT_FALSE(gone(c)) << c;

  ::kill(launcher, SIGKILL);
  int st = 0;
  ASSERT_EQ(::waitpid(launcher, &st, 0), launcher);
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);

  const bool all_gone = waitAllGone(children, 5000ms);
  for (pid_t c : children)
    if (!gone(c)) ::killpg(c, SIGKILL);  // by PID (its own group): nothing left behind when the test fails
  EXPECT_TRUE(all_gone) << "a child outlived its SIGKILLed launcher";
}

// Control: while the launcher lives, its children keep running (the death signal is not sent early, e.g. when
// some other thread of the launcher ends).
TEST(ChildProcess, ChildrenRunWhileLauncherLives) {
  std::vector<pid_t> children;
  const pid_t launcher = startLauncher({"exec sleep 60"}, children);
  ASSERT_GT(launcher, 0);
  ASSERT_EQ(children.size(), 1u);
  std::this_thread::sleep_for(300ms);  // the children's reader threads in the launcher have started
  EXPECT_FALSE(gone(children[0]));
  ::kill(launcher, SIGKILL);
  int st = 0;
  ::waitpid(launcher, &st, 0);
  EXPECT_TRUE(waitAllGone(children, 5000ms));
  for (pid_t c : children)
    if (!gone(c)) ::killpg(c, SIGKILL);
}

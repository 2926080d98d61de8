// SIGINT/SIGTERM -> orderly shutdown. install() blocks both signals in the calling thread (main, before any
// Fast DDS thread exists), so every thread created later has them blocked too and one thread takes them
// synchronously with sigwait(): a signal never interrupts a Fast DDS thread in the middle of a shared-memory
// transport call (seen: a SIGTERMed motor drive whose SHM sends to a reader all failed from the signal on, so its
// final safe command never arrived). A thread that existed before install() still has the async-signal-safe
// handler (store to a lock-free atomic, write(2) one byte to a self-pipe); a helper thread turns the byte into a
// condition-variable notification so waitFor() wakes at once. A second signal while shutting down restores the
// default action and re-raises it (a stuck service can still be stopped with a second Ctrl-C). Children a
// service starts must reset their signal mask before exec (the bench launcher's child_process does).
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "rotamag/clock/clock.h"
#include "rotamag/dds/node.h"

namespace rotamag::dds::shutdown {

namespace {

static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

std::atomic<bool> g_requested{false};
int g_pipe[2] = {-1, -1};
std::mutex g_mutex;
std::condition_variable g_cv;

void onSignal(int sig) {
  if (g_requested.exchange(true)) {
    // Second signal: give up on the orderly path.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, nullptr);
    raise(sig);
    return;
  }
  const int saved = errno;
  const char byte = 1;
  [[maybe_unused]] ssize_t n = write(g_pipe[1], &byte, 1);
  errno = saved;
}

void notifyAll() {
  { std::lock_guard<std::mutex> lock(g_mutex); }  // orders the flag before a waiter's predicate check
  g_cv.notify_all();
  rotamag::processClock().wake();  // a loop sleeping on the process clock sees the request at once
}

void watcher() {
  char byte;
  for (;;) {
    const ssize_t n = read(g_pipe[0], &byte, 1);
    if (n == 1) notifyAll();
    if (n == 0) return;
    if (n < 0 && errno != EINTR) return;
  }
}

}  // namespace

void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (pipe2(g_pipe, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("shutdown::install: pipe2 failed: ") + std::strerror(errno));
    }
    fcntl(g_pipe[1], F_SETFL, fcntl(g_pipe[1], F_GETFL) | O_NONBLOCK);  // the handler must never block
    std::thread(watcher).detach();
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);  // this thread and every thread it creates from now on
    std::thread([stop_signals] {
      for (;;) {
        int sig = 0;
        if (sigwait(&stop_signals, &sig) != 0) continue;
        if (g_requested.load()) {
          // Second signal: the default action, now (unblocked in this thread, raised at this thread).
          signal(sig, SIG_DFL);
          sigset_t one;
          sigemptyset(&one);
          sigaddset(&one, sig);
          pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
          raise(sig);
          return;
        }
        onSignal(sig);
      }
    }).detach();
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
  });
}

bool requested() { return g_requested.load(); }

bool waitFor(std::chrono::nanoseconds d) {
  std::unique_lock<std::mutex> lock(g_mutex);
  return g_cv.wait_for(lock, d, [] { return g_requested.load(); });
}

void request() {
  g_requested.store(true);
  notifyAll();
}

}  // namespace rotamag::dds::shutdown

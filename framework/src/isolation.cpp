#include "e2coop/isolation.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace e2coop {
namespace {

volatile sig_atomic_t g_stop_requested = 0;
void onStopRequest(int) { g_stop_requested = 1; }

/// The caller's thread's signal mask with SIGUSR1 blocked, restored on scope exit: a stop request
/// that arrives before the child installed its handler waits for it instead of killing the child.
class BlockStopSignal {
 public:
  BlockStopSignal() {
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGUSR1);
    pthread_sigmask(SIG_BLOCK, &block, &saved_);
  }
  ~BlockStopSignal() { pthread_sigmask(SIG_SETMASK, &saved_, nullptr); }
  BlockStopSignal(const BlockStopSignal&) = delete;
  BlockStopSignal& operator=(const BlockStopSignal&) = delete;
  const sigset_t& saved() const { return saved_; }

 private:
  sigset_t saved_{};
};

[[noreturn]] void childMain(const std::function<int(int)>& work, int fd, const sigset_t& mask) {
  struct sigaction action {};
  action.sa_handler = onStopRequest;
  sigaction(SIGUSR1, &action, nullptr);
  g_stop_requested = 0;
  pthread_sigmask(SIG_SETMASK, &mask, nullptr);
  int status = 1;
  try {
    status = work(fd);
  } catch (const std::exception& e) {
    std::cerr << "e2coop: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "e2coop: unknown exception\n";
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::close(fd);
  ::_exit(status);
}

}  // namespace

std::string ChildOutcome::describe() const {
  switch (kind) {
    case Kind::Exited:
      return "exit status " + std::to_string(code);
    case Kind::Signalled: {
      const char* name = strsignal(code);
      return "signal " + std::to_string(code) + (name ? std::string(" (") + name + ")" : "");
    }
    case Kind::Killed:
      return "still running after it was asked to stop";
  }
  return "unknown";
}

bool childStopRequested() { return g_stop_requested != 0; }

bool writeAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

ChildOutcome runInChild(const std::function<int(int fd)>& work, const std::function<bool()>& stop,
                        double grace_s, const std::function<void(std::string_view)>& on_output) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  pid_t pid = -1;
  {
    BlockStopSignal blocked;
    pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      childMain(work, fds[1], blocked.saved());
    }
  }
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  ::close(fds[1]);

  ChildOutcome outcome;
  using Clock = std::chrono::steady_clock;
  bool asked = false, killed = false, open = true;
  Clock::time_point kill_at{};
  char buf[65536];
  while (open) {
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 1);
    if (ready < 0 && errno != EINTR) break;
    if (ready > 0) {
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n > 0) {
        outcome.output.append(buf, static_cast<std::size_t>(n));
        if (on_output) on_output(std::string_view(buf, static_cast<std::size_t>(n)));
        continue;
      }
      if (n == 0 || (errno != EINTR && errno != EAGAIN)) open = false;
    }
    if (!asked && stop && stop()) {
      asked = true;
      ::kill(pid, SIGUSR1);
      kill_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(std::max(0.0, grace_s)));
    }
    if (asked && !killed && Clock::now() >= kill_at) {
      ::kill(pid, SIGKILL);
      killed = true;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (killed && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
    outcome.kind = ChildOutcome::Kind::Killed;
    outcome.code = SIGKILL;
  } else if (WIFSIGNALED(status)) {
    outcome.kind = ChildOutcome::Kind::Signalled;
    outcome.code = WTERMSIG(status);
  } else {
    outcome.kind = ChildOutcome::Kind::Exited;
    outcome.code = WEXITSTATUS(status);
  }
  return outcome;
}

}  // namespace e2coop

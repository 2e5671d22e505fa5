#include "e2coop/exec/process_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <stdexcept>
#include <vector>

namespace e2coop::exec {
namespace {

using Clock = std::chrono::steady_clock;

volatile sig_atomic_t g_signal_stop = 0;  // SIGINT/SIGTERM under StopSignals, or requestStop()
volatile sig_atomic_t g_parent_stop = 0;  // in a child: the parent asked it to stop (SIGUSR1)
void onStopSignal(int) { g_signal_stop = 1; }
void onParentStop(int) { g_parent_stop = 1; }

/// File descriptors a forked child must not keep: the read ends of this process's pools and,
/// when this process is itself a child, its own channel to its parent. Lock-free slots, because a
/// child forked while another thread holds a lock could never take it.
/// A slot holds fd + 1; 0 is free.
constexpr std::size_t kSlots = 256;
std::atomic<int> g_inherited[kSlots];

void remember(int fd) {
  for (auto& s : g_inherited) {
    int expected = 0;
    if (s.compare_exchange_strong(expected, fd + 1)) return;
  }
}
void forget(int fd) {
  for (auto& s : g_inherited) {
    int expected = fd + 1;
    if (s.compare_exchange_strong(expected, 0)) return;
  }
}

/// The calling thread's signal mask with SIGUSR1 blocked, restored on scope exit: a stop request
/// that arrives before the child installed its handler waits for it instead of killing the child.
class BlockStopRequest {
 public:
  BlockStopRequest() {
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGUSR1);
    pthread_sigmask(SIG_BLOCK, &block, &saved_);
  }
  ~BlockStopRequest() { pthread_sigmask(SIG_SETMASK, &saved_, nullptr); }
  BlockStopRequest(const BlockStopRequest&) = delete;
  BlockStopRequest& operator=(const BlockStopRequest&) = delete;
  const sigset_t& saved() const { return saved_; }

 private:
  sigset_t saved_{};
};

std::string oneLine(std::string_view text) {
  std::string s(text);
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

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

/// The start of every child: it dies with its parent, leads its own process group, keeps only
/// `fd` of the descriptors no child may hold, and takes SIGUSR1 as its parent's stop request.
void becomeChild(int fd, pid_t parent, const sigset_t& mask) {
  // Die with the parent, whatever kills it; if it is already gone, do not start.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  ::setpgid(0, 0);
  for (auto& s : g_inherited) {
    const int other = s.exchange(0) - 1;
    if (other >= 0 && other != fd) ::close(other);
  }
  remember(fd);  // this process's own children must not keep it
  struct sigaction action {};
  action.sa_handler = onParentStop;
  sigaction(SIGUSR1, &action, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
  g_parent_stop = 0;
  g_signal_stop = 0;
  pthread_sigmask(SIG_SETMASK, &mask, nullptr);
}

[[noreturn]] void exitChild(int status) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::_exit(status);
}

[[noreturn]] void childMain(const std::function<int(Channel&)>& work, int fd, pid_t parent,
                            const sigset_t& mask) {
  becomeChild(fd, parent, mask);
  int status = 1;
  Channel channel(fd);
  try {
    status = work(channel);
  } catch (const std::exception& e) {
    channel.error(e.what());
  } catch (...) {
    channel.error("unknown exception");
  }
  exitChild(status);
}

struct Running {
  Task task;
  pid_t pid = -1;
  int fd = -1;
  Clock::time_point started, stop_at = Clock::time_point::max(), kill_at = Clock::time_point::max();
  bool asked = false, killed = false, killed_for_limit = false;
  std::string pending;  // an incomplete line
  Outcome outcome;
};

/// One protocol line into `o` and on to `on_message`.
void deliver(Outcome& o, const std::function<void(const Message&)>& on_message,
             std::string_view line) {
  const auto space = line.find(' ');
  const std::string_view name = line.substr(0, space);
  const std::string_view payload = space == std::string_view::npos ? "" : line.substr(space + 1);
  MessageKind kind;
  if (name == "progress") {
    kind = MessageKind::Progress;
  } else if (name == "metrics") {
    kind = MessageKind::Metrics;
    o.metrics = std::string(payload);
  } else if (name == "error") {
    kind = MessageKind::Error;
    o.error = std::string(payload);
  } else if (name == "end") {
    kind = MessageKind::End;
    o.ended = true;
    o.result = std::string(payload);
  } else {
    return;  // not the protocol (stray bytes): ignored
  }
  if (on_message) on_message(Message{kind, std::string(payload)});
}

void deliver(Running& r, std::string_view line) { deliver(r.outcome, r.task.on_message, line); }

/// Reads what is there on `fd` without blocking and hands each complete line to `line`; `pending`
/// keeps an incomplete one. False at end of file or on an error.
template <class OnLine>
bool readLines(int fd, std::string& pending, const OnLine& line) {
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      pending.append(buf, static_cast<std::size_t>(n));
      std::size_t from = 0;
      for (std::size_t nl; (nl = pending.find('\n', from)) != std::string::npos; from = nl + 1)
        line(std::string_view(pending).substr(from, nl - from));
      pending.erase(0, from);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    return false;
  }
}

bool readAvailable(Running& r) {
  return readLines(r.fd, r.pending, [&r](std::string_view l) { deliver(r, l); });
}

/// How a child that ended by itself ended, from its wait status: a signal of its own is a crash;
/// an exit is Completed only with status 0 after an `end` message.
void fromWaitStatus(Outcome& o, int status) {
  if (WIFSIGNALED(status)) {
    o.status = Outcome::Status::Crashed;
    o.signal = WTERMSIG(status);
  } else {
    o.exit_code = WEXITSTATUS(status);
    o.status = o.exit_code == 0 && o.ended ? Outcome::Status::Completed : Outcome::Status::Failed;
  }
}

void killGroup(pid_t pid) {
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
}

/// Forks a child that runs child_main(its end of `fds`, the parent's pid, the signal mask to
/// restore) and never returns; the parent keeps fds[0], made non-blocking and kept from later
/// children. Returns the child's pid; throws (both ends closed) when the fork fails.
template <class ChildMain>
pid_t forkChild(int fds[2], const ChildMain& child_main) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  pid_t pid = -1;
  {
    BlockStopRequest blocked;
    pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      child_main(fds[1], parent, blocked.saved());
    }
  }
  ::close(fds[1]);
  if (pid < 0) {
    const std::string why = std::strerror(errno);
    ::close(fds[0]);
    throw std::runtime_error("fork failed: " + why);
  }
  ::setpgid(pid, pid);  // also here, so a kill of the group cannot race the child's own call
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  remember(fds[0]);
  return pid;
}

}  // namespace

const char* tag(MessageKind kind) {
  switch (kind) {
    case MessageKind::Progress: return "progress";
    case MessageKind::Metrics: return "metrics";
    case MessageKind::Error: return "error";
    case MessageKind::End: return "end";
  }
  return "progress";
}

bool Channel::send(MessageKind kind, std::string_view payload) {
  if (!ok_) return false;
  std::string line = tag(kind);
  line += ' ';
  line += oneLine(payload);
  line += '\n';
  ok_ = writeAll(fd_, line);
  return ok_;
}

void closeInChildren(int fd) { remember(fd); }
void keepInChildren(int fd) { forget(fd); }

bool stopRequested() { return g_signal_stop != 0 || g_parent_stop != 0; }
void requestStop() { g_signal_stop = 1; }
void clearStopRequest() {
  g_signal_stop = 0;
  g_parent_stop = 0;
}

struct StopSignals::Saved {
  struct sigaction interrupt {}, terminate {};
};

StopSignals::StopSignals() : saved_(std::make_unique<Saved>()) {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &saved_->interrupt);
  sigaction(SIGTERM, &action, &saved_->terminate);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &saved_->interrupt, nullptr);
  sigaction(SIGTERM, &saved_->terminate, nullptr);
}

double graceFor(double limit_s) { return std::max(2.0, 0.25 * limit_s); }

std::string Outcome::describe() const {
  switch (status) {
    case Status::Completed:
    case Status::Failed:
      if (!ended && exit_code == 0) return "exit status 0 without a result";
      return "exit status " + std::to_string(exit_code);
    case Status::Crashed: {
      const char* name = strsignal(signal);
      return "signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : "");
    }
    case Status::TimedOut:
      return "still running after its time limit and grace; killed";
    case Status::Stopped:
      return "still running after it was asked to stop; killed";
    case Status::NotStarted:
      return "not started";
  }
  return "unknown";
}

struct ProcessPool::Impl {
  int jobs = 1;
  double stop_grace_s = 2.0;
  std::deque<Task> queue;
  std::vector<Running> running;

  void start(Task task) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
    const pid_t pid = forkChild(fds, [&task](int fd, pid_t parent, const sigset_t& mask) {
      childMain(task.work, fd, parent, mask);
    });
    Running r;
    r.task = std::move(task);
    r.pid = pid;
    r.fd = fds[0];
    r.started = Clock::now();
    if (r.task.time_limit_s > 0) {
      r.stop_at = r.started + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(r.task.time_limit_s));
    }
    running.push_back(std::move(r));
  }

  void askToStop(Running& r, double grace_s, bool for_limit) {
    if (!r.asked) {
      r.asked = true;
      r.outcome.asked_to_stop = true;
      ::kill(r.pid, SIGUSR1);
    }
    const auto at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(std::max(0.0, grace_s)));
    if (at < r.kill_at) {
      r.kill_at = at;
      r.killed_for_limit = for_limit;
    }
  }

  /// Waits for (reaps) a child that has ended or was killed; fills its outcome.
  void finish(Running& r, int status) {
    if (r.fd >= 0) {
      readAvailable(r);
      if (!r.pending.empty()) deliver(r, r.pending);  // a last line without its newline
      r.pending.clear();
      forget(r.fd);
      ::close(r.fd);
      r.fd = -1;
    }
    Outcome& o = r.outcome;
    o.seconds = std::chrono::duration<double>(Clock::now() - r.started).count();
    if (r.killed && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
      o.status = r.killed_for_limit ? Outcome::Status::TimedOut : Outcome::Status::Stopped;
      o.signal = SIGKILL;
    } else {
      fromWaitStatus(o, status);
    }
  }

  /// Kills and reaps everything still running (no callbacks): the path of exceptions.
  void killAll() noexcept {
    for (auto& r : running) {
      killGroup(r.pid);
      int status = 0;
      while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
      }
      if (r.fd >= 0) {
        forget(r.fd);
        ::close(r.fd);
      }
    }
    running.clear();
  }

  /// One round: poll every pipe, read, apply deadlines, reap. Returns the finished ones.
  std::vector<Running> step() {
    std::vector<pollfd> fds;
    for (const auto& r : running)
      if (r.fd >= 0) fds.push_back({r.fd, POLLIN, 0});
    // Children whose pipes have all closed are ending: look again soon rather than in 5 ms.
    ::poll(fds.data(), fds.size(), fds.empty() ? 1 : 5);
    const auto now = Clock::now();
    std::vector<Running> done;
    for (std::size_t i = 0; i < running.size();) {
      Running& r = running[i];
      if (r.fd >= 0 && !readAvailable(r)) {
        forget(r.fd);
        ::close(r.fd);
        r.fd = -1;
      }
      if (now >= r.stop_at && !r.asked) askToStop(r, graceFor(r.task.time_limit_s), true);
      if (now >= r.kill_at && !r.killed) {
        killGroup(r.pid);
        r.killed = true;
      }
      int status = 0;
      const pid_t got = ::waitpid(r.pid, &status, WNOHANG);
      if (got == r.pid) {
        finish(r, status);
        done.push_back(std::move(r));
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      ++i;
    }
    return done;
  }
};

ProcessPool::ProcessPool(int jobs, double stop_grace_s) : impl_(std::make_unique<Impl>()) {
  impl_->jobs = std::max(1, jobs);
  impl_->stop_grace_s = stop_grace_s;
}

ProcessPool::~ProcessPool() { impl_->killAll(); }

void ProcessPool::submit(Task task) { impl_->queue.push_back(std::move(task)); }

std::size_t ProcessPool::pending() const { return impl_->queue.size() + impl_->running.size(); }

bool ProcessPool::run(const std::function<bool()>& stop) {
  Impl& p = *impl_;
  bool stopped = false;
  try {
    while (!p.queue.empty() || !p.running.empty()) {
      if (!stopped && stop && stop()) {
        stopped = true;
        for (auto& r : p.running) p.askToStop(r, p.stop_grace_s, false);
        while (!p.queue.empty()) {
          Task t = std::move(p.queue.front());
          p.queue.pop_front();
          if (t.on_done) t.on_done(Outcome{});
        }
      }
      while (!stopped && !p.queue.empty() && int(p.running.size()) < p.jobs) {
        Task t = std::move(p.queue.front());
        p.queue.pop_front();
        p.start(std::move(t));
      }
      for (Running& r : p.step())
        if (r.task.on_done) r.task.on_done(r.outcome);
    }
  } catch (...) {
    p.killAll();
    throw;
  }
  return !stopped;
}

Outcome runIsolated(const std::function<int(Channel&)>& work, double time_limit_s,
                    const std::function<bool()>& stop, double stop_grace_s,
                    const std::function<void(const Message&)>& on_message) {
  Outcome outcome;
  ProcessPool pool(1, stop_grace_s);
  pool.submit(Task{work, time_limit_s, on_message, [&outcome](const Outcome& o) { outcome = o; }});
  // The one task always starts: a stop that is already due is a request to the running child.
  bool first = true;
  pool.run([&] {
    if (first) {
      first = false;
      return false;
    }
    return stop && stop();
  });
  return outcome;
}

namespace {

/// The line a worker sends when it starts serving a request (not a message of the request).
constexpr const char* kBegin = "begin";

/// The worker's side: one request line at a time, each answered through the channel and closed
/// by its `end`; end of file on the socket (the parent closed it, or is gone) ends the process.
[[noreturn]] void workerMain(const Worker::Serve& serve, int fd, pid_t parent, const sigset_t& mask) {
  becomeChild(fd, parent, mask);
  Channel channel(fd);
  std::string buffer;
  char chunk[4096];
  for (;;) {
    const auto nl = buffer.find('\n');
    if (nl == std::string::npos) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n > 0) {
        buffer.append(chunk, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        exitChild(0);
      }
      continue;
    }
    const std::string request = buffer.substr(0, nl);
    buffer.erase(0, nl + 1);
    // A stop request of the last request that arrived after it ended is not this one's: the
    // parent sends a request only after the last one's `end`, and a signal it sent before is
    // handled before the read that returned this request.
    clearStopRequest();
    // From here on a stop signal is this request's: the parent signals only after this line.
    if (!writeAll(fd, std::string(kBegin) + '\n')) exitChild(1);
    try {
      const std::string result = serve(request, channel);
      if (!channel.end(result)) exitChild(1);
    } catch (const std::exception& e) {
      channel.error(e.what());
      exitChild(1);
    } catch (...) {
      channel.error("unknown exception");
      exitChild(1);
    }
  }
}

bool sendAll(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, 10);
        continue;
      }
      return false;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

struct Worker::Impl {
  Serve serve;
  pid_t pid = -1;
  int fd = -1;
  std::string pending;
  std::size_t started = 0;

  void start() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
      throw std::runtime_error(std::string("socketpair failed: ") + std::strerror(errno));
    pid = forkChild(fds, [this](int child_fd, pid_t parent, const sigset_t& mask) {
      workerMain(serve, child_fd, parent, mask);
    });
    fd = fds[0];
    pending.clear();
    ++started;
  }

  /// True when the worker has ended on its own (it is then reaped).
  bool endedOnItsOwn() {
    if (pid < 0) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) != pid) return false;
    pid = -1;
    closeSocket();
    return true;
  }

  void closeSocket() {
    if (fd < 0) return;
    forget(fd);
    ::close(fd);
    fd = -1;
  }

  /// Ends the worker and reaps it: SIGKILL at once with `kill`, else a second to exit first.
  /// Returns its wait status.
  int reap(bool kill) {
    int status = 0;
    if (pid < 0) return status;
    closeSocket();
    if (!kill) {
      const auto until = Clock::now() + std::chrono::seconds(1);
      while (Clock::now() < until) {
        const pid_t got = ::waitpid(pid, &status, WNOHANG);
        if (got == pid) {
          pid = -1;
          return status;
        }
        if (got < 0 && errno != EINTR) break;
        ::poll(nullptr, 0, 1);
      }
    }
    killGroup(pid);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    pid = -1;
    return status;
  }
};

Worker::Worker(Serve serve) : impl_(std::make_unique<Impl>()) { impl_->serve = std::move(serve); }

Worker::~Worker() { impl_->reap(true); }

long Worker::pid() const { return impl_->pid; }
std::size_t Worker::started() const { return impl_->started; }

Outcome Worker::call(const std::string& request, const std::function<bool()>& stop,
                     double stop_grace_s, const std::function<void(const Message&)>& on_message) {
  Impl& w = *impl_;
  const auto t0 = Clock::now();
  if (w.endedOnItsOwn()) w.start();
  const std::string line = oneLine(request) + '\n';
  if (!sendAll(w.fd, line)) {  // it ended since: a fresh one, once
    w.reap(true);
    w.start();
    if (!sendAll(w.fd, line)) {
      w.reap(true);
      throw std::runtime_error(std::string("cannot send a request to a worker process: ") +
                               std::strerror(errno));
    }
  }
  Outcome o;
  auto kill_at = Clock::time_point::max();
  // The stop signal waits for the worker's `begin` of this request: one that came before it
  // would be cleared with the last request's (workerMain) and the flight would not stop.
  bool begun = false, signalled = false;
  try {
    for (;;) {
      pollfd p{w.fd, POLLIN, 0};
      ::poll(&p, 1, 5);
      const bool open = readLines(w.fd, w.pending, [&](std::string_view l) {
        if (l == kBegin)
          begun = true;
        else
          deliver(o, on_message, l);
      });
      if (o.ended) {
        o.status = Outcome::Status::Completed;
        break;
      }
      if (!open) {  // the worker ended during the request
        if (!w.pending.empty()) deliver(o, on_message, w.pending);
        fromWaitStatus(o, w.reap(false));  // no `end` came: Crashed or Failed
        break;
      }
      const auto now = Clock::now();
      if (!o.asked_to_stop && stop && stop()) {
        o.asked_to_stop = true;
        kill_at = now + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::max(0.0, stop_grace_s)));
      }
      if (o.asked_to_stop && begun && !signalled) {
        signalled = true;
        ::kill(w.pid, SIGUSR1);
      }
      if (now >= kill_at) {
        w.reap(true);
        o.status = Outcome::Status::Stopped;
        o.signal = SIGKILL;
        break;
      }
    }
  } catch (...) {
    w.reap(true);  // a callback threw mid-request: the worker's state is unknown
    throw;
  }
  o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return o;
}

}  // namespace e2coop::exec

#pragma once
// The execution layer: work in child processes, with one line protocol, one deadline rule and one
// stop flag, for every command (`run`, `bench`, `campaign`) and for SwarmPlanner's isolated
// flights. A planner module that crashes, throws or never returns costs its task, not the caller.
//
// - Protocol: a child reports to its parent through a Channel, one line per message,
//   "<tag> <payload>\n" with the tags progress, metrics, error and end. The parent reads every
//   child's pipe while it polls (a child never blocks on a full pipe) and hands each message to
//   the task's on_message as it arrives.
// - Deadline: a task still running `time_limit_s` after it started is asked to stop (its
//   stopRequested() turns true); graceFor(limit) seconds later it is killed (SIGKILL to its
//   process group). A stop of the whole pool (SIGINT/SIGTERM through StopSignals, or the run()
//   predicate) asks every running child to stop and kills it `stop_grace_s` later.
// - Reaping: every child is waited for on every path: normal end, kill, an exception thrown by
//   a callback or by the fork itself, and the pool's destructor (which kills what still runs).
// - Orphans: each child is the leader of its own process group (a terminal's Ctrl-C reaches only
//   the command, which stops its children in order) and dies with its parent
//   (PR_SET_PDEATHSIG = SIGKILL), so `kill -9` of a command leaves no worker behind, at any depth.
//
// POSIX (Linux) only. A child has only the forking thread; with glibc's allocator that is safe
// whatever other threads do (GCC 12's AddressSanitizer runtime is not: see ompl/benchmark.cpp).

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

namespace e2coop::exec {

enum class MessageKind {
  Progress,  ///< "progress ...": something a long task reports on the way (free-form)
  Metrics,   ///< "metrics ...": a flight's metrics (encodeMetrics)
  Error,     ///< "error ...": why the task failed, one line
  End,       ///< "end ...": the task finished its work; the payload is its result, if any
};
const char* tag(MessageKind kind);

struct Message {
  MessageKind kind = MessageKind::Progress;
  std::string payload;
};

/// The child's end of its pipe to the parent.
class Channel {
 public:
  explicit Channel(int fd) : fd_(fd) {}
  /// Sends one message; newlines in the payload become spaces. False once a write failed (the
  /// parent is gone); later sends are then dropped.
  bool send(MessageKind kind, std::string_view payload);
  bool progress(std::string_view payload) { return send(MessageKind::Progress, payload); }
  bool metrics(std::string_view encoded) { return send(MessageKind::Metrics, encoded); }
  bool error(std::string_view message) { return send(MessageKind::Error, message); }
  bool end(std::string_view payload = {}) { return send(MessageKind::End, payload); }
  int fd() const { return fd_; }

 private:
  int fd_;
  bool ok_ = true;
};

/// True once this process was asked to stop: by SIGINT or SIGTERM while a StopSignals is
/// installed, by requestStop(), or, in a child of a ProcessPool, by its parent (its deadline, or
/// the parent's own stop). Long work polls it.
bool stopRequested();
/// Sets / clears the flag by hand (tests, and a command that stops on its own).
void requestStop();
void clearStopRequest();

/// For its lifetime, SIGINT and SIGTERM set the stop flag instead of ending the process; the
/// previous handlers come back with its destruction. Commands install one.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};

/// Every child this process forks from now on (pools, runIsolated, at any depth) closes `fd`
/// first: for descriptors only the parent may hold, such as an output directory's lock (an flock
/// belongs to the open file description, which a forked child shares). Until keepInChildren(fd).
void closeInChildren(int fd);
void keepInChildren(int fd);

/// The grace a task gets between the stop request at its time limit and SIGKILL:
/// max(2 s, limit / 4).
double graceFor(double limit_s);

/// How a task ended.
struct Outcome {
  enum class Status {
    Completed,   ///< exited with status 0 after an `end` message
    Failed,      ///< exited with another status, or without `end`
    Crashed,     ///< died of a signal of its own (a segmentation fault, an abort)
    TimedOut,    ///< still running graceFor(limit) after its time limit: killed
    Stopped,     ///< still running after the pool's stop grace: killed
    NotStarted,  ///< the pool stopped before the task could start
  };
  Status status = Status::NotStarted;
  int exit_code = 0;    ///< Completed, Failed
  int signal = 0;       ///< Crashed (and the SIGKILL of TimedOut/Stopped)
  bool ended = false;   ///< an `end` message arrived
  std::string result;   ///< the last `end` payload
  std::string metrics;  ///< the last `metrics` payload, "" when none
  std::string error;    ///< the last `error` payload, "" when none
  bool asked_to_stop = false;  ///< the child was asked to stop (limit or pool stop) before it ended
  double seconds = 0.0;        ///< wall time from start to reaping

  bool ok() const { return status == Status::Completed; }
  /// One line for a message: "exit status 3", "signal 11 (Segmentation fault)", "still running
  /// 2 s after its time limit of 8 s", ...
  std::string describe() const;
};

struct Task {
  /// Runs in the child; its return value is the child's exit status. An exception it lets out is
  /// sent as an `error` message and the child exits with status 1.
  std::function<int(Channel&)> work;
  double time_limit_s = 0.0;  ///< wall-clock seconds from its start; 0: no limit
  /// In the parent, for each message, as it arrives.
  std::function<void(const Message&)> on_message;
  /// In the parent, once the child was reaped (or when the pool stopped before it started).
  std::function<void(const Outcome&)> on_done;
};

class ProcessPool {
 public:
  /// `jobs` children at a time (at least 1); a pool stop kills children `stop_grace_s` after
  /// asking them to stop.
  explicit ProcessPool(int jobs, double stop_grace_s = 2.0);
  /// Kills (SIGKILL) and reaps every child still running.
  ~ProcessPool();
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  void submit(Task task);
  /// Runs the queued tasks until each has ended. `stop` is polled every few milliseconds (by
  /// default: stopRequested()); once true, no further task starts (those get NotStarted) and the
  /// running ones are stopped. Returns false when it stopped so. Callbacks run in this thread;
  /// an exception from one leaves run() after every child was killed and reaped.
  bool run(const std::function<bool()>& stop = stopRequested);

  std::size_t pending() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A pool of one: `work` in a child process, its messages to `on_message`, its outcome returned.
Outcome runIsolated(const std::function<int(Channel&)>& work, double time_limit_s,
                    const std::function<bool()>& stop, double stop_grace_s,
                    const std::function<void(const Message&)>& on_message = {});

/// A long-lived child process that serves requests one after another: many flights for one fork.
/// It is forked at the first call (and again after it ended: a crash, a kill, an exception) from
/// the calling process as it is then, so `serve` sees that snapshot of the caller's memory, and
/// everything that can differ between requests must travel in the request.
///
/// The guarantees of a task hold per request: a crash or an exit during a request is that
/// request's outcome (Crashed, Failed with the error message), the next call starts a new worker;
/// a stop (the `stop` predicate) is the child's stopRequested() for that request only, and a
/// request still running `stop_grace_s` later is killed with its worker (Stopped). The worker dies
/// with its parent (and with this object) like any child of the pool; as Linux ties that to the
/// thread that forked it, a worker started by a thread that has since ended is gone too, and the
/// next call starts another (correct, only slower: call from a long-lived thread).
class Worker {
 public:
  /// Runs in the child for each request (one line); it answers through the channel (progress,
  /// metrics) and returns the payload of the request's `end`. An exception it lets out is sent
  /// as an `error` message and ends the worker (exit status 1): its state is not trusted after.
  using Serve = std::function<std::string(const std::string& request, Channel& channel)>;
  explicit Worker(Serve serve);
  /// Kills (SIGKILL) and reaps the worker.
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  /// Sends `request` (newlines become spaces) and hands the answer's messages to on_message until
  /// its `end`, the worker's end or its kill; returns how the request ended. Completed carries the
  /// `end` payload as result. Callbacks run in this thread; one that throws kills the worker.
  Outcome call(const std::string& request, const std::function<bool()>& stop, double stop_grace_s,
               const std::function<void(const Message&)>& on_message = {});

  long pid() const;             ///< the worker's process id, -1 when none runs
  std::size_t started() const;  ///< how many worker processes this object has started

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace e2coop::exec

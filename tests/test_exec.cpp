// The execution layer (exec/process_pool.hpp): messages and exit status come back; a crash, an
// exception, a child past its deadline and a stopped pool are told apart; every child is reaped on
// every path and dies with its parent; the flight metrics survive the trip exactly.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "e2coop/exec/process_pool.hpp"
#include "e2coop/metrics.hpp"

namespace e2coop {
namespace {

using exec::Channel;
using exec::Message;
using exec::MessageKind;
using exec::Outcome;
using Status = exec::Outcome::Status;

const auto kNever = [] { return false; };

/// True while `pid` is a live process (a zombie counts as gone).
bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const auto close = line.rfind(')');
  return close == std::string::npos || line.size() < close + 3 || line[close + 2] != 'Z';
}

bool goneWithin(pid_t pid, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (!alive(pid)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return !alive(pid);
}

TEST(Exec, MessagesArriveInOrderAndTheResultComesBack) {
  std::vector<Message> seen;
  const Outcome o = exec::runIsolated(
      [](Channel& c) {
        c.progress("first");
        c.progress(std::string(200000, 'x'));  // more than a pipe holds
        c.metrics("m1\nm2");                    // a newline cannot split a message
        c.end("done");
        return 0;
      },
      0.0, kNever, 1.0, [&](const Message& m) { seen.push_back(m); });
  EXPECT_EQ(o.status, Status::Completed) << o.describe();
  EXPECT_TRUE(o.ok());
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0].kind, MessageKind::Progress);
  EXPECT_EQ(seen[0].payload, "first");
  EXPECT_EQ(seen[1].payload.size(), 200000u);
  EXPECT_EQ(seen[2].kind, MessageKind::Metrics);
  EXPECT_EQ(o.metrics, "m1 m2");
  EXPECT_EQ(o.result, "done");
}

TEST(Exec, ANonZeroStatusOrAMissingEndIsAFailure) {
  const Outcome a = exec::runIsolated([](Channel& c) { c.end(); return 3; }, 0.0, kNever, 1.0);
  EXPECT_EQ(a.status, Status::Failed);
  EXPECT_EQ(a.exit_code, 3);
  EXPECT_EQ(a.describe(), "exit status 3");
  const Outcome b = exec::runIsolated([](Channel&) { return 0; }, 0.0, kNever, 1.0);
  EXPECT_EQ(b.status, Status::Failed);
  EXPECT_FALSE(b.ended);
}

TEST(Exec, ACrashIsASignalNotAnExit) {
  const Outcome o = exec::runIsolated(
      [](Channel& c) {
        c.progress("before");
        std::raise(SIGSEGV);
        return 0;
      },
      0.0, kNever, 1.0);
  // Under AddressSanitizer (abort_on_error) the crash is reported, then the child aborts.
  EXPECT_EQ(o.status, Status::Crashed);
  EXPECT_TRUE(o.signal == SIGSEGV || o.signal == SIGABRT) << o.describe();
  EXPECT_NE(o.describe().find("signal " + std::to_string(o.signal) + " ("), std::string::npos);
}

TEST(Exec, AnExceptionIsAnErrorMessageAndStatusOne) {
  const Outcome o = exec::runIsolated(
      [](Channel&) -> int { throw std::runtime_error("no\nway"); }, 0.0, kNever, 1.0);
  EXPECT_EQ(o.status, Status::Failed);
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.error, "no way");
}

TEST(Exec, AChildPastItsTimeLimitIsAskedToStopAndMayFinish) {
  const Outcome o = exec::runIsolated(
      [](Channel& c) {
        while (!exec::stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        c.end("stopped");
        return 0;
      },
      0.1, kNever, 30.0);
  EXPECT_EQ(o.status, Status::Completed) << o.describe();
  EXPECT_TRUE(o.asked_to_stop);
  EXPECT_EQ(o.result, "stopped");
}

TEST(Exec, AStopRequestBeforeTheChildIsReadyIsNotLost) {
  const Outcome o = exec::runIsolated(
      [](Channel& c) {
        while (!exec::stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        c.end("stopped");
        return 0;
      },
      0.0, [] { return true; }, 30.0);
  EXPECT_TRUE(o.ok()) << o.describe();
  EXPECT_EQ(o.result, "stopped");
}

TEST(Exec, AChildThatIgnoresItsDeadlineIsKilledAfterTheGrace) {
  EXPECT_EQ(exec::graceFor(1.0), 2.0);
  EXPECT_EQ(exec::graceFor(40.0), 10.0);
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome o = exec::runIsolated(
      [](Channel&) {
        for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return 0;
      },
      0.05, kNever, 30.0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o.status, Status::TimedOut) << o.describe();
  EXPECT_GE(took, 2.0);  // the limit, then graceFor(0.05) = 2 s
}

TEST(Exec, AChildThatIgnoresAStopIsKilledAfterTheStopGrace) {
  const Outcome o = exec::runIsolated(
      [](Channel&) {
        for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return 0;
      },
      0.0, [] { return true; }, 0.2);
  EXPECT_EQ(o.status, Status::Stopped) << o.describe();
}

TEST(Exec, APoolRunsEveryTaskAtMostJobsAtATime) {
  exec::ProcessPool pool(2);
  std::atomic<int> now{0}, peak{0};
  std::vector<int> results(7, -1);
  for (int i = 0; i < 7; ++i) {
    exec::Task t;
    t.work = [i](Channel& c) {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      c.end(std::to_string(i * i));
      return 0;
    };
    t.on_message = [&](const Message& m) {
      if (m.kind == MessageKind::End) {
        ++now;
        peak = std::max(peak.load(), now.load());
      }
    };
    t.on_done = [&, i](const Outcome& o) {
      --now;
      results[i] = o.ok() ? std::stoi(o.result) : -2;
    };
    pool.submit(std::move(t));
  }
  EXPECT_TRUE(pool.run(kNever));
  for (int i = 0; i < 7; ++i) EXPECT_EQ(results[i], i * i);
  EXPECT_LE(peak.load(), 2);
  EXPECT_EQ(pool.pending(), 0u);
}

TEST(Exec, AStoppedPoolStartsNothingMoreAndStopsWhatRuns) {
  exec::ProcessPool pool(1, 5.0);
  std::vector<Status> statuses;
  bool stop = false;
  for (int i = 0; i < 3; ++i) {
    exec::Task t;
    t.work = [](Channel& c) {
      c.progress("running");
      while (!exec::stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return 4;  // stopped before its end
    };
    t.on_message = [&](const Message&) { stop = true; };
    t.on_done = [&](const Outcome& o) { statuses.push_back(o.status); };
    pool.submit(std::move(t));
  }
  EXPECT_FALSE(pool.run([&] { return stop; }));
  ASSERT_EQ(statuses.size(), 3u);
  EXPECT_EQ(statuses[0], Status::NotStarted);  // the queued ones are dropped first
  EXPECT_EQ(statuses[1], Status::NotStarted);
  EXPECT_EQ(statuses[2], Status::Failed);  // the running one saw the request and returned 4
}

TEST(Exec, AThrowingCallbackLeavesNoChildBehind) {
  pid_t child = 0;
  {
    exec::ProcessPool pool(1);
    exec::Task t;
    t.work = [](Channel& c) {
      c.progress(std::to_string(::getpid()));
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      return 0;
    };
    t.on_message = [&](const Message& m) {
      child = std::stoi(m.payload);
      throw std::runtime_error("callback failed");
    };
    pool.submit(std::move(t));
    EXPECT_THROW(pool.run(kNever), std::runtime_error);
  }
  ASSERT_GT(child, 0);
  EXPECT_FALSE(alive(child));
}

TEST(Exec, ChildrenDieWithTheirParentAtAnyDepth) {
  // A middle process runs a pool whose child sleeps for ever; the middle is killed with SIGKILL
  // (no chance to clean up): its child must go too.
  pid_t middle = 0, grandchild = 0;
  const Outcome o = exec::runIsolated(
      [](Channel& c) {
        exec::ProcessPool inner(1);
        exec::Task t;
        t.work = [](Channel& cc) {
          cc.progress(std::to_string(::getpid()));
          for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
          return 0;
        };
        t.on_message = [&c](const Message& m) {
          c.progress(std::to_string(::getpid()) + " " + m.payload);
        };
        inner.submit(std::move(t));
        inner.run(kNever);
        return 0;
      },
      0.0, kNever, 1.0,
      [&](const Message& m) {
        const auto space = m.payload.find(' ');
        middle = std::stoi(m.payload.substr(0, space));
        grandchild = std::stoi(m.payload.substr(space + 1));
        ::kill(middle, SIGKILL);
      });
  EXPECT_EQ(o.status, Status::Crashed);
  EXPECT_EQ(o.signal, SIGKILL);
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(goneWithin(grandchild, std::chrono::seconds(5)));
}

// --- exec::Worker: many requests, one process -------------------------------------------------

/// A worker that answers "echo X" with X, "pid" with its process id, "crash" with a segmentation
/// fault, "throw" with an exception, "wait" by running until asked to stop, "stuck" by never
/// stopping and "flag" with whether a stop is requested as it starts.
exec::Worker testWorker() {
  return exec::Worker([](const std::string& request, Channel& c) -> std::string {
    if (request.rfind("echo ", 0) == 0) {
      c.progress("before " + request.substr(5));
      return request.substr(5);
    }
    if (request == "pid") return std::to_string(::getpid());
    if (request == "crash") std::raise(SIGSEGV);
    if (request == "throw") throw std::runtime_error("no such flight");
    if (request == "wait") {
      while (!exec::stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return "stopped";
    }
    if (request == "stuck")
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (request == "flag") return exec::stopRequested() ? "1" : "0";
    return "unknown";
  });
}

TEST(Worker, ServesManyRequestsInOneProcess) {
  exec::Worker worker = testWorker();
  std::vector<std::string> progress;
  for (const char* word : {"one", "two", "three"}) {
    const Outcome o = worker.call(std::string("echo ") + word, kNever, 1.0,
                                  [&](const Message& m) {
                                    if (m.kind == MessageKind::Progress) progress.push_back(m.payload);
                                  });
    ASSERT_EQ(o.status, Status::Completed) << o.describe();
    EXPECT_EQ(o.result, word);
  }
  EXPECT_EQ(progress, (std::vector<std::string>{"before one", "before two", "before three"}));
  const Outcome a = worker.call("pid", kNever, 1.0), b = worker.call("pid", kNever, 1.0);
  EXPECT_EQ(a.result, b.result);
  EXPECT_EQ(a.result, std::to_string(worker.pid()));
  EXPECT_EQ(worker.started(), 1u);
}

TEST(Worker, ACrashIsThatRequestsOutcomeAndTheNextCallStartsAnother) {
  exec::Worker worker = testWorker();
  ASSERT_TRUE(worker.call("echo x", kNever, 1.0).ok());
  const pid_t first = pid_t(worker.pid());
  const Outcome crashed = worker.call("crash", kNever, 1.0);
  // Under AddressSanitizer (abort_on_error) the crash is reported, then the worker aborts.
  EXPECT_EQ(crashed.status, Status::Crashed);
  EXPECT_TRUE(crashed.signal == SIGSEGV || crashed.signal == SIGABRT) << crashed.describe();
  EXPECT_FALSE(alive(first));  // reaped, not a zombie
  const Outcome next = worker.call("echo y", kNever, 1.0);
  ASSERT_EQ(next.status, Status::Completed) << next.describe();
  EXPECT_EQ(next.result, "y");
  EXPECT_EQ(worker.started(), 2u);
}

TEST(Worker, AnExceptionIsAnErrorAndEndsTheWorker) {
  exec::Worker worker = testWorker();
  const Outcome o = worker.call("throw", kNever, 1.0);
  EXPECT_EQ(o.status, Status::Failed);
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.error, "no such flight");
  EXPECT_TRUE(worker.call("echo z", kNever, 1.0).ok());
  EXPECT_EQ(worker.started(), 2u);
}

TEST(Worker, AStopIsForOneRequestOnly) {
  exec::Worker worker = testWorker();
  int polls = 0;
  const Outcome stopped = worker.call("wait", [&] { return ++polls > 3; }, 5.0);
  ASSERT_EQ(stopped.status, Status::Completed) << stopped.describe();
  EXPECT_TRUE(stopped.asked_to_stop);
  EXPECT_EQ(stopped.result, "stopped");
  // A stop sent as a request ends (here: at once, "flag" returns before it can arrive) is not the
  // next request's.
  EXPECT_EQ(worker.call("flag", [] { return true; }, 5.0).status, Status::Completed);
  const Outcome next = worker.call("flag", kNever, 1.0);
  EXPECT_EQ(next.result, "0");
  EXPECT_EQ(worker.started(), 1u);
}

TEST(Worker, ARequestThatIgnoresItsStopIsKilledAfterTheGraceWithItsWorker) {
  exec::Worker worker = testWorker();
  ASSERT_TRUE(worker.call("echo x", kNever, 1.0).ok());
  const pid_t first = pid_t(worker.pid());
  const auto t0 = std::chrono::steady_clock::now();
  const Outcome o = worker.call("stuck", [] { return true; }, 0.2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(o.status, Status::Stopped);
  EXPECT_TRUE(o.asked_to_stop);
  EXPECT_GE(s, 0.2);
  EXPECT_FALSE(alive(first));
  EXPECT_TRUE(worker.call("echo y", kNever, 1.0).ok());
  EXPECT_EQ(worker.started(), 2u);
}

// A stop that is due before the worker has read the request is this request's stop: the parent
// signals only after the worker's `begin`. (Signalled earlier, the worker cleared it with the last
// request's and flew on until the grace killed it: a loaded machine that let the worker read late
// turned a stopped flight into a killed one.) Here the worker is held (SIGSTOP) across the call's
// first looks at the condition, which is true from the start.
TEST(Worker, AStopDueBeforeTheWorkerReadsTheRequestStillStopsIt) {
  exec::Worker worker = testWorker();
  ASSERT_TRUE(worker.call("echo x", kNever, 1.0).ok());
  const pid_t pid = pid_t(worker.pid());
  ASSERT_EQ(::kill(pid, SIGSTOP), 0);
  std::thread resume([pid] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ::kill(pid, SIGCONT);
  });
  const Outcome o = worker.call("wait", [] { return true; }, 30.0);
  resume.join();
  EXPECT_EQ(o.status, Status::Completed) << o.describe();
  EXPECT_EQ(o.result, "stopped");
  EXPECT_TRUE(o.asked_to_stop);
  EXPECT_EQ(worker.pid(), pid);  // the same worker, not killed
}

TEST(Worker, AWorkerKilledWhileIdleIsReplacedAtTheNextCall) {
  exec::Worker worker = testWorker();
  ASSERT_TRUE(worker.call("echo x", kNever, 1.0).ok());
  const pid_t first = pid_t(worker.pid());
  ::kill(first, SIGKILL);
  ASSERT_TRUE(goneWithin(first, std::chrono::seconds(5)));  // dead (a zombie until reaped)
  const Outcome o = worker.call("echo y", kNever, 1.0);
  ASSERT_EQ(o.status, Status::Completed) << o.describe();
  EXPECT_EQ(o.result, "y");
  EXPECT_EQ(worker.started(), 2u);
  EXPECT_FALSE(alive(first));
}

TEST(Worker, TheWorkerEndsWithItsObject) {
  pid_t child = 0;
  {
    exec::Worker worker = testWorker();
    ASSERT_TRUE(worker.call("echo x", kNever, 1.0).ok());
    child = pid_t(worker.pid());
    EXPECT_TRUE(alive(child));
  }
  EXPECT_FALSE(alive(child));
}

FlightMetrics sampleMetrics() {
  FlightMetrics m;
  m.scenario = "two words % and\nnewline";
  m.planner = "E2Coop";
  m.planner_type = "e2coop/E2Coop";
  m.seed = 18446744073709551ull;
  m.reached_goal = true;
  m.collisions = 2;
  m.obstacle_violations = 5;
  m.uav_violations = 1;
  m.min_obstacle_distance = 16.012345678901234;
  m.min_uav_distance = kInfinity;
  m.min_static_distance = 0.1 + 0.2;
  m.turning_energy = 1234.5678901234567;
  m.flight_energy = 9.87654321e5;
  m.total_turning = 3.0;
  m.path_length = 1e-300;
  m.flight_time = 42.4;
  m.steps = 212;
  m.rejected_arcs = 3;
  m.plan_time_mean_us = 70.1;
  m.plan_time_p99_us = 120.9;
  m.wall_time_s = 0.25;
  UavMetrics u;
  u.id = 4;
  u.min_obstacle_distance = 7.25;
  u.turning_energy = std::nextafter(1.0, 2.0);
  u.avoiding_steps = 17;
  m.uavs = {u, UavMetrics{}};
  SafetyEpisode e;
  e.uav = 1;
  e.other = 2;
  e.start = 3.2;
  e.steps = 4;
  e.min_distance = 0.45;
  m.episodes = {e};
  return m;
}

TEST(Exec, FlightMetricsSurviveTheTripExactly) {
  FlightMetrics m = sampleMetrics();
  for (int i = 0; i < 2000; ++i) m.episodes.push_back(m.episodes[0]);  // a line far over 64 KiB
  const Outcome o = exec::runIsolated(
      [&m](Channel& c) {
        c.metrics(encodeMetrics(m));
        c.end();
        return 0;
      },
      0.0, kNever, 1.0);
  ASSERT_TRUE(o.ok()) << o.describe();
  EXPECT_GT(o.metrics.size(), 65536u);
  EXPECT_EQ(toJson(decodeMetrics(o.metrics)), toJson(m));
}

TEST(MetricsWire, RoundTripsExactly) {
  const FlightMetrics m = sampleMetrics();
  const std::string line = encodeMetrics(m);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const FlightMetrics back = decodeMetrics(line);
  EXPECT_EQ(toJson(back), toJson(m));
  EXPECT_EQ(back.scenario, m.scenario);
  EXPECT_EQ(back.uavs[0].turning_energy, m.uavs[0].turning_energy);
  EXPECT_TRUE(std::isinf(back.min_uav_distance));
  EXPECT_EQ(back.episodes[0].kind, m.episodes[0].kind);
}

TEST(MetricsWire, RejectsTextItDidNotWrite) {
  const std::string line = encodeMetrics(sampleMetrics());
  EXPECT_THROW(decodeMetrics(""), std::invalid_argument);
  EXPECT_THROW(decodeMetrics(line + " extra"), std::invalid_argument);
  EXPECT_THROW(decodeMetrics(line.substr(0, line.size() / 2)), std::invalid_argument);
  EXPECT_THROW(decodeMetrics("sA sB sC x"), std::invalid_argument);
}

}  // namespace
}  // namespace e2coop

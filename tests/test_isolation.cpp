// Work in a child process (isolation.hpp): output and exit status come back; a crash, an exception
// and a child that will not stop are told apart; the flight metrics survive the trip exactly.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <stdexcept>
#include <thread>

#include "e2coop/isolation.hpp"
#include "e2coop/metrics.hpp"

namespace e2coop {
namespace {

const auto kNever = [] { return false; };

TEST(RunInChild, ReturnsWhatTheChildWroteAndItsExitStatus) {
  std::string streamed;
  const ChildOutcome o = runInChild(
      [](int fd) {
        writeAll(fd, "first\n");
        writeAll(fd, std::string(200000, 'x'));  // more than a pipe holds
        return 3;
      },
      kNever, 1.0, [&](std::string_view chunk) { streamed.append(chunk); });
  EXPECT_EQ(o.kind, ChildOutcome::Kind::Exited);
  EXPECT_EQ(o.code, 3);
  EXPECT_FALSE(o.ok());
  EXPECT_EQ(o.output.size(), 6u + 200000u);
  EXPECT_EQ(o.output.substr(0, 6), "first\n");
  EXPECT_EQ(streamed, o.output);
  EXPECT_EQ(o.describe(), "exit status 3");
}

TEST(RunInChild, ACrashIsASignalNotAnExit) {
  const ChildOutcome o = runInChild(
      [](int fd) {
        writeAll(fd, "before\n");
        std::raise(SIGSEGV);
        return 0;
      },
      kNever, 1.0);
  // Under AddressSanitizer (abort_on_error) the crash is reported, then the child aborts.
  EXPECT_EQ(o.kind, ChildOutcome::Kind::Signalled);
  EXPECT_TRUE(o.code == SIGSEGV || o.code == SIGABRT) << o.describe();
  EXPECT_NE(o.describe().find("signal " + std::to_string(o.code) + " ("), std::string::npos)
      << o.describe();
  EXPECT_EQ(o.output, "before\n");
}

TEST(RunInChild, AnExceptionIsExitStatusOne) {
  const ChildOutcome o = runInChild([](int) -> int { throw std::runtime_error("no"); }, kNever, 1.0);
  EXPECT_EQ(o.kind, ChildOutcome::Kind::Exited);
  EXPECT_EQ(o.code, 1);
}

TEST(RunInChild, AChildAskedToStopStopsAndReportsIt) {
  const auto t0 = std::chrono::steady_clock::now();
  const ChildOutcome o = runInChild(
      [](int fd) {
        while (!childStopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        writeAll(fd, "stopped");
        return 0;
      },
      [t0] { return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(100); }, 30.0);
  EXPECT_TRUE(o.ok()) << o.describe();
  EXPECT_EQ(o.output, "stopped");
}

TEST(RunInChild, AStopRequestBeforeTheChildIsReadyIsNotLost) {
  const ChildOutcome o = runInChild(
      [](int fd) {
        while (!childStopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        writeAll(fd, "stopped");
        return 0;
      },
      [] { return true; }, 30.0);
  EXPECT_TRUE(o.ok()) << o.describe();
  EXPECT_EQ(o.output, "stopped");
}

TEST(RunInChild, AChildThatIgnoresTheStopIsKilledAfterTheGrace) {
  const ChildOutcome o = runInChild(
      [](int) {
        for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return 0;
      },
      [] { return true; }, 0.2);
  EXPECT_EQ(o.kind, ChildOutcome::Kind::Killed);
  EXPECT_FALSE(o.ok());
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
  m.episodes = {SafetyEpisode{"uav", 1, 2, 3.2, 4, 0.45}};
  return m;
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
  EXPECT_EQ(back.episodes[0].kind, "uav");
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

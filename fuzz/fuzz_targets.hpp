#pragma once
// The loaders' robustness contract, shared by the libFuzzer targets (fuzz/fuzz_*.cpp) and the
// regression test that replays fuzz/regressions/<target>/ in the normal build
// (tests/test_fuzz_regressions.cpp): any input either yields a valid object or throws
// e2coop::InputError whose what() is one line. Any other exception is a violation, reported by
// checkContract(); a crash, a sanitizer report, a hang or an unbounded allocation is one too,
// caught by libFuzzer itself (-timeout, -rss_limit_mb, -malloc_limit_mb).
//
// Input formats (the same for the fuzzer and the regression files):
//   scenario:        scenario YAML, optionally followed by a line "#set"; each non-empty line after
//                    it is one `--set` override KEY=VALUE (at most kMaxOverrides are used). "#set"
//                    is a YAML comment, so a real scenario file with overrides appended stays valid.
//   planner_config:  a planner-configuration file as it is.
//   bench_spec:      a benchmark file as it is; its matrix is expanded and each of the first points'
//                    overrides (with the file's `set:`) is applied to a built-in scenario, as
//                    `e2coop bench` does.
//   set:             `--set` arguments, one per line (at most kMaxSetArguments), as `e2coop run`
//                    takes them: split (splitSetArguments), the scenario's applied to a built-in
//                    scenario with every section, the planner's to a real E2Coop planner
//                    (instantiate, as `run` builds it).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "e2coop/bench.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/planners/e2coop_planner.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/scenario.hpp"

namespace e2coop::fuzz {

constexpr std::size_t kMaxOverrides = 8;
constexpr std::size_t kMaxSetArguments = 16;
constexpr std::size_t kMaxBenchPointsReplayed = 4;
constexpr const char* kFile = "fuzz.yaml";

/// Runs `load`; returns "" when it returned or threw a one-line InputError, otherwise what broke
/// the contract.
template <typename Load>
std::string checkContract(Load&& load) {
  try {
    std::forward<Load>(load)();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find_first_of("\n\r") != std::string::npos) {
      return "InputError whose message is not one line: " + what;
    }
    if (what.empty()) return "InputError with an empty message";
  } catch (const std::exception& e) {
    return std::string("exception other than InputError (") + typeid(e).name() + "): " + e.what();
  } catch (...) {
    return "exception of a type not derived from std::exception";
  }
  return "";
}

/// Splits the scenario input into its YAML part and its override lines.
inline std::pair<std::string, std::vector<std::string>> splitScenarioInput(std::string_view data) {
  static constexpr std::string_view kMarker = "#set";
  std::size_t marker = std::string_view::npos;
  for (std::size_t pos = 0; pos <= data.size();) {
    const std::size_t eol = std::min(data.find('\n', pos), data.size());
    if (data.substr(pos, eol - pos) == kMarker) {
      marker = pos;
      break;
    }
    pos = eol + 1;
  }
  if (marker == std::string_view::npos) return {std::string(data), {}};
  std::vector<std::string> overrides;
  std::size_t pos = marker + kMarker.size() + 1;
  while (pos < data.size() && overrides.size() < kMaxOverrides) {
    const std::size_t eol = std::min(data.find('\n', pos), data.size());
    if (eol > pos) overrides.emplace_back(data.substr(pos, eol - pos));
    pos = eol + 1;
  }
  return {std::string(data.substr(0, marker)), std::move(overrides)};
}

inline void loadScenarioInput(std::string_view data) {
  const auto [yaml, overrides] = splitScenarioInput(data);
  const Scenario sc = parseScenario(yaml, kFile, overrides);
  // What the simulator asks of a valid scenario first; it must be cheap and must not throw.
  (void)sc.initialPositions();
  for (const ObstacleSpec& o : sc.obstacles) (void)o.velocity();
}

inline void loadPlannerConfigInput(std::string_view data) {
  const PlannerConfig config = parsePlannerConfig(std::string(data), kFile);
  for (const PlannerConfigEntry& entry : config.planners) (void)config.find(entry.name);
  (void)config.find("no such planner");  // throws InputError naming the configured ones
}

/// The scenario the benchmark points are applied to (a valid one, so that a point's overrides,
/// not the scenario, decide the outcome).
constexpr const char* kBenchScenario =
    "swarm: {count: 3, radius: 10, destination: [300, 0]}\n"
    "obstacles:\n"
    "  - {position: [150, 0], speed: 5, heading_deg: 180}\n"
    "  - {intercept_distance: 100, velocity: [0, -5]}\n"
    "static_obstacles:\n"
    "  - {type: box, center: [80, 40], size: [10, 10, 30]}\n";

inline void loadBenchSpecInput(std::string_view data) {
  const BenchSpec spec = parseBenchSpec(std::string(data), kFile, "/fuzz/base");
  const std::vector<BenchPoint> points = expandMatrix(spec);
  for (const BenchPoint& p : points) {
    (void)p.label();
    (void)p.scenarioOverrides();
    (void)p.plannerOverrides();
  }
  (void)shard(points, 1, 2);
  for (std::size_t i = 0; i < points.size() && i < kMaxBenchPointsReplayed; ++i) {
    std::vector<std::string> overrides = spec.set;
    for (std::string& o : points[i].scenarioOverrides()) overrides.push_back(std::move(o));
    try {
      (void)parseScenario(kBenchScenario, "bench_scenario.yaml", overrides);
    } catch (const InputError& e) {
      // A bad override is the user's input error: it must be a one-line one too (checked by the
      // caller), but it must not hide the other points.
      const std::string what = e.what();
      if (what.find_first_of("\n\r") != std::string::npos) throw;
    }
  }
}

/// The scenario `--set` arguments are applied to: every section present, so that an assignment
/// meets a real value at most of the paths a user can name.
constexpr const char* kSetScenario =
    "name: set_target\n"
    "time_step: 0.1\n"
    "max_time: 60\n"
    "swarm: {count: 3, formation: circle, radius: 10, center: [0, 0], heading_deg: 0, speed: 8,\n"
    "        destination: [300, 0], uav_radius: 0.3, vehicle: quad_consumer}\n"
    "obstacles:\n"
    "  - {position: [150, 0], speed: 5, heading_deg: 180, radius: 1}\n"
    "  - {intercept_distance: 100, velocity: [0, -5]}\n"
    "static_obstacles:\n"
    "  - {type: box, center: [80, 40], size: [10, 10, 30], yaw_deg: 30}\n"
    "  - {type: cylinder, center: [120, -30], radius: 5, height: 50}\n"
    "sensing: {detection_range: 60, avoid_distance: 40}\n"
    "safety: {d_obs: 10, d_v2v: 1}\n"
    "guidance: {lookahead: 15, goal_tolerance: 4, max_turn_rate_deg: 45}\n";

/// The registry and configuration of the planner `--set planner.*` arguments go to.
struct SetPlanner {
  PlannerRegistry registry;
  PlannerConfig config;
  SetPlanner() {
    registry.add<E2CoopPlanner>("e2coop/E2Coop", "E2Coop", "fuzz");
    config = parsePlannerConfig("planner_configs: {E2Coop: {type: e2coop/E2Coop}}\n", "fuzz");
  }
};

inline void loadSetInput(std::string_view data) {
  std::vector<std::string> arguments;
  for (std::size_t pos = 0; pos < data.size() && arguments.size() < kMaxSetArguments;) {
    const std::size_t eol = std::min(data.find('\n', pos), data.size());
    if (eol > pos) arguments.emplace_back(data.substr(pos, eol - pos));
    pos = eol + 1;
  }
  const SetArguments split = splitSetArguments("run", arguments);
  const Scenario sc = parseScenario(kSetScenario, kFile, split.scenario);
  (void)sc.initialPositions();
  for (const ObstacleSpec& o : sc.obstacles) (void)o.velocity();
  static const SetPlanner planner;
  (void)instantiate(planner.config, "E2Coop", planner.registry, split.planner);
}

}  // namespace e2coop::fuzz

#include "e2coop/ompl/benchmark.hpp"

#include <ompl/tools/benchmark/Benchmark.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/ompl/swarm_space.hpp"
#include "e2coop/scenario.hpp"

#ifndef E2COOP_OMPL_VERSION
#define E2COOP_OMPL_VERSION "unknown"
#endif

namespace e2coop::omplx {
namespace ob = ompl::base;

namespace {

#if defined(__SANITIZE_ADDRESS__)
// GCC 12's AddressSanitizer runtime does not keep its allocator consistent across a fork while
// another thread allocates, and OMPL's Benchmark runs its termination-condition and progress
// threads during solve(): flights forked there can deadlock in the child. Sanitizer builds fly
// in process (the containment tests are skipped there; the release suite runs them).
constexpr bool kIsolateFlights = false;
#else
constexpr bool kIsolateFlights = true;
#endif

/// OMPL's property type for a sweep value as written: INTEGER, REAL or STRING.
std::string typeOf(const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used != value.size()) return "STRING";
    return value.find_first_of(".eE") == std::string::npos && std::floor(v) == v ? "INTEGER"
                                                                                  : "REAL";
  } catch (const std::exception&) {
    return "STRING";
  }
}

/// A sweep key as an experiment parameter name: ompl_benchmark_statistics makes it an SQL column,
/// so "obstacles[0].speed" becomes "obstacles_0_speed".
std::string parameterName(const std::string& key) {
  std::string out;
  for (char c : key) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) != 0;
    if (keep || (!out.empty() && out.back() != '_')) out += keep ? c : '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

std::string experimentName(const BenchSpec& spec, const BenchPoint& point) {
  std::string name = spec.name;
  for (const auto& [k, v] : point.values) name += " " + k + "=" + v;
  return name;
}

/// A number as the text OMPL's setParam takes exactly: an integral value without exponent or
/// decimal point (OMPL reads integer parameters with std::stoi, which takes "1e+09" for 1), any
/// other with 17 significant digits.
std::string paramText(double v) {
  char buf[48];
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.17g", v);
  }
  return buf;
}

}  // namespace

const char* omplVersion() { return E2COOP_OMPL_VERSION; }

std::string benchmarkPoint(const BenchSpec& spec, const BenchPoint& point,
                           const PlannerConfig& config, const PlannerRegistry& registry) {
  // `set:` entries apply to every point: planner.KEY to the planners, the rest to the scenario.
  const std::vector<std::pair<std::string, double>> planner_values = pointPlannerValues(spec, point);
  const Scenario scenario = loadScenario(spec.scenario, pointScenarioOverrides(spec, point));
  auto setup = makeSwarmSetup(scenario);

  ompl::tools::Benchmark benchmark(*setup, experimentName(spec, point));
  for (const auto& [key, value] : point.values) benchmark.addExperimentParameter(parameterName(key), typeOf(value), value);
  for (const auto& name : spec.planners) {
    ob::PlannerPtr planner = instantiateOmpl(config, name, registry, setup->getSpaceInformation());
    // Only planners that declare a parameter take it (a comparison sets E2Coop's alone); the
    // values were checked against them before anything flew (checkPlannerValues, bench_runner).
    for (const auto& [key, value] : planner_values) {
      const std::string text = paramText(value);
      if (planner->params().hasParam(key) && !planner->params().setParam(key, text))
        throw InputError(spec.file, "planner." + key,
                         "a value planner '" + name + "' accepts, got " + text);
    }
    // Each flight in its own process: a module that crashes or never returns costs one failed run
    // (Crash, Timeout), not the sweep.
    if (auto* swarm = dynamic_cast<SwarmPlanner*>(planner.get()))
      swarm->setIsolated(kIsolateFlights, exec::graceFor(spec.time_limit));
    benchmark.addPlanner(planner);
  }
  // Run r of every planner flies with seed spec.seed + r: reruns and shards give the same rows.
  benchmark.setPreRunEvent([&benchmark, &spec](const ob::PlannerPtr& planner) {
    const auto run = benchmark.getStatus().activeRun;
    planner->params().setParam("seed", std::to_string(spec.seed + run));
  });

  ompl::tools::Benchmark::Request request;
  request.maxTime = spec.time_limit;
  request.maxMem = 8192.0;
  request.runCount = static_cast<unsigned int>(spec.runs);
  request.displayProgress = false;
  request.saveConsoleOutput = false;
  request.simplify = false;  // the flight is the result; OMPL's simplifier would rewrite it
  benchmark.benchmark(request);

  std::ostringstream log;
  benchmark.saveResultsToStream(log);
  std::string text = log.str();
  // Debian's OMPL reports an empty version; the logs carry the one the build found.
  const std::string empty = "OMPL version \n";
  if (const auto at = text.find(empty); at != std::string::npos)
    text.replace(at, empty.size(), std::string("OMPL version ") + omplVersion() + "\n");
  return text;
}

}  // namespace e2coop::omplx

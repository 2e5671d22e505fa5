#pragma once
// The adapter between OMPL's Benchmark and a matrix point: one ompl::tools::Benchmark per point,
// the configured planners added by name, the sweep's values recorded as experiment parameters and
// every flight metric as a typed per-run property (planner data of SwarmPlanner).

#include <string>

#include "e2coop/bench.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/registry.hpp"

namespace e2coop::omplx {

/// Version of OMPL the logs report (Debian's OMPL_VERSION macro is empty; the build sets it).
const char* omplVersion();

/// Runs `point` of `spec` through ompl::tools::Benchmark and returns its log, in the format
/// ompl_benchmark_statistics reads. Run r of every planner uses seed spec.seed + r.
/// Throws InputError for bad scenario overrides or planner configuration.
std::string benchmarkPoint(const BenchSpec& spec, const BenchPoint& point,
                           const PlannerConfig& config, const PlannerRegistry& registry);

}  // namespace e2coop::omplx

#pragma once
// The benchmark file (INTERFACES.md, "Benchmark file") and its experiment matrix: the cartesian
// product of the sweep's values, each point a list of scenario overrides.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace e2coop {

struct BenchSweep {
  std::string key;                  ///< a scenario path ("obstacles[0].speed") or "planner.KEY"
  std::vector<std::string> values;  ///< as written in the file (YAML scalars)
};

struct BenchSpec {
  std::string file;
  std::string name;
  std::string scenario;  ///< resolved against the benchmark file's directory
  std::string config;    ///< resolved likewise; empty means the default configuration
  std::vector<std::string> planners;
  int runs = 10;
  std::uint64_t seed = 1;
  double time_limit = 60.0;  ///< s of wall time per run before OMPL records a timeout
  std::vector<std::string> set;  ///< overrides applied to every point (KEY=VALUE)
  /// How many of `set`'s entries are the file's `set:`; the ones after them came from the
  /// command's --set (for messages that name where a value came from).
  std::size_t set_from_file = 0;
  std::vector<BenchSweep> sweep;
};

/// One experiment: its index in the matrix and the sweep's values there.
struct BenchPoint {
  std::size_t index = 0;
  std::vector<std::pair<std::string, std::string>> values;  ///< (key, value) in sweep order
  /// "KEY=VALUE" overrides for the scenario (planner.* keys excluded).
  std::vector<std::string> scenarioOverrides() const;
  /// planner.* keys, without the prefix.
  std::vector<std::pair<std::string, double>> plannerOverrides() const;
  /// A name for files: "0007".
  std::string label() const;
};

/// What a point flies with: the scenario overrides (the spec's `set:` entries that are not
/// planner.*, then the point's) and the planner values (the spec's planner.* `set:` entries, then
/// the point's), in that order.
std::vector<std::string> pointScenarioOverrides(const BenchSpec& spec, const BenchPoint& point);
std::vector<std::pair<std::string, double>> pointPlannerValues(const BenchSpec& spec,
                                                               const BenchPoint& point);

/// Throws InputError naming the file and key.
BenchSpec loadBenchSpec(const std::string& path);
BenchSpec parseBenchSpec(const std::string& yaml, const std::string& file,
                         const std::string& base_dir = ".");

/// The matrix in a fixed order (the last sweep key varies fastest).
std::vector<BenchPoint> expandMatrix(const BenchSpec& spec);

/// The points of shard k (1-based) of n: every n-th point starting at k - 1.
std::vector<BenchPoint> shard(const std::vector<BenchPoint>& points, int k, int n);

}  // namespace e2coop

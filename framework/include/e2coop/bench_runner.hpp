#pragma once
// Running a benchmark file's experiment matrix (`e2coop bench`): one OMPL benchmark log per matrix
// point, each point in its own worker process of an exec::ProcessPool, resumable, with results.db
// from ompl_benchmark_statistics and summary.csv. The command parses and prints; this does the
// work and is what the tests drive, with fixture planners in a local registry.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "e2coop/bench.hpp"
#include "e2coop/ompl/benchmark_log.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/registry.hpp"

namespace e2coop {

struct BenchRunOptions {
  std::string out;  ///< the output directory (logs/, results.db, summary.csv)
  int jobs = 1;     ///< worker processes
  int shard_k = 1, shard_n = 1;  ///< run every n-th point, starting at k - 1 (1-based)
  /// false (`--no-merge`): write the shard's logs only, no results.db or summary.csv, under a
  /// shared lock of the directory (DirectoryLock with part "shard-K-of-N"), so that the shards of
  /// one sweep can run at once into one directory; mergeBench then builds the results.
  bool merge = true;
  /// Called once the bench's input is checked (the planners, their planner.* values, every
  /// point's scenario) and before the output directory is touched.
  std::function<void()> on_start;
  /// Called once before the workers start (points already done when resuming, points in this
  /// shard), then after each finished point.
  std::function<void(std::size_t, std::size_t)> on_progress;
  /// One-line notes while running (a point that failed: the sweep goes on).
  std::function<void(const std::string&)> on_note;
  /// Polled while the workers run; true stops the sweep (finished logs are kept). Default: the
  /// process's stop flag (exec::stopRequested()).
  std::function<bool()> stop;
  /// The ompl_benchmark_statistics program; empty: found on the usual paths.
  std::string statistics_tool;
};

struct BenchPointResult {
  BenchPoint point;
  omplx::LoggedExperiment experiment;
};

struct BenchRunResult {
  std::size_t matrix_points = 0;  ///< in the whole matrix
  std::size_t points = 0;         ///< in this shard
  std::size_t resumed = 0;        ///< found finished when the run started
  std::vector<BenchPointResult> results;  ///< every finished point of this shard, in matrix order
  int failures = 0;   ///< points whose worker failed (crashed, threw, timed out)
  int bad_input = 0;  ///< of those, bad input (a scenario override or configuration)
  bool interrupted = false;
  std::string logs, database, summary;  ///< paths; database and summary empty when no point finished
  double wall_s = 0.0;
};

/// The log file of a point inside `logs`.
std::string benchLogPath(const std::string& logs, const BenchSpec& spec, const BenchPoint& point);
/// Where a shard (`merge` false) records why a point failed (a crash, a throw, a timeout): one
/// line, removed once the point succeeds; the merge reports it as a failed point.
std::string benchFailurePath(const std::string& logs, const BenchSpec& spec,
                             const BenchPoint& point);

/// The framework's version, part of every experiment's identity (results of another build are
/// not resumed). The command's `--version` prints the same.
const char* frameworkVersion();

/// What an output directory of a bench or a campaign holds the results of: a hash of everything
/// that decides them, and the same in readable lines. Its file (logs/experiment.txt,
/// campaign.txt) holds text(); a resume compares the hashes.
struct ExperimentIdentity {
  std::string hash;         ///< "fnv1a64:" and 16 hexadecimal digits
  std::string description;  ///< one line per part
  std::string text() const { return "identity " + hash + "\n" + description; }
};

/// The readable line of planner configuration `name`: its type and module, and every parameter
/// the type declares with its declared default, range and the value the configuration gives it
/// (so a changed default changes the identity too).
std::string plannerIdentity(const PlannerConfig& config, const std::string& name,
                            const PlannerRegistry& registry);

/// Everything that decides the logs of a benchmark as run (after --runs and --set), for the
/// resume check: the spec (name, runs, seed, time_limit, set, sweep), the scenario file's bytes,
/// the planners' configurations with their types' declared parameters, and frameworkVersion().
ExperimentIdentity benchIdentity(const BenchSpec& spec, const PlannerConfig& config,
                                 const PlannerRegistry& registry);

/// Makes `stamp` (logs/experiment.txt, campaign.txt) hold `identity`: writes it when missing,
/// throws InputError(COMMAND, "--out OUT", ...) naming the directory when it holds another.
void claimExperiment(const std::string& stamp, const std::string& out, const std::string& command,
                     const ExperimentIdentity& identity);

/// The wall-clock limit of one matrix point's worker: every run of every planner at its
/// time limit and grace, plus set-up.
double benchPointTimeLimit(const BenchSpec& spec);

/// Runs (or resumes) the sweep. Checks everything it can before anything flies: the planners
/// (InputError), every point's scenario (InputError), and the output directory (InputError when
/// it cannot be created, is locked by another bench or campaign (DirectoryLock, held for the
/// whole run) or holds another experiment). Without an interruption it then writes results.db and
/// summary.csv.
BenchRunResult runBench(const BenchSpec& spec, const PlannerConfig& config,
                        const PlannerRegistry& registry, const BenchRunOptions& options);

/// The input checks runBench makes before anything flies: the planners and their planner.*
/// values (for `points`), and every point's scenario. Throws InputError naming the file and key.
void checkBench(const BenchSpec& spec, const std::vector<BenchPoint>& points,
                const PlannerConfig& config, const PlannerRegistry& registry);

/// Makes `out` a directory of this bench (OUT/logs, OUT/logs/experiment.txt): InputError when it
/// cannot be created or holds another experiment.
void claimBenchDirectory(const BenchSpec& spec, const PlannerConfig& config,
                         const PlannerRegistry& registry, const std::string& out);

/// results.db (one ompl_benchmark_statistics call over every log of the whole matrix, into a
/// fresh database renamed into place) and summary.csv in options.out, from the logs the shards
/// wrote there; nothing flies. Takes the directory's exclusive lock and removes what interrupted
/// writers left. A point with a shard's failure record (benchFailurePath) instead of a log is a
/// failure (options.on_note says why). Throws InputError (naming --out) when the directory holds
/// no shards of this bench, or a matrix point has neither a log nor a failure record.
BenchRunResult mergeBench(const BenchSpec& spec, const PlannerConfig& config,
                          const PlannerRegistry& registry, const BenchRunOptions& options);

/// summary.csv: per (point, planner), mean/std/min/max of OMPL's time and every flight metric.
std::string benchSummaryCsv(const BenchSpec& spec, const std::vector<BenchPointResult>& results);

/// The table `e2coop bench` prints: turning and avoidance energy, closest approaches and collisions
/// per point and planner, and E2Coop's saving against each other planner in both energies (1 -
/// E_E2Coop / E_other; the avoidance saving is left out where the other's avoidance energy is not
/// positive).
std::string benchTable(const BenchSpec& spec, const std::vector<BenchPointResult>& results);

}  // namespace e2coop

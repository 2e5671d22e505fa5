#pragma once
// Running the randomized safety campaign (`e2coop campaign`, docs/safety.md): every chosen planner
// on every seeded case, one worker process per flight in an exec::ProcessPool (a crash or a hang
// is a recorded failure of that case, not of the campaign). With an output directory every
// finished case is appended to DIR/journal.txt as it arrives, so an interrupted campaign keeps its
// finished cases and the same command resumes; cases.csv and report.md are written at the end.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "e2coop/campaign.hpp"
#include "e2coop/metrics.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/registry.hpp"

namespace e2coop {

struct CampaignRunOptions {
  std::size_t count = 1000;
  std::uint64_t seed = 1;  ///< the cases are seeds seed .. seed + count - 1
  std::vector<std::string> planners;  ///< configured planner names; empty: every configured one
  bool degraded = false;
  bool three_d = false;  ///< the cases in 3-D (randomScenarioYaml)
  int jobs = 1;
  std::string out;  ///< "" : nothing written, no resume
  /// Fly every n-th case only, starting at case k - 1 (1-based), as `bench --shard` does with
  /// matrix points. A shard journals into DIR/journal.shard-K-of-N.txt; every run reads every
  /// journal*.txt in DIR, so a shard's cases count for any later run of the same campaign there.
  int shard_k = 1, shard_n = 1;
  /// false (`--no-merge`): journal the shard's cases only, no cases.csv or report.md, under a
  /// shared lock of the directory, so that the shards of one campaign fly at once into it.
  bool merge = true;
  /// true (`--merge`): fly nothing; cases.csv and report.md of the whole campaign from the
  /// journals in DIR (InputError naming --out when a flight is missing).
  bool merge_only = false;
  double case_time_limit_s = 300.0;  ///< a flight still running then is stopped (exec's deadline rule)
  /// Called once before the flights start (cases done when resuming, cases in all), then after each.
  std::function<void(std::size_t, std::size_t)> on_progress;
  /// Polled while flying; true stops the campaign. Default: exec::stopRequested().
  std::function<bool()> stop;
};

/// Makes `out` a directory of this campaign (OUT/campaign.txt): InputError when it cannot be
/// created or holds another campaign. `planners` as run (empty: every configured one).
void claimCampaignDirectory(const CampaignRunOptions& options, const PlannerConfig& config,
                            const PlannerRegistry& registry);

/// One flight of a case.
struct CaseRecord {
  std::uint64_t seed = 0;
  std::string planner;
  bool avoidable = true;
  bool completed = false;  ///< false: the worker crashed, hung or threw
  std::string error;       ///< why not completed
  bool non_finite = false;  ///< NaN/inf in a metric, a trajectory or an obstacle sample
  FlightMetrics metrics;    ///< when completed

  CaseOutcome outcome() const;
  /// Collision episodes by what was hit.
  int hits(EpisodeKind kind) const;
  /// Collided, NaN/inf, or not completed.
  bool failed() const;
};

struct CampaignResult {
  std::vector<std::string> planners;
  std::map<std::string, std::vector<CaseRecord>> cases;  ///< per planner, in seed order
  std::size_t flights = 0, resumed = 0;
  bool interrupted = false;
  bool merged = false;  ///< built by `--merge` from the shards' journals
  double wall_s = 0.0;
};

/// Flies (or resumes) the campaign, or the options' shard of it, or (merge_only) merges the
/// shards' journals. Checks the planners and the output directory (InputError when it holds
/// another campaign) before anything flies.
CampaignResult runCampaign(const CampaignRunOptions& options, const PlannerConfig& config,
                           const PlannerRegistry& registry);

/// One case flown in this process: the flight of `planner` on case `seed`.
Flight flyCase(const Scenario& scenario, const PlannerConfig& config, const std::string& planner,
               std::uint64_t seed, const PlannerRegistry& registry);

/// The report (Markdown): a table per planner and the replay command of every failing case.
std::string campaignReport(const CampaignRunOptions& options, const CampaignResult& result);
/// cases.csv: one row per flight.
std::string campaignCasesCsv(const CampaignResult& result);
/// The command that replays a case.
std::string replayCommand(const CaseRecord& record, bool degraded, bool three_d = false);

}  // namespace e2coop

// `e2coop campaign`: the randomized safety campaign (docs/safety.md); the work is
// runCampaign (campaign_runner.hpp). Also replays one case and writes a case's scenario file.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>
#include <tuple>

#include "cli.hpp"
#include "e2coop/campaign.hpp"
#include "e2coop/campaign_runner.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "output.hpp"
#include "progress.hpp"

namespace e2coop::cli {
namespace fs = std::filesystem;

namespace {

// The most cases one campaign may run (about a month of flights on one core); a larger --count is
// a typo, not a plan.
constexpr std::size_t kMaxCount = 10000000;

struct CampaignOptions {
  std::size_t count = 1000;
  std::uint64_t seed = 1;
  std::vector<std::string> planners;  ///< empty: every configured planner
  std::string config, out, planner;
  bool degraded = false, strict = false, three_d = false;
  int jobs = 0;
  int shard_k = 1, shard_n = 1;  ///< --shard K/N
  bool no_merge = false, merge = false;  ///< --no-merge (a Slurm task), --merge
  bool replay = false, write = false;
  std::uint64_t replay_seed = 0;
  std::string write_file;
};

[[noreturn]] void badOption(const std::string& option, const std::string& expected) {
  throw InputError("campaign", option, "expected " + expected);
}

std::uint64_t unsignedValue(const std::string& option, const std::string& v) {
  return nonNegativeInteger("campaign", option, v);
}

CampaignOptions parseCampaign(const std::vector<std::string>& args) {
  CampaignOptions o;
  auto value = [&](std::size_t& i) -> const std::string& { return optionValue("campaign", args, i); };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--count") {
      o.count = unsignedValue("--count", value(i));
      if (o.count == 0) badOption("--count", "a positive integer, got 0");
      if (o.count > kMaxCount) {
        badOption("--count", "at most " + std::to_string(kMaxCount) + " cases, got " +
                                 std::to_string(o.count));
      }
    } else if (a == "--seed") {
      o.seed = unsignedValue("--seed", value(i));
    } else if (a == "--planners") {
      std::stringstream list(value(i));
      for (std::string name; std::getline(list, name, ',');)
        if (!name.empty()) o.planners.push_back(name);
      if (o.planners.empty()) badOption("--planners", "a comma-separated list of planner names");
    } else if (a == "--config") {
      o.config = value(i);
    } else if (a == "--degraded") {
      o.degraded = true;
    } else if (a == "--three-d") {
      o.three_d = true;
    } else if (a == "--strict") {
      o.strict = true;
    } else if (a == "--jobs") {
      const std::uint64_t j = unsignedValue("--jobs", value(i));
      if (j == 0 || j > 1024) badOption("--jobs", "a number of workers in [1, 1024]");
      o.jobs = static_cast<int>(j);
    } else if (a == "--replay") {
      o.replay = true;
      o.replay_seed = unsignedValue("--replay", value(i));
    } else if (a == "--planner") {
      o.planner = value(i);
    } else if (a == "--out") {
      o.out = value(i);
    } else if (a == "--shard") {
      std::tie(o.shard_k, o.shard_n) = parseShard("campaign", value(i));
    } else if (a == "--no-merge") {
      o.no_merge = true;
    } else if (a == "--merge") {
      o.merge = true;
    } else if (a == "--write-scenario") {
      o.write = true;
      if (i + 2 >= args.size() || args[i + 2].rfind("--", 0) == 0)
        badOption(a, "SEED FILE after it (the case's seed and the file to write)");
      o.replay_seed = unsignedValue("--write-scenario", value(i));
      o.write_file = value(i);
    } else {
      badOption(a, "one of --count --seed --planners --config --degraded --three-d --strict --jobs "
                   "--replay --planner --out --write-scenario --shard --no-merge --merge --slurm "
                   "--tasks --slurm-opt --slurm-setup --slurm-script-only");
    }
  }
  // Case k flies seed + k: the last seed must not wrap around to 0.
  if (o.count - 1 > std::numeric_limits<std::uint64_t>::max() - o.seed) {
    badOption("--seed", "a seed whose " + std::to_string(o.count) +
                            " cases (seeds SEED to SEED + count - 1) stay below 2^64, got " +
                            std::to_string(o.seed));
  }
  if (o.replay && o.write) badOption("--replay", "either --replay or --write-scenario, not both");
  if (o.three_d && o.degraded)
    badOption("--three-d", "no --degraded with it (3-D sensing is perfect for now)");
  if (o.replay && o.planner.empty()) badOption("--planner", "a planner name with --replay");
  if (!o.replay && !o.planner.empty()) badOption("--planner", "--replay SEED with it");
  if ((o.replay || o.write) && (o.shard_n > 1 || o.merge || o.no_merge))
    badOption("--shard", "no --shard, --merge or --no-merge with --replay or --write-scenario");
  if (o.merge && o.no_merge) badOption("--merge", "either --merge or --no-merge, not both");
  if (o.merge && o.shard_n > 1) badOption("--merge", "no --shard with it (it merges every shard)");
  if ((o.merge || o.no_merge) && o.out.empty())
    badOption(o.merge ? "--merge" : "--no-merge", "--out DIR with it (where the shards journal)");
  if (o.config.empty()) o.config = defaultPlannerConfig();
  if (o.jobs == 0) o.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  return o;
}

PlannerConfig loadConfigAndPlugins(const std::string& path) {
  PlannerConfig config = loadPlannerConfig(path);
  loadPlugins(config);
  return config;
}

int replay(const CampaignOptions& o) {
  const std::string yaml = randomScenarioYaml(o.replay_seed, o.degraded, o.three_d);
  const Scenario scenario = randomScenario(o.replay_seed, o.degraded, o.three_d);
  const PlannerConfig config = loadConfigAndPlugins(o.config);
  const Flight flight = flyCase(scenario, config, o.planner, o.replay_seed, PlannerRegistry::global());
  const Avoidability a = assessAvoidability(scenario);
  const CaseOutcome c = judgeFlight(flight);
  if (!o.out.empty()) {
    fs::create_directories(o.out);
    writeFileAtomically((fs::path(o.out) / "scenario.yaml").string(), yaml);
    writeFlight(o.out, flight, {}, scenario.threeD());
  }
  std::cout << summary(flight, scenario);
  std::cout << "  campaign: seed " << o.replay_seed << (o.degraded ? " degraded" : "")
            << (o.three_d ? " 3-D" : "") << ", "
            << (a.avoidable ? "avoidable" : "not avoidable (" + a.reason + ")") << "; "
            << (c.collided ? "COLLISION" : "no collision")
            << (c.obstacle_violation ? ", D_obs violated" : "")
            << (c.uav_violation ? ", D_v2v violated" : "")
            << (c.reached_goal ? ", goal reached" : ", goal not reached")
            << (c.non_finite ? ", NaN/inf in the outputs" : "") << "\n";
  if (!o.out.empty()) {
    std::cout << "  outputs:  " << o.out
              << "/{scenario.yaml,metrics.json,trajectory.csv,obstacles.csv}\n  fly again:  e2coop "
                 "run "
              << o.out << "/scenario.yaml --planner " << o.planner << " --seed " << o.replay_seed
              << "\n";
  }
  return 0;
}

}  // namespace

int campaign(const std::vector<std::string>& all_args) {
  const SlurmOptions slurm = takeSlurmOptions("campaign", all_args);
  const CampaignOptions o = parseCampaign(slurm.rest);
  if (slurm.slurm && (o.replay || o.write))
    badOption("--slurm", "a campaign to run (not --replay or --write-scenario)");
  if (slurm.slurm && o.out.empty())
    badOption("--slurm", "--out DIR with it: the directory, on a filesystem every node sees, the "
                         "tasks journal into");
  if (o.write) {
    const fs::path parent = fs::path(o.write_file).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    writeFileAtomically(o.write_file, randomScenarioYaml(o.replay_seed, o.degraded, o.three_d));
    return 0;
  }
  if (o.replay) return replay(o);

  const PlannerConfig config = loadConfigAndPlugins(o.config);
  CampaignRunOptions run;
  run.count = o.count;
  run.seed = o.seed;
  run.planners = o.planners;
  run.degraded = o.degraded;
  run.three_d = o.three_d;
  run.jobs = o.jobs;
  run.out = o.out;
  run.shard_k = o.shard_k;
  run.shard_n = o.shard_n;
  run.merge = !o.no_merge;
  run.merge_only = o.merge;
  if (slurm.slurm) {  // checked and the directory claimed here, then handed on
    for (const auto& entry : config.planners)
      if (run.planners.empty() ||
          std::find(run.planners.begin(), run.planners.end(), entry.name) != run.planners.end())
        instantiate(config, entry.name, PlannerRegistry::global());
    for (const auto& name : run.planners) config.find(name);  // an unknown name: bad input
    claimCampaignDirectory(run, config, PlannerRegistry::global());
    return submitToSlurm("campaign", "", slurm, o.out, o.count, (o.count + 99) / 100);
  }
  std::unique_ptr<Progress> progress;
  run.on_progress = [&](std::size_t done, std::size_t total) {
    if (!progress) {
      const std::size_t cases = total / std::max<std::size_t>(1, run.planners.empty()
                                                                     ? config.planners.size()
                                                                     : run.planners.size());
      std::cerr << "e2coop campaign: " << cases << " cases"
                << (o.shard_n > 1 ? " (shard " + std::to_string(o.shard_k) + "/" +
                                        std::to_string(o.shard_n) + " of " +
                                        std::to_string(o.count) + ")"
                                  : "")
                << " x " << total / std::max<std::size_t>(1, cases)
                << " planners" << (o.degraded ? " (degraded)" : "") << (o.three_d ? " (3-D)" : "") << ", " << o.jobs << " jobs"
                << (done > 0 ? ", resuming: " + std::to_string(done) + " flights done" : "") << "\n";
      progress = std::make_unique<Progress>(total, done, "flights");
    } else {
      progress->advance();
    }
  };
  const exec::StopSignals stop_signals;  // Ctrl-C and SIGTERM: keep finished cases, stop the rest
  const CampaignResult result = runCampaign(run, config, PlannerRegistry::global());
  if (progress) progress->finish();
  if (result.interrupted) {
    std::size_t done = 0;
    for (const auto& [name, cases] : result.cases)
      for (const auto& c : cases) done += c.completed || !c.error.empty();
    std::cerr << "e2coop campaign: interrupted with " << done << " of " << result.flights
              << " flights done"
              << (o.out.empty() ? " (no --out: nothing kept)\n"
                                : "; run the same command again to resume\n");
    return 130;
  }
  if (o.no_merge) {
    std::cout << "e2coop campaign: shard " << o.shard_k << "/" << o.shard_n << ": "
              << result.flights << " flights journaled in " << o.out
              << "; merge every shard's journal with the same command and --merge instead of "
                 "--shard and --no-merge\n";
    return 0;
  }
  std::cout << campaignReport(run, result) << std::flush;
  if (!o.out.empty())
    std::cout << "\nper-case results in " << o.out << "/cases.csv, this report in " << o.out
              << "/report.md\n";
  if (o.strict) {
    for (const auto& [name, cases] : result.cases)
      for (const auto& r : cases)
        if (r.avoidable && r.failed()) return 1;
  }
  return 0;
}

}  // namespace e2coop::cli

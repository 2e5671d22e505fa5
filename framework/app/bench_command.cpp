// `e2coop bench`: an experiment matrix through OMPL's benchmark tooling, one log per matrix point,
// in parallel worker processes, resumable, with results.db from ompl_benchmark_statistics and
// summary.csv.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>

#include "cli.hpp"
#include "e2coop/bench.hpp"
#include "e2coop/bench_runner.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/files.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/metrics.hpp"
#include "e2coop/simulator.hpp"
#include "e2coop/scenario.hpp"
#include "progress.hpp"
#include "viewer.hpp"

namespace e2coop::cli {
namespace fs = std::filesystem;

namespace {

/// A file name from a planner's name: letters, digits, '-', '_' and '.' kept, others '_'.
std::string fileSafe(const std::string& name) {
  std::string out;
  for (const unsigned char c : name)
    out += (std::isalnum(c) || c == '-' || c == '_' || c == '.') ? char(c) : '_';
  return out;
}

/// Run 0 of every finished point, for every planner, flown again in a child process (as the bench
/// flew it: the point's scenario, the planner's configuration with the point's and `set:`'s
/// planner values it declares, seed spec.seed) with the viewer's recorder: D/flights/POINT_PLANNER/
/// {viewer.json, metrics.json, flight.html}. Returns "POINT_PLANNER" of those written; a flight
/// that fails (a planner that throws, crashes or hangs) has none. One already written (the
/// directory is of the same experiment: a resumed run, or a shard flew it) is kept.
std::vector<std::string> representativeFlights(const BenchSpec& spec, const PlannerConfig& config,
                                               const std::vector<BenchPointResult>& results,
                                               const std::string& out) {
  std::vector<std::string> written;
  for (const BenchPointResult& result : results) {
    const BenchPoint& point = result.point;
    const std::vector<std::string> overrides = pointScenarioOverrides(spec, point);
    const std::vector<std::pair<std::string, double>> values = pointPlannerValues(spec, point);
    for (const std::string& name : spec.planners) {
      const std::string key = point.label() + "_" + fileSafe(name);
      const std::string dir = (fs::path(out) / "flights" / key).string();
      if (fs::exists(fs::path(dir) / "flight.html")) {  // flown before (resumed, or by a shard)
        written.push_back(key);
        continue;
      }
      const exec::Outcome outcome = exec::runIsolated(
          [&](exec::Channel& channel) {
            const Scenario scenario = loadScenario(spec.scenario, overrides);
            std::unique_ptr<LocalPlanner> planner = instantiate(config, name, PlannerRegistry::global());
            for (const auto& [k, v] : values)
              for (const ParamSpec& p : planner->paramSpecs())
                if (p.name == k) planner->setParam(k, v);
            Simulator simulator(scenario, *planner, spec.seed);
            DiscardSamples discard;
            simulator.streamSamplesTo(&discard);
            ViewerRecorder viewer(scenario, name, config.find(name).type, *planner);
            viewer.record(simulator);
            while (simulator.step()) {
              if (exec::stopRequested()) return 1;
              viewer.record(simulator);
            }
            const Flight flight = simulator.finish(name, config.find(name).type);
            const std::string viewer_json = viewer.json(), metrics = toJson(flight.metrics) + "\n";
            std::error_code ec;
            fs::create_directories(dir, ec);
            writeFilesTogether({{dir + "/viewer.json", viewer_json},
                                {dir + "/metrics.json", metrics},
                                {dir + "/flight.html", flightHtmlFrom(viewer_json, metrics)}});
            channel.end();
            return 0;
          },
          spec.time_limit, exec::stopRequested, exec::graceFor(spec.time_limit));
      if (outcome.ok())
        written.push_back(key);
      else
        std::cerr << "e2coop bench: no view of point " << point.label() << " for " << name << " ("
                  << outcome.describe() << ")\n";
    }
  }
  return written;
}

struct BenchOptions {
  std::string file, out;
  int jobs = 0;
  int shard_k = 1, shard_n = 1;
  int runs = 0;  ///< 0: the file's
  std::optional<std::uint64_t> seed;  ///< the first run's seed; empty: the file's
  bool plot = false;
  bool no_merge = false;  ///< --no-merge: the shard's logs only (a Slurm task)
  bool merge = false;     ///< --merge: the results from the logs in --out; nothing flies
  std::vector<std::string> set;  ///< --set KEY=VALUE, added to the file's `set:`
};

[[noreturn]] void badOption(const std::string& option, const std::string& expected) {
  throw InputError("bench", option, "expected " + expected);
}

int positive(const std::string& option, const std::string& v) {
  try {
    std::size_t used = 0;
    const int n = std::stoi(v, &used);
    if (used == v.size() && n >= 1) return n;
  } catch (const std::exception&) {
  }
  badOption(option, "a positive integer, got '" + v + "'");
}

BenchOptions parseBench(const std::vector<std::string>& args) {
  BenchOptions o;
  auto value = [&](std::size_t& i) -> const std::string& { return optionValue("bench", args, i); };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out") {
      o.out = value(i);
    } else if (a == "--jobs") {
      o.jobs = positive("--jobs", value(i));
    } else if (a == "--runs") {
      o.runs = positive("--runs", value(i));
    } else if (a == "--plot") {
      o.plot = true;
    } else if (a == "--merge") {
      o.merge = true;
    } else if (a == "--no-merge") {
      o.no_merge = true;
    } else if (a == "--set") {
      o.set.push_back(value(i));
      (void)splitSetArguments("bench", {o.set.back()});  // KEY=VALUE, planner.* a number
    } else if (a == "--seed") {
      o.seed = nonNegativeInteger("bench", "--seed", value(i));
    } else if (a == "--shard") {
      std::tie(o.shard_k, o.shard_n) = parseShard("bench", value(i));
    } else if (!a.empty() && a[0] == '-') {
      badOption(a, "one of --out --jobs --shard --runs --seed --plot --set --no-merge --merge "
                   "--slurm --tasks --slurm-opt --slurm-setup --slurm-script-only");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      badOption(a, "a single benchmark file (already have '" + o.file + "')");
    }
  }
  if (o.file.empty()) badOption("BENCH", "a benchmark file");
  if (o.merge && o.no_merge) badOption("--merge", "either --merge or --no-merge, not both");
  if (o.merge && o.shard_n > 1) badOption("--merge", "no --shard with it (it merges every shard)");
  if (o.jobs == 0) o.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  return o;
}

std::string plotScript() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& p : {exe.parent_path().parent_path() / "share" / "e2coop" / "plot_bench.py",
                            fs::path(E2COOP_SOURCE_DIR) / "benchmarks" / "plot_bench.py"})
    if (fs::exists(p)) return p.string();
  return "";
}

/// The results of a finished (or merged) sweep: the views, report.html, the table, the plots.
int finishBench(const BenchOptions& o, const BenchSpec& spec, const PlannerConfig& config,
                const BenchRunResult& r) {
  // The report next to the summary, from it (viewer.hpp), with a view of run 0 of every point.
  const std::vector<std::string> flights = representativeFlights(spec, config, r.results, o.out);
  const std::string report = (fs::path(o.out) / "report.html").string();
  {
    std::ifstream in(r.summary, std::ios::binary);
    std::ostringstream csv;
    csv << in.rdbuf();
    writeFileAtomically(report, benchReportHtml("E2Coop bench: " + spec.name, csv.str(), flights));
  }
  std::cout << benchTable(spec, r.results);
  std::string took = "merged from the shards' logs";
  if (!o.merge) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "in %.1f s", r.wall_s);
    took = buf;
  }
  std::printf("\n%zu matrix points %s; logs in %s, %s, %s, %s\n", r.results.size(), took.c_str(),
              r.logs.c_str(), r.database.c_str(), r.summary.c_str(), report.c_str());
  if (r.failures > 0)
    std::cerr << "e2coop: bench: " << r.failures << " of " << r.points
              << " matrix points failed (see the notes above) and are not in the results; the "
                 "same command runs them again\n";
  if (o.plot) {
    const std::string script = plotScript();
    if (script.empty()) throw std::runtime_error("plot_bench.py not found");
    const std::string command = "/usr/bin/python3 " + shellQuote(script) + " " + shellQuote(o.out);
    // The table above is still in this process's buffers when stdout is a file or a pipe: written
    // out first, so the plotter's lines come after it and not inside it.
    std::fflush(stdout);
    std::cout.flush();
    if (std::system(command.c_str()) != 0) throw std::runtime_error("plotting failed: " + command);
  }
  if (r.bad_input > 0) return 2;
  return r.failures > 0 ? 1 : 0;
}

}  // namespace

int bench(const std::vector<std::string>& all_args) {
  const SlurmOptions slurm = takeSlurmOptions("bench", all_args);
  BenchOptions o = parseBench(slurm.rest);
  BenchSpec spec = loadBenchSpec(o.file);
  if (o.runs > 0) spec.runs = o.runs;
  if (o.seed) spec.seed = *o.seed;
  for (const auto& kv : o.set) spec.set.push_back(kv);
  if (o.out.empty()) o.out = "results/" + spec.name;
  const PlannerConfig config =
      loadPlannerConfig(spec.config.empty() ? defaultPlannerConfig() : spec.config);
  PluginLoader::process().loadAll(config.plugins, PlannerRegistry::global());

  const std::size_t matrix = expandMatrix(spec).size();
  const std::size_t points = shard(expandMatrix(spec), o.shard_k, o.shard_n).size();
  if (slurm.slurm) {  // checked here, as the tasks will be, and the directory claimed, then handed on
    checkBench(spec, expandMatrix(spec), config, PlannerRegistry::global());
    claimBenchDirectory(spec, config, PlannerRegistry::global(), o.out);
    return submitToSlurm("bench", spec.name, slurm, o.out, matrix, matrix);
  }

  const exec::StopSignals stop_signals;  // Ctrl-C and SIGTERM: keep finished logs, stop the rest
  std::unique_ptr<Progress> progress;
  BenchRunOptions run;
  run.out = o.out;
  run.jobs = o.jobs;
  run.shard_k = o.shard_k;
  run.shard_n = o.shard_n;
  run.merge = !o.no_merge;
  run.on_progress = [&](std::size_t done, std::size_t total) {
    if (!progress) {
      progress = std::make_unique<Progress>(total, done, "points");  // the first call: resumed
    } else {
      progress->advance();
    }
  };
  run.on_start = [&] {  // the input is good: say what will run
    std::cerr << "e2coop bench " << spec.name << ": " << points << " matrix points"
              << (o.shard_n > 1 ? " (shard " + std::to_string(o.shard_k) + "/" +
                                      std::to_string(o.shard_n) + " of " + std::to_string(matrix) + ")"
                                : "")
              << " x " << spec.planners.size() << " planners x " << spec.runs << " runs, " << o.jobs
              << " jobs\n";
  };
  run.on_note = [](const std::string& note) { std::cerr << "\ne2coop bench: " << note << "\n"; };
  if (o.merge) {
    const BenchRunResult r = mergeBench(spec, config, PlannerRegistry::global(), run);
    if (r.results.empty()) {
      std::cerr << "e2coop: bench: every one of the " << r.points
                << " matrix points failed in its shard (see the notes above); no results.db or "
                   "summary.csv was written\n";
      return 1;
    }
    return finishBench(o, spec, config, r);
  }
  const BenchRunResult r = runBench(spec, config, PlannerRegistry::global(), run);
  if (progress) progress->finish();
  if (r.resumed > 0) std::cerr << "e2coop bench: resumed, " << r.resumed << " points were done\n";
  if (r.interrupted) {
    std::size_t done = 0;
    for (const auto& p : shard(expandMatrix(spec), o.shard_k, o.shard_n))
      done += fs::exists(benchLogPath(r.logs, spec, p)) ? 1 : 0;
    std::cerr << "e2coop bench: interrupted with " << done << " of " << r.points
              << " matrix points done; run the same command again to resume\n";
    return 130;
  }
  if (r.results.empty() && !o.no_merge) {  // every point failed (each has its note above)
    std::cerr << "e2coop: bench: none of the " << r.points
              << " matrix points finished (see the notes above); no results.db or summary.csv "
                 "was written\n";
    return r.bad_input > 0 ? 2 : 1;
  }
  if (o.no_merge) {  // a shard's logs (and views): the merge writes the results
    representativeFlights(spec, config, r.results, o.out);
    std::cout << benchTable(spec, r.results);
    std::printf("\nshard %d/%d: %zu of %zu matrix points in %.1f s; logs in %s; merge every "
                "shard's logs with: e2coop bench %s --out %s --merge\n",
                o.shard_k, o.shard_n, r.results.size(), r.points, r.wall_s, r.logs.c_str(),
                shellQuote(o.file).c_str(), shellQuote(o.out).c_str());
    // A failed point is recorded for the merge, which reports it and exits 1 as a run without
    // shards does: the shard's work is done, so it succeeds (and a Slurm merge then runs).
    if (r.failures > 0)
      std::cerr << "e2coop: bench: " << r.failures << " of " << r.points
                << " matrix points failed (see the notes above; recorded as logs/*.failed for the "
                   "merge); the same command runs them again\n";
    return r.bad_input > 0 ? 2 : 0;
  }
  return finishBench(o, spec, config, r);
}

}  // namespace e2coop::cli

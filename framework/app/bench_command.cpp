// `e2coop bench`: an experiment matrix through OMPL's benchmark tooling, one log per matrix point,
// in parallel worker processes, resumable, with results.db from ompl_benchmark_statistics and
// summary.csv.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "bench_log.hpp"
#include "cli.hpp"
#include "e2coop/bench.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/metrics.hpp"
#include "e2coop/ompl/benchmark.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/scenario.hpp"
#include "output.hpp"
#include "progress.hpp"

namespace e2coop::cli {
namespace fs = std::filesystem;

namespace {

volatile sig_atomic_t g_interrupted = 0;
void onInterrupt(int) { g_interrupted = 1; }

struct BenchOptions {
  std::string file, out;
  int jobs = 0;
  int shard_k = 1, shard_n = 1;
  int runs = 0;  ///< 0: the file's
  bool plot = false;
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
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) badOption(args[i], "a value after it");
    return args[++i];
  };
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
    } else if (a == "--set") {
      const std::string& kv = value(i);
      if (kv.find('=') == std::string::npos || kv.find('=') == 0)
        badOption("--set", "KEY=VALUE, got '" + kv + "'");
      o.set.push_back(kv);
    } else if (a == "--shard") {
      const std::string v = value(i);
      const auto slash = v.find('/');
      if (slash == std::string::npos) badOption("--shard", "K/N, got '" + v + "'");
      o.shard_k = positive("--shard", v.substr(0, slash));
      o.shard_n = positive("--shard", v.substr(slash + 1));
      if (o.shard_k > o.shard_n) badOption("--shard", "K <= N, got '" + v + "'");
    } else if (!a.empty() && a[0] == '-') {
      badOption(a, "one of --out --jobs --shard --runs --plot --set");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      badOption(a, "a single benchmark file (already have '" + o.file + "')");
    }
  }
  if (o.file.empty()) badOption("BENCH", "a benchmark file");
  if (o.jobs == 0) o.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  return o;
}

/// Runs one matrix point in this (child) process and writes its log; never returns.
[[noreturn]] void runPoint(const BenchSpec& spec, const BenchPoint& point,
                           const PlannerConfig& config, const std::string& log) {
  int status = 0;
  try {
    writeFileAtomically(log, omplx::benchmarkPoint(spec, point, config, PlannerRegistry::global()));
  } catch (const InputError& e) {
    std::cerr << "e2coop: " << e.what() << "\n";
    status = 2;
  } catch (const std::exception& e) {
    std::cerr << "e2coop: bench point " << point.label() << ": " << e.what() << "\n";
    status = 1;
  }
  std::cout.flush();
  std::cerr.flush();
  ::_exit(status);
}

struct Statistic {
  double mean = 0, std = 0, min = 0, max = 0;
  std::size_t n = 0;
};

Statistic statistic(const std::vector<double>& v) {
  Statistic s;
  s.n = v.size();
  if (v.empty()) return s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  for (double x : v) s.mean += x;
  s.mean /= double(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(s.std / double(v.size() - 1)) : 0.0;
  return s;
}

std::string real(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// The metrics summarised per (matrix point, planner): OMPL's own time and every flight metric.
std::vector<std::string> summaryMetrics() {
  std::vector<std::string> names = {"time REAL"};
  for (const auto& f : scalarMetricFields()) names.push_back(f.name + " " + f.type);
  return names;
}

std::string bareName(const std::string& property) { return property.substr(0, property.find(' ')); }

struct PointResult {
  BenchPoint point;
  LoggedExperiment experiment;
};

std::string summaryCsv(const BenchSpec& spec, const std::vector<PointResult>& results) {
  std::ostringstream os;
  os << "point";
  for (const auto& s : spec.sweep) os << "," << s.key;
  os << ",planner,runs";
  for (const auto& m : summaryMetrics())
    for (const char* stat : {"mean", "std", "min", "max"}) os << "," << bareName(m) << "_" << stat;
  os << "\n";
  for (const auto& r : results) {
    for (const auto& planner : r.experiment.planners) {
      os << r.point.index;
      for (const auto& [k, v] : r.point.values) os << "," << v;
      os << "," << plannerName(planner.name) << "," << planner.runs.size();
      for (const auto& m : summaryMetrics()) {
        const Statistic s = statistic(planner.values(m));
        if (s.n == 0) {
          os << ",,,,";
        } else {
          os << "," << real(s.mean) << "," << real(s.std) << "," << real(s.min) << ","
             << real(s.max);
        }
      }
      os << "\n";
    }
  }
  return os.str();
}

/// Energy, safety and time per point and planner, and E2Coop's turning-energy saving against each
/// other planner (1 - E_E2Coop / E_other) where E2Coop is among them.
void printTable(const BenchSpec& spec, const std::vector<PointResult>& results) {
  std::map<std::string, std::vector<double>> savings;  // planner -> per-point saving of E2Coop
  std::printf("\n%-28s %-16s %5s %14s %9s %9s %6s %9s\n", "point", "planner", "runs",
              "turning E (J)", "min obs", "min uav", "coll", "saving");
  for (const auto& r : results) {
    std::string where;
    for (const auto& [k, v] : r.point.values) where += (where.empty() ? "" : " ") + k + "=" + v;
    if (where.empty()) where = "(single point)";
    double e2coop = std::nan("");
    for (const auto& p : r.experiment.planners)
      if (plannerName(p.name) == "E2Coop") e2coop = statistic(p.values("turning_energy REAL")).mean;
    for (const auto& p : r.experiment.planners) {
      const auto energy = statistic(p.values("turning_energy REAL"));
      const auto obs = statistic(p.values("min_obstacle_distance REAL"));
      const auto uav = statistic(p.values("min_uav_distance REAL"));
      const auto coll = statistic(p.values("collisions INTEGER"));
      std::string saving = "";
      if (std::isfinite(e2coop) && plannerName(p.name) != "E2Coop" && energy.mean > 0) {
        char buf[32];
        const double percent = 100.0 * (1.0 - e2coop / energy.mean);
        std::snprintf(buf, sizeof buf, "%+.0f%%", percent);
        saving = buf;
        savings[plannerName(p.name)].push_back(percent);
      }
      std::printf("%-28s %-16s %5zu %14.1f %9.2f %9.2f %6.1f %9s\n", where.c_str(),
                  plannerName(p.name).c_str(), p.runs.size(), energy.mean, obs.mean, uav.mean,
                  coll.mean, saving.c_str());
    }
  }
  if (!savings.empty()) {
    std::printf("\nE2Coop's turning-energy saving, averaged over the %zu matrix points of %s:",
                results.size(), spec.name.c_str());
    for (const auto& [planner, v] : savings) {
      double sum = 0.0;
      for (double x : v) sum += x;
      std::printf("  vs %s %+.1f%%", planner.c_str(), sum / double(v.size()));
    }
    std::printf("\n");
  }
}

std::string statisticsTool() {
  for (const char* candidate : {"/usr/bin/ompl_benchmark_statistics", "/usr/local/bin/ompl_benchmark_statistics"})
    if (fs::exists(candidate)) return candidate;
  return "ompl_benchmark_statistics";
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string plotScript() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& p : {exe.parent_path().parent_path() / "share" / "e2coop" / "plot_bench.py",
                            fs::path(E2COOP_SOURCE_DIR) / "benchmarks" / "plot_bench.py"})
    if (fs::exists(p)) return p.string();
  return "";
}

/// Everything that decides a matrix point's log: the benchmark as run (after --runs and --set) and
/// the configurations of its planners. Shards of one experiment share it.
std::string benchIdentity(const BenchSpec& spec, const PlannerConfig& config) {
  std::ostringstream os;
  os << "name " << spec.name << "\nscenario " << spec.scenario << "\nruns " << spec.runs
     << "\nseed " << spec.seed << "\ntime_limit " << spec.time_limit << "\n";
  std::ifstream scenario(spec.scenario);
  os << "scenario file:\n" << scenario.rdbuf() << "\n";
  for (const auto& kv : spec.set) os << "set " << kv << "\n";
  for (const auto& s : spec.sweep) {
    os << "sweep " << s.key;
    for (const auto& v : s.values) os << " " << v;
    os << "\n";
  }
  for (const auto& name : spec.planners) {
    const auto& entry = config.find(name);
    os << "planner " << name << " " << entry.type;
    for (const auto& [k, v] : entry.params) os << " " << k << "=" << real(v);
    os << "\n";
  }
  return os.str();
}

}  // namespace

int bench(const std::vector<std::string>& args) {
  BenchOptions o = parseBench(args);
  BenchSpec spec = loadBenchSpec(o.file);
  if (o.runs > 0) spec.runs = o.runs;
  for (const auto& kv : o.set) spec.set.push_back(kv);
  if (o.out.empty()) o.out = "results/" + spec.name;
  const PlannerConfig config = loadPlannerConfig(spec.config.empty() ? defaultPlannerConfig() : spec.config);
  static PluginLoader loader;
  loader.loadAll(config.plugins, PlannerRegistry::global());
  for (const auto& name : spec.planners) instantiate(config, name, PlannerRegistry::global());

  const std::vector<BenchPoint> all = expandMatrix(spec);
  const std::vector<BenchPoint> points = shard(all, o.shard_k, o.shard_n);
  // Every point's scenario is checked before anything runs.
  for (const auto& p : points) {
    std::vector<std::string> overrides;
    for (const auto& kv : spec.set)
      if (kv.rfind("planner.", 0) != 0) overrides.push_back(kv);
    for (const auto& s : p.scenarioOverrides()) overrides.push_back(s);
    loadScenario(spec.scenario, overrides);
  }

  const fs::path logs = fs::path(o.out) / "logs";
  fs::create_directories(logs);
  // Resuming reuses finished logs, so they must come from the same experiment: the output
  // directory remembers what it holds and refuses another.
  const std::string identity = benchIdentity(spec, config);
  const fs::path stamp = logs / "experiment.txt";
  if (fs::exists(stamp)) {
    std::ifstream in(stamp);
    std::stringstream held;
    held << in.rdbuf();
    if (held.str() != identity)
      throw InputError(o.out, "--out", "a directory for this experiment: it holds results of "
                                       "another configuration (see " + stamp.string() +
                                       "); use another --out or remove it");
  } else {
    writeFileAtomically(stamp.string(), identity);
  }
  for (const auto& entry : fs::directory_iterator(logs))  // leftovers of an interrupted run
    if (entry.path().string().find(".tmp.") != std::string::npos) fs::remove(entry.path());
  auto logOf = [&](const BenchPoint& p) {
    return (logs / (spec.name + "_" + p.label() + ".log")).string();
  };
  std::vector<BenchPoint> todo;
  for (const auto& p : points)
    if (!fs::exists(logOf(p))) todo.push_back(p);
  std::cerr << "e2coop bench " << spec.name << ": " << points.size() << " matrix points"
            << (o.shard_n > 1 ? " (shard " + std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n) + " of " + std::to_string(all.size()) + ")" : "")
            << " x " << spec.planners.size() << " planners x " << spec.runs << " runs, "
            << o.jobs << " jobs" << (todo.size() < points.size() ? ", resuming: " + std::to_string(points.size() - todo.size()) + " done" : "") << "\n";

  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(points.size(), points.size() - todo.size(), "points");
  std::map<pid_t, BenchPoint> running;
  std::size_t next = 0;
  int failures = 0, bad_input = 0;
  std::cout.flush();
  while ((next < todo.size() && !g_interrupted) || !running.empty()) {
    while (!g_interrupted && next < todo.size() && int(running.size()) < o.jobs) {
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        runPoint(spec, todo[next], config, logOf(todo[next]));
      }
      running.emplace(pid, todo[next++]);
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        for (const auto& [child, p] : running) ::kill(child, SIGTERM);
        continue;
      }
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const BenchPoint point = it->second;
    running.erase(it);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      progress.advance();
    } else if (!g_interrupted) {
      ++failures;
      if (WIFEXITED(status) && WEXITSTATUS(status) == 2) ++bad_input;
      std::cerr << "\ne2coop bench: matrix point " << point.label() << " failed ("
                << (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                        : "exit " + std::to_string(WEXITSTATUS(status)))
                << "); the sweep goes on\n";
    }
  }
  progress.finish();
  if (g_interrupted) {
    std::size_t done = 0;
    for (const auto& p : points) done += fs::exists(logOf(p)) ? 1 : 0;
    std::cerr << "e2coop bench: interrupted with " << done << " of " << points.size()
              << " matrix points done; run the same command again to resume\n";
    return 130;
  }

  // Results: OMPL's database from every log of this run, the summary and the table.
  std::vector<PointResult> results;
  std::string log_args;
  for (const auto& p : points) {
    if (!fs::exists(logOf(p))) continue;
    std::ifstream in(logOf(p));
    std::stringstream text;
    text << in.rdbuf();
    results.push_back({p, parseBenchmarkLog(text.str(), logOf(p))});
    log_args += " " + shellQuote(logOf(p));
  }
  const std::string db = (fs::path(o.out) / "results.db").string();
  if (!results.empty()) {
    const std::string tmp = db + ".tmp";
    fs::remove(tmp);
    const std::string command = shellQuote(statisticsTool()) + log_args + " -d " + shellQuote(tmp) + " >/dev/null 2>&1";
    if (std::system(command.c_str()) != 0 || !fs::exists(tmp))
      throw std::runtime_error("ompl_benchmark_statistics failed: " + command);
    fs::rename(tmp, db);
  }
  writeFileAtomically((fs::path(o.out) / "summary.csv").string(), summaryCsv(spec, results));
  printTable(spec, results);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%zu matrix points in %.1f s; logs in %s, %s, %s/summary.csv\n", results.size(),
              wall, logs.string().c_str(), db.c_str(), o.out.c_str());
  std::fflush(stdout);
  if (o.plot) {
    const std::string script = plotScript();
    if (script.empty()) throw std::runtime_error("plot_bench.py not found");
    const std::string command = "/usr/bin/python3 " + shellQuote(script) + " " + shellQuote(o.out);
    if (std::system(command.c_str()) != 0) throw std::runtime_error("plotting failed: " + command);
  }
  if (bad_input > 0) return 2;
  return failures > 0 ? 1 : 0;
}

}  // namespace e2coop::cli

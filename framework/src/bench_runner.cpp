#include "e2coop/bench_runner.hpp"

#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/files.hpp"
#include "e2coop/metrics.hpp"
#include "e2coop/ompl/benchmark.hpp"
#include "e2coop/params.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/scenario.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

constexpr int kBadInputStatus = 2;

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
std::string exactReal(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The metrics summarised per (matrix point, planner): OMPL's own time and every flight metric.
std::vector<std::string> summaryMetrics() {
  std::vector<std::string> names = {"time REAL"};
  for (const auto& f : scalarMetricFields()) names.push_back(f.name + " " + f.type);
  return names;
}

/// A CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string bareName(const std::string& property) { return property.substr(0, property.find(' ')); }

std::string statisticsTool(const std::string& configured) {
  if (!configured.empty()) return configured;
  for (const char* candidate :
       {"/usr/bin/ompl_benchmark_statistics", "/usr/local/bin/ompl_benchmark_statistics"})
    if (fs::exists(candidate)) return candidate;
  return "ompl_benchmark_statistics";
}

/// The planner.* values of the bench, checked before anything flies, as omplx::benchmarkPoint
/// applies them: each goes to the planners that declare the parameter and must be valid for every
/// one of them (in range, an integer where one is needed); a parameter that none of them declares
/// is a mistake (a misspelt name would otherwise change nothing, silently). Throws InputError
/// naming the file (or --set) and the key.
void checkPlannerValues(const BenchSpec& spec, const std::vector<BenchPoint>& points,
                        const PlannerConfig& config, const PlannerRegistry& registry) {
  std::vector<std::unique_ptr<LocalPlanner>> planners;
  for (const auto& name : spec.planners) planners.push_back(instantiate(config, name, registry));
  auto check = [&](const std::string& file, const std::string& where, const std::string& key,
                   double value) {
    bool declared = false;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < planners.size(); ++i) {
      for (const ParamSpec& p : planners[i]->paramSpecs()) {
        names.push_back(p.name);
        if (p.name != key) continue;
        declared = true;
        try {
          checkParamValue(p, value);
        } catch (const std::exception&) {
          char given[40];
          std::snprintf(given, sizeof given, "%.17g", value);
          throw InputError(file, where,
                           "a value planner '" + spec.planners[i] + "' accepts (range [" +
                               p.format(p.min) + ", " + p.format(p.max) + "]" +
                               (p.integer ? ", an integer" : "") + "), got " + given);
        }
      }
    }
    if (!declared) {
      const std::string hint = nearestName(key, names);
      throw InputError(file, where,
                       "a parameter of one of the planners benched" +
                           (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"));
    }
  };
  for (std::size_t i = 0; i < spec.set.size(); ++i) {
    const std::string& kv = spec.set[i];
    if (kv.rfind("planner.", 0) != 0) continue;
    const auto eq = kv.find('=');
    const std::string key = kv.substr(8, eq - 8);
    const bool from_file = i < spec.set_from_file;
    check(from_file ? spec.file : "--set", from_file ? "set.planner." + key : "planner." + key, key,
          std::stod(kv.substr(eq + 1)));  // a number: checked when the spec and --set were read
  }
  std::set<std::pair<std::string, double>> seen;
  for (const BenchPoint& p : points)
    for (const auto& [key, value] : p.plannerOverrides())
      if (seen.emplace(key, value).second) check(spec.file, "sweep.planner." + key, key, value);
}

/// An identity from (key, value) parts: each a readable line, each hashed with its length.
ExperimentIdentity identityOf(const std::vector<std::pair<std::string, std::string>>& parts) {
  ExperimentIdentity id;
  std::uint64_t h = fnv1a64("e2coop experiment identity 1\n");
  for (const auto& [key, value] : parts) {
    h = fnv1a64(std::to_string(key.size()) + ":" + key + std::to_string(value.size()) + ":", h);
    h = fnv1a64(value, h);
    id.description += key + " " + value + "\n";
  }
  id.hash = "fnv1a64:" + hex64(h);
  return id;
}

}  // namespace

const char* frameworkVersion() {
#ifdef E2COOP_FRAMEWORK_VERSION
  return E2COOP_FRAMEWORK_VERSION;
#else
  return "0.1.0";  // keep with project(e2coop VERSION ...) in CMakeLists.txt; test_cli checks it
#endif
}

std::string plannerIdentity(const PlannerConfig& config, const std::string& name,
                            const PlannerRegistry& registry) {
  const auto& entry = config.find(name);
  const PlannerType& type = config.typeOf(name, registry);
  std::ostringstream os;
  os << name << " type " << entry.type << " module " << type.module;
  for (const auto& spec : plannerParameters(type)) {
    double value = spec.default_value;
    for (const auto& [k, v] : entry.params)
      if (k == spec.name) value = v;
    os << " " << spec.name << "=" << exactReal(value) << "(default " << exactReal(spec.default_value)
       << " range " << exactReal(spec.min) << ":" << exactReal(spec.max)
       << (spec.integer ? " integer" : "") << ")";
  }
  for (const auto& [k, v] : entry.params) os << " set " << k << "=" << exactReal(v);
  return os.str();
}

ExperimentIdentity benchIdentity(const BenchSpec& spec, const PlannerConfig& config,
                                 const PlannerRegistry& registry) {
  std::vector<std::pair<std::string, std::string>> parts;
  parts.emplace_back("e2coop", frameworkVersion());
  parts.emplace_back("name", spec.name);
  parts.emplace_back("runs", std::to_string(spec.runs));
  parts.emplace_back("seed", std::to_string(spec.seed));
  parts.emplace_back("time_limit", exactReal(spec.time_limit));
  const std::string scenario = readFile(spec.scenario);
  parts.emplace_back("scenario", spec.scenario + " (" + std::to_string(scenario.size()) +
                                     " bytes, fnv1a64 " + hex64(fnv1a64(scenario)) + ")");
  for (const auto& kv : spec.set) parts.emplace_back("set", kv);
  for (const auto& s : spec.sweep) {
    std::string values = s.key;
    for (const auto& v : s.values) values += " " + v;
    parts.emplace_back("sweep", values);
  }
  for (const auto& name : spec.planners)
    parts.emplace_back("planner", plannerIdentity(config, name, registry));
  return identityOf(parts);
}

void claimExperiment(const std::string& stamp, const std::string& out, const std::string& command,
                     const ExperimentIdentity& identity) {
  if (fs::exists(stamp)) {
    const std::string held = readFile(stamp);
    if (held.substr(0, held.find('\n')) != "identity " + identity.hash)
      throw InputError(command, "--out " + out,
                       "a directory of another experiment: it holds results of another "
                       "configuration (see " + stamp + "); use another --out or remove it");
  } else {
    writeFileAtomically(stamp, identity.text());
  }
}

std::string benchLogPath(const std::string& logs, const BenchSpec& spec, const BenchPoint& point) {
  return (fs::path(logs) / (spec.name + "_" + point.label() + ".log")).string();
}

std::string benchFailurePath(const std::string& logs, const BenchSpec& spec,
                             const BenchPoint& point) {
  return (fs::path(logs) / (spec.name + "_" + point.label() + ".failed")).string();
}

double benchPointTimeLimit(const BenchSpec& spec) {
  const double per_run = spec.time_limit + exec::graceFor(spec.time_limit);
  return double(spec.planners.size()) * double(spec.runs) * per_run + 60.0;
}

void checkBench(const BenchSpec& spec, const std::vector<BenchPoint>& points,
                const PlannerConfig& config, const PlannerRegistry& registry) {
  checkPlannerValues(spec, points, config, registry);
  for (const auto& p : points) loadScenario(spec.scenario, pointScenarioOverrides(spec, p));
}

void claimBenchDirectory(const BenchSpec& spec, const PlannerConfig& config,
                         const PlannerRegistry& registry, const std::string& out) {
  const fs::path logs = fs::path(out) / "logs";
  createOutputDirectory(logs.string(), "bench");
  claimExperiment((logs / "experiment.txt").string(), out, "bench",
                  benchIdentity(spec, config, registry));
}

namespace {

/// results.db and summary.csv in options.out from the logs of `points` that exist; both stay
/// empty in `result` (and unwritten) when none does.
void writeBenchResults(const BenchSpec& spec, const std::vector<BenchPoint>& points,
                       const BenchRunOptions& options, BenchRunResult& result) {
  auto logOf = [&](const BenchPoint& p) { return benchLogPath(result.logs, spec, p); };
  std::string log_args;
  for (const auto& p : points) {
    if (!fs::exists(logOf(p))) continue;
    result.results.push_back({p, omplx::parseBenchmarkLog(readFile(logOf(p)), logOf(p))});
    log_args += " " + shellQuote(logOf(p));
  }
  result.database = (fs::path(options.out) / "results.db").string();
  if (result.results.empty()) {
    result.database.clear();  // nothing finished: no database and no summary
    return;
  }
  // Built in a fresh directory of its own (a unique name), then renamed into place.
  std::string scratch = (fs::path(options.out) / ".results.db.tmp.XXXXXX").string();
  if (::mkdtemp(scratch.data()) == nullptr)
    throw std::runtime_error("cannot write " + result.database + ": " + std::strerror(errno));
  const std::string tmp = (fs::path(scratch) / "results.db").string();
  // Its error output is read (the last line names the cause, e.g. a full disk); stdout dropped.
  const std::string command = shellQuote(statisticsTool(options.statistics_tool)) + log_args +
                              " -d " + shellQuote(tmp) + " 2>&1 >/dev/null";
  std::string said;
  int status = -1;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) {
      said.append(buf, n);
      if (said.size() > 65536) said.erase(0, said.size() - 65536);
    }
    status = ::pclose(pipe);
  }
  std::error_code ec;
  if (status != 0 || !fs::exists(tmp)) {
    fs::remove_all(scratch, ec);
    while (!said.empty() && std::isspace(static_cast<unsigned char>(said.back()))) said.pop_back();
    const std::string last = said.substr(said.find_last_of('\n') == std::string::npos
                                             ? 0
                                             : said.find_last_of('\n') + 1);
    throw OutputError("cannot write " + result.database + ": ompl_benchmark_statistics failed" +
                      (last.empty() ? std::string() : " (" + quoteInput(last) + ")"));
  }
  fs::rename(tmp, result.database, ec);
  fs::remove_all(scratch, ec);
  if (ec) throw OutputError("cannot write " + result.database + ": " + ec.message());
  result.summary = (fs::path(options.out) / "summary.csv").string();
  writeFileAtomically(result.summary, benchSummaryCsv(spec, result.results));
}

}  // namespace

BenchRunResult runBench(const BenchSpec& spec, const PlannerConfig& config,
                        const PlannerRegistry& registry, const BenchRunOptions& options) {
  const std::vector<BenchPoint> all = expandMatrix(spec);
  const std::vector<BenchPoint> points = shard(all, options.shard_k, options.shard_n);
  if (points.empty())
    throw InputError("bench", "--shard " + std::to_string(options.shard_k) + "/" +
                                  std::to_string(options.shard_n),
                     "expected a shard that has a matrix point: the matrix has " +
                         std::to_string(all.size()) + ", so N is at most " +
                         std::to_string(all.size()));
  checkBench(spec, points, config, registry);
  if (options.on_start) options.on_start();

  BenchRunResult result;
  result.matrix_points = all.size();
  result.points = points.size();
  const fs::path logs = fs::path(options.out) / "logs";
  result.logs = logs.string();
  // The directory is this run's until it returns: a second bench or campaign into it is refused
  // (shards without a merge share it, each shard once).
  const DirectoryLock lock(options.out, "bench",
                           options.merge ? "" : shardName(options.shard_k, options.shard_n));
  claimBenchDirectory(spec, config, registry, options.out);
  if (options.merge) {  // of an interrupted run: safe, nobody else writes here
    removeTemporaries(logs.string());
    removeTemporaries(options.out);
  }
  auto logOf = [&](const BenchPoint& p) { return benchLogPath(result.logs, spec, p); };

  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  exec::ProcessPool pool(options.jobs, exec::graceFor(spec.time_limit));
  for (const auto& p : points) {
    if (fs::exists(logOf(p))) {
      ++done;
      continue;
    }
    exec::Task task;
    task.time_limit_s = benchPointTimeLimit(spec);
    task.work = [&spec, &config, &registry, p, log = logOf(p)](exec::Channel& channel) {
      try {
        const std::string text = omplx::benchmarkPoint(spec, p, config, registry);
        if (exec::stopRequested()) return 1;  // stopped on the way: no log of a partial point
        writeFileAtomically(log, text);
      } catch (const InputError& e) {
        channel.error(e.what());
        return kBadInputStatus;
      }
      channel.end();
      return 0;
    };
    task.on_done = [&, p](const exec::Outcome& o) {
      if (o.status == exec::Outcome::Status::NotStarted) return;
      const std::string failure = benchFailurePath(result.logs, spec, p);
      if (o.ok()) {
        std::error_code ec;
        fs::remove(failure, ec);  // of an earlier try
        ++done;
        if (options.on_progress) options.on_progress(done, points.size());
        return;
      }
      if (o.status == exec::Outcome::Status::Stopped || (o.asked_to_stop && result.interrupted))
        return;
      ++result.failures;
      const bool bad_input =
          o.status == exec::Outcome::Status::Failed && o.exit_code == kBadInputStatus;
      if (bad_input) ++result.bad_input;
      // A shard records why, for the merge to report (the merge runs once every shard ended).
      if (!options.merge && !bad_input)
        writeFileAtomically(failure, o.describe() + (o.error.empty() ? "" : ": " + o.error) + "\n");
      if (options.on_note)
        options.on_note("matrix point " + p.label() + " failed (" + o.describe() +
                        (o.error.empty() ? "" : ": " + o.error) + "); the sweep goes on");
    };
    pool.submit(std::move(task));
  }
  result.resumed = done;
  if (options.on_progress) options.on_progress(done, points.size());
  const std::function<bool()> stop = options.stop ? options.stop : exec::stopRequested;
  result.interrupted = !pool.run([&] { return result.interrupted = stop(); });
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (result.interrupted) return result;
  if (!options.merge) {  // the shard's finished points, parsed; the merge writes the results
    for (const auto& p : points)
      if (fs::exists(logOf(p)))
        result.results.push_back({p, omplx::parseBenchmarkLog(readFile(logOf(p)), logOf(p))});
    return result;
  }
  // Results: OMPL's database from every log of this shard, and the summary.
  writeBenchResults(spec, points, options, result);
  return result;
}

BenchRunResult mergeBench(const BenchSpec& spec, const PlannerConfig& config,
                          const PlannerRegistry& registry, const BenchRunOptions& options) {
  const std::vector<BenchPoint> all = expandMatrix(spec);
  BenchRunResult result;
  result.matrix_points = result.points = all.size();
  result.logs = (fs::path(options.out) / "logs").string();
  // Before the lock, which would create a mistyped directory.
  if (!fs::exists(fs::path(result.logs) / "experiment.txt"))
    throw InputError("bench", "--out " + options.out,
                     "expected a directory the shards of this bench wrote into (it has no " +
                         (fs::path(result.logs) / "experiment.txt").string() + ")");
  const DirectoryLock lock(options.out, "bench");
  claimBenchDirectory(spec, config, registry, options.out);
  removeTemporaries(result.logs);
  removeTemporaries(options.out);
  // Which shards of the usual split (--tasks) lack a log is not known here; say which points. A
  // point whose shard recorded a failure is a failed point, as in a run without shards.
  std::vector<std::string> missing;
  for (const auto& p : all) {
    if (fs::exists(benchLogPath(result.logs, spec, p))) continue;
    const std::string failure = benchFailurePath(result.logs, spec, p);
    if (!fs::exists(failure)) {
      missing.push_back(p.label());
      continue;
    }
    ++result.failures;
    if (options.on_note) {
      std::string why = readFile(failure);
      while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
      options.on_note("matrix point " + p.label() + " failed in its shard (" + why +
                      "); it is not in the results");
    }
  }
  if (!missing.empty()) {
    std::string some;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) some += (i ? ", " : "") + missing[i];
    throw InputError("bench", "--out " + options.out,
                     "expected a log of every matrix point to merge: " + std::to_string(missing.size()) +
                         " of " + std::to_string(all.size()) + " are missing (" + some +
                         (missing.size() > 5 ? ", ..." : "") +
                         "); run the shards again (the same command resumes them)");
  }
  result.resumed = all.size();
  writeBenchResults(spec, all, options, result);
  return result;
}

std::string benchSummaryCsv(const BenchSpec& spec, const std::vector<BenchPointResult>& results) {
  std::ostringstream os;
  os << "point";
  for (const auto& s : spec.sweep) os << "," << csvField(s.key);
  os << ",planner,runs";
  for (const auto& m : summaryMetrics())
    for (const char* stat : {"mean", "std", "min", "max"}) os << "," << bareName(m) << "_" << stat;
  os << "\n";
  for (const auto& r : results) {
    for (const auto& planner : r.experiment.planners) {
      os << r.point.index;
      for (const auto& [k, v] : r.point.values) os << "," << csvField(v);
      os << "," << omplx::plannerName(planner.name) << "," << planner.runs.size();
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

std::string benchTable(const BenchSpec& spec, const std::vector<BenchPointResult>& results) {
  // planner -> per-point saving of E2Coop: turning energy (the paper's proxy), avoidance energy.
  std::map<std::string, std::vector<double>> turning_savings, avoidance_savings;
  auto saving = [](double e2coop, double other, std::vector<double>& into) -> std::string {
    if (!std::isfinite(e2coop) || !(other > 0)) return "";
    const double percent = 100.0 * (1.0 - e2coop / other);
    into.push_back(percent);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.0f%%", percent);
    return buf;
  };
  std::ostringstream os;
  char line[320];
  std::snprintf(line, sizeof line, "\n%-28s %-16s %5s %13s %13s %9s %9s %6s %9s %9s\n", "point",
                "planner", "runs", "turning E (J)", "avoid. E (J)", "min obs", "min uav", "coll",
                "saving T", "saving A");
  os << line;
  for (const auto& r : results) {
    std::string where;
    for (const auto& [k, v] : r.point.values) where += (where.empty() ? "" : " ") + k + "=" + v;
    if (where.empty()) where = "(single point)";
    double e2coop_turning = std::nan(""), e2coop_avoidance = std::nan("");
    for (const auto& p : r.experiment.planners) {
      if (omplx::plannerName(p.name) != "E2Coop") continue;
      // No value (every run timed out or failed): no mean, and no saving against it.
      const auto t = statistic(p.values("turning_energy REAL"));
      const auto a = statistic(p.values("avoidance_energy REAL"));
      if (t.n > 0) e2coop_turning = t.mean;
      if (a.n > 0) e2coop_avoidance = a.mean;
    }
    for (const auto& p : r.experiment.planners) {
      const std::string name = omplx::plannerName(p.name);
      const auto turning = statistic(p.values("turning_energy REAL"));
      const auto avoidance = statistic(p.values("avoidance_energy REAL"));
      const auto obs = statistic(p.values("min_obstacle_distance REAL"));
      const auto uav = statistic(p.values("min_uav_distance REAL"));
      const auto coll = statistic(p.values("collisions INTEGER"));
      std::string saving_t, saving_a;
      if (name != "E2Coop") {
        if (turning.n > 0) saving_t = saving(e2coop_turning, turning.mean, turning_savings[name]);
        if (avoidance.n > 0)
          saving_a = saving(e2coop_avoidance, avoidance.mean, avoidance_savings[name]);
      }
      // The mean of no values is missing ("-"), not 0.
      auto mean = [](const auto& stat, int digits) -> std::string {
        if (stat.n == 0) return "-";
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.*f", digits, stat.mean);
        return buf;
      };
      std::snprintf(line, sizeof line, "%-28s %-16s %5zu %13s %13s %9s %9s %6s %9s %9s\n",
                    where.c_str(), name.c_str(), p.runs.size(), mean(turning, 1).c_str(),
                    mean(avoidance, 1).c_str(), mean(obs, 2).c_str(), mean(uav, 2).c_str(),
                    mean(coll, 1).c_str(), saving_t.c_str(), saving_a.c_str());
      os << line;
    }
  }
  auto averages = [&](const char* what, const std::map<std::string, std::vector<double>>& savings) {
    if (savings.empty()) return;
    std::snprintf(line, sizeof line, "E2Coop's %s saving, averaged over the %zu matrix points of %s:",
                  what, results.size(), spec.name.c_str());
    os << line;
    for (const auto& [planner, v] : savings) {
      if (v.empty()) continue;
      double sum = 0.0;
      for (double x : v) sum += x;
      std::snprintf(line, sizeof line, "  vs %s %+.1f%%", planner.c_str(), sum / double(v.size()));
      os << line;
    }
    os << "\n";
  };
  os << "\n";
  averages("turning-energy", turning_savings);
  averages("avoidance-energy", avoidance_savings);
  return os.str();
}

}  // namespace e2coop

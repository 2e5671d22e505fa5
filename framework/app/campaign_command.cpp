// `e2coop campaign`: the randomized safety campaign (docs/safety.md). Seeded random scenarios, every
// chosen planner, one worker process per flight (a crash or a hang is a recorded failure of that
// case, not of the campaign), a table per planner and the replay command of every failing case.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "e2coop/campaign.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/metrics.hpp"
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

constexpr unsigned kCaseTimeLimitS = 300;  ///< a flight still running after this is a failure

volatile sig_atomic_t g_interrupted = 0;
void onInterrupt(int) { g_interrupted = 1; }

struct CampaignOptions {
  std::size_t count = 1000;
  std::uint64_t seed = 1;
  std::vector<std::string> planners;  ///< empty: every configured planner
  std::string config, out, planner;
  bool degraded = false, strict = false;
  int jobs = 0;
  bool replay = false, write = false;
  std::uint64_t replay_seed = 0;
  std::string write_file;
};

[[noreturn]] void badOption(const std::string& option, const std::string& expected) {
  throw InputError("campaign", option, "expected " + expected);
}

std::uint64_t unsignedValue(const std::string& option, const std::string& v) {
  try {
    std::size_t used = 0;
    if (v.empty() || v[0] == '-') throw std::invalid_argument(v);
    const std::uint64_t n = std::stoull(v, &used);
    if (used == v.size()) return n;
  } catch (const std::exception&) {
  }
  badOption(option, "a non-negative integer, got '" + v + "'");
}

CampaignOptions parseCampaign(const std::vector<std::string>& args) {
  CampaignOptions o;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) badOption(args[i], "a value after it");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--count") {
      o.count = unsignedValue("--count", value(i));
      if (o.count == 0) badOption("--count", "a positive integer, got 0");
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
    } else if (a == "--write-scenario") {
      o.write = true;
      o.replay_seed = unsignedValue("--write-scenario", value(i));
      o.write_file = value(i);
    } else {
      badOption(a, "one of --count --seed --planners --config --degraded --strict --jobs "
                   "--replay --planner --out --write-scenario");
    }
  }
  if (o.replay && o.write) badOption("--replay", "either --replay or --write-scenario, not both");
  if (o.replay && o.planner.empty()) badOption("--planner", "a planner name with --replay");
  if (!o.replay && !o.planner.empty()) badOption("--planner", "--replay SEED with it");
  if (o.config.empty()) o.config = defaultPlannerConfig();
  if (o.jobs == 0) o.jobs = int(std::max(1u, std::thread::hardware_concurrency()));
  return o;
}

PlannerConfig loadConfigAndPlugins(const std::string& path) {
  PlannerConfig config = loadPlannerConfig(path);
  static PluginLoader loader;
  loader.loadAll(config.plugins, PlannerRegistry::global());
  return config;
}

Flight flyCase(const Scenario& scenario, const PlannerConfig& config, const std::string& name,
               std::uint64_t seed) {
  auto planner = instantiate(config, name, PlannerRegistry::global());
  Simulator simulator(scenario, *planner, seed);
  return simulator.run(name, config.find(name).type);
}

std::string real(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string shortReal(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// One flight's record, as a worker reports it on its pipe and as cases.csv holds it.
struct CaseRecord {
  std::uint64_t seed = 0;
  std::string planner;
  bool avoidable = true;
  bool ran = false;  ///< false: the worker crashed, hung or threw
  std::string error;
  CaseOutcome outcome;
  int collisions = 0, obstacle_violations = 0, uav_violations = 0, steps = 0;
  double turning_energy = 0.0;
  /// Collision episodes by what was hit: a dynamic obstacle, another member, a building.
  int hit_obstacle = 0, hit_uav = 0, hit_static = 0;
};

std::string encode(const Flight& f) {
  const CaseOutcome c = judgeFlight(f);
  const FlightMetrics& m = f.metrics;
  std::ostringstream os;
  os << "ok " << m.collisions << " " << m.obstacle_violations << " " << m.uav_violations << " "
     << (c.reached_goal ? 1 : 0) << " " << (c.non_finite ? 1 : 0) << " "
     << real(m.min_obstacle_distance) << " " << real(m.min_uav_distance) << " " << m.steps << " "
     << real(m.turning_energy);
  int hit_obstacle = 0, hit_uav = 0, hit_static = 0;
  for (const auto& e : m.episodes) {
    hit_obstacle += e.kind == "collision_obstacle";
    hit_uav += e.kind == "collision_uav";
    hit_static += e.kind == "collision_static";
  }
  os << " " << hit_obstacle << " " << hit_uav << " " << hit_static << "\n";
  return os.str();
}

void decode(const std::string& line, CaseRecord& r) {
  std::istringstream is(line);
  std::string tag;
  int goal = 0, nf = 0;
  std::string obs, uav, energy;
  is >> tag >> r.collisions >> r.obstacle_violations >> r.uav_violations >> goal >> nf >> obs >>
      uav >> r.steps >> energy >> r.hit_obstacle >> r.hit_uav >> r.hit_static;
  if (tag != "ok" || is.fail()) {
    r.ran = false;
    r.error = line.empty() ? "no result" : line;
    return;
  }
  r.ran = true;
  r.outcome.collided = r.collisions > 0;
  r.outcome.obstacle_violation = r.obstacle_violations > 0;
  r.outcome.uav_violation = r.uav_violations > 0;
  r.outcome.reached_goal = goal != 0;
  r.outcome.non_finite = nf != 0;
  r.outcome.min_obstacle_distance = std::strtod(obs.c_str(), nullptr);
  r.outcome.min_uav_distance = std::strtod(uav.c_str(), nullptr);
  r.turning_energy = std::strtod(energy.c_str(), nullptr);
}

/// Flies one case in this (child) process, writes its record line to `fd`; never returns.
[[noreturn]] void runCase(const PlannerConfig& config, const std::string& planner,
                          std::uint64_t seed, bool degraded, int fd) {
  std::string line;
  try {
    const Scenario scenario = randomScenario(seed, degraded);
    line = encode(flyCase(scenario, config, planner, seed));
  } catch (const std::exception& e) {
    line = std::string("error ") + e.what() + "\n";
    std::replace(line.begin(), line.end() - 1, '\n', ' ');
  }
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd, line.data() + written, line.size() - written);
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  ::close(fd);
  ::_exit(0);
}

std::string replayCommand(const CaseRecord& r, bool degraded) {
  return "e2coop campaign --replay " + std::to_string(r.seed) + " --planner " + r.planner +
         (degraded ? " --degraded" : "") + " --out replay-" + r.planner + "-" +
         std::to_string(r.seed) + (degraded ? "-degraded" : "");
}

/// "obstacle x1, member x2": the collision episodes of a case by what was hit.
std::string hits(const CaseRecord& r) {
  std::string s;
  auto add = [&](const char* what, int n) {
    if (n > 0) s += (s.empty() ? "" : ", ") + std::string(what) + " x" + std::to_string(n);
  };
  add("obstacle", r.hit_obstacle);
  add("member", r.hit_uav);
  add("building", r.hit_static);
  return s;
}

/// A case fails when it collides, when an output is NaN/inf or when its flight did not complete.
bool failed(const CaseRecord& r) { return !r.ran || r.outcome.collided || r.outcome.non_finite; }

std::string report(const CampaignOptions& o, const std::vector<std::string>& planners,
                   const std::map<std::string, std::vector<CaseRecord>>& results, double wall) {
  std::ostringstream os;
  os << "Campaign: " << o.count << " cases, seeds " << o.seed << ".." << (o.seed + o.count - 1)
     << (o.degraded ? ", degraded (range_noise " + shortReal(kCampaignRangeNoise) + " m, loss " +
                          shortReal(kCampaignLoss) + ")"
                    : ", perfect sensing")
     << ", " << o.jobs << " jobs, " << clockText(wall) << " (m:ss)\n\n";
  os << "| planner | scenarios | avoidable | collisions (cases) | collisions, avoidable | "
        "hit obstacle / member / building (cases) | D_obs violated (cases) | "
        "D_v2v violated (cases) | goal reached | NaN/inf | not completed |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : planners) {
    const auto& v = results.at(name);
    std::size_t avoidable = 0, coll = 0, coll_av = 0, ov = 0, uv = 0, goal = 0, nf = 0, bad = 0;
    std::size_t h_obs = 0, h_uav = 0, h_static = 0;
    for (const auto& r : v) {
      avoidable += r.avoidable;
      if (!r.ran) {
        ++bad;
        continue;
      }
      coll += r.outcome.collided;
      coll_av += r.outcome.collided && r.avoidable;
      h_obs += r.hit_obstacle > 0;
      h_uav += r.hit_uav > 0;
      h_static += r.hit_static > 0;
      ov += r.outcome.obstacle_violation;
      uv += r.outcome.uav_violation;
      goal += r.outcome.reached_goal;
      nf += r.outcome.non_finite;
    }
    os << "| " << name << " | " << v.size() << " | " << avoidable << " | " << coll << " | "
       << coll_av << " | " << h_obs << " / " << h_uav << " / " << h_static << " | " << ov << " | " << uv << " | " << goal << " | " << nf << " | " << bad
       << " |\n";
  }
  os << "\nFailing cases (collision, NaN/inf or not completed); (A) = avoidable:\n";
  bool any = false;
  for (const auto& name : planners) {
    for (const auto& r : results.at(name)) {
      if (!failed(r)) continue;
      any = true;
      os << "- " << name << " seed " << r.seed << (r.avoidable ? " (A)" : "") << ": "
         << (!r.ran ? "not completed (" + r.error + ")"
                    : (r.outcome.collided ? std::to_string(r.collisions) + " collision steps (episodes: " +
                                                     hits(r) + ")"
                                               : "") +
                          (r.outcome.non_finite ? " NaN/inf" : ""))
         << "  `" << replayCommand(r, o.degraded) << "`\n";
    }
  }
  if (!any) os << "- none\n";
  return os.str();
}

std::string casesCsv(const std::vector<std::string>& planners,
                     const std::map<std::string, std::vector<CaseRecord>>& results) {
  std::ostringstream os;
  os << "planner,seed,avoidable,completed,collisions,obstacle_violations,uav_violations,"
        "reached_goal,non_finite,min_obstacle_distance,min_uav_distance,steps,turning_energy,"
        "hit_obstacle_episodes,hit_uav_episodes,hit_static_episodes\n";
  for (const auto& name : planners) {
    for (const auto& r : results.at(name)) {
      os << name << "," << r.seed << "," << r.avoidable << "," << r.ran << "," << r.collisions
         << "," << r.obstacle_violations << "," << r.uav_violations << ","
         << r.outcome.reached_goal << "," << r.outcome.non_finite << ","
         << real(r.outcome.min_obstacle_distance) << "," << real(r.outcome.min_uav_distance)
         << "," << r.steps << "," << real(r.turning_energy) << "," << r.hit_obstacle << ","
         << r.hit_uav << "," << r.hit_static << "\n";
    }
  }
  return os.str();
}

int replay(const CampaignOptions& o) {
  const std::string yaml = randomScenarioYaml(o.replay_seed, o.degraded);
  const Scenario scenario = randomScenario(o.replay_seed, o.degraded);
  const PlannerConfig config = loadConfigAndPlugins(o.config);
  const Flight flight = flyCase(scenario, config, o.planner, o.replay_seed);
  const Avoidability a = assessAvoidability(scenario);
  const CaseOutcome c = judgeFlight(flight);
  if (!o.out.empty()) {
    fs::create_directories(o.out);
    writeFileAtomically((fs::path(o.out) / "scenario.yaml").string(), yaml);
    writeFlight(o.out, flight);
  }
  std::cout << summary(flight, scenario);
  std::cout << "  campaign: seed " << o.replay_seed << (o.degraded ? " degraded" : "") << ", "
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

int campaign(const std::vector<std::string>& args) {
  const CampaignOptions o = parseCampaign(args);
  if (o.write) {
    const fs::path parent = fs::path(o.write_file).parent_path();
    if (!parent.empty()) fs::create_directories(parent);
    writeFileAtomically(o.write_file, randomScenarioYaml(o.replay_seed, o.degraded));
    return 0;
  }
  if (o.replay) return replay(o);

  const PlannerConfig config = loadConfigAndPlugins(o.config);
  std::vector<std::string> planners = o.planners;
  if (planners.empty())
    for (const auto& p : config.planners) planners.push_back(p.name);
  for (const auto& name : planners) instantiate(config, name, PlannerRegistry::global());

  // Every case is generated, parsed and judged for avoidability before anything flies.
  std::vector<Avoidability> avoidability;
  for (std::size_t i = 0; i < o.count; ++i)
    avoidability.push_back(assessAvoidability(randomScenario(o.seed + i, o.degraded)));

  std::map<std::string, std::vector<CaseRecord>> results;
  struct Job {
    std::string planner;
    std::size_t index;
  };
  std::vector<Job> todo;
  for (const auto& name : planners) {
    results[name].resize(o.count);
    for (std::size_t i = 0; i < o.count; ++i) {
      CaseRecord& r = results[name][i];
      r.seed = o.seed + i;
      r.planner = name;
      r.avoidable = avoidability[i].avoidable;
      todo.push_back({name, i});
    }
  }
  std::cerr << "e2coop campaign: " << o.count << " cases x " << planners.size() << " planners"
            << (o.degraded ? " (degraded)" : "") << ", " << o.jobs << " jobs\n";

  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(todo.size(), 0, "flights");
  struct Running {
    Job job;
    int fd;
    std::string text;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  std::cout.flush();
  std::cerr.flush();
  while ((next < todo.size() && !g_interrupted) || !running.empty()) {
    while (!g_interrupted && next < todo.size() && int(running.size()) < o.jobs) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      const Job& job = todo[next];
      if (pid == 0) {
        ::close(fds[0]);
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        ::alarm(kCaseTimeLimitS);
        runCase(config, job.planner, o.seed + job.index, o.degraded, fds[1]);
      }
      ::close(fds[1]);
      running.emplace(pid, Running{job, fds[0], ""});
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        for (const auto& [child, r] : running) ::kill(child, SIGTERM);
        continue;
      }
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Running done = std::move(it->second);
    running.erase(it);
    char buf[512];
    for (ssize_t n; (n = ::read(done.fd, buf, sizeof buf)) > 0;)
      done.text.append(buf, static_cast<std::size_t>(n));
    ::close(done.fd);
    CaseRecord& r = results[done.job.planner][done.job.index];
    if (WIFSIGNALED(status)) {
      r.ran = false;
      r.error = WTERMSIG(status) == SIGALRM
                    ? "still flying after " + std::to_string(kCaseTimeLimitS) + " s"
                    : "signal " + std::to_string(WTERMSIG(status));
    } else {
      if (!done.text.empty() && done.text.back() == '\n') done.text.pop_back();
      decode(done.text, r);
    }
    progress.advance();
  }
  progress.finish();
  if (g_interrupted) {
    std::cerr << "e2coop campaign: interrupted\n";
    return 130;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string text = report(o, planners, results, wall);
  std::cout << text << std::flush;
  if (!o.out.empty()) {
    fs::create_directories(o.out);
    writeFileAtomically((fs::path(o.out) / "cases.csv").string(), casesCsv(planners, results));
    writeFileAtomically((fs::path(o.out) / "report.md").string(), text);
    std::cout << "\nper-case results in " << o.out << "/cases.csv, this report in " << o.out
              << "/report.md\n";
  }
  if (o.strict) {
    for (const auto& name : planners)
      for (const auto& r : results[name])
        if (r.avoidable && failed(r)) return 1;
  }
  return 0;
}

}  // namespace e2coop::cli

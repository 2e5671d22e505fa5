#include "cli.hpp"

#include <ompl/util/Console.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "e2coop/energy.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/isolation.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "output.hpp"

namespace e2coop::cli {
namespace {

constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kPluginError = 3;

const char* kUsage =
    "usage: e2coop run SCENARIO.yaml --planner NAME [--config PLANNERS.yaml] [--seed N]\n"
    "                  [--out DIR] [--json] [--set KEY=VALUE]... [--time-limit SECONDS]\n"
    "       e2coop bench BENCH.yaml [--out DIR] [--jobs N] [--shard K/N] [--runs R] [--plot]\n"
    "                    [--set KEY=VALUE]...\n"
    "       e2coop planners [--config PLANNERS.yaml]\n"
    "       e2coop campaign [--count N] [--seed S] [--planners A,B,...] [--config PLANNERS.yaml]\n"
    "                       [--degraded] [--jobs J] [--out DIR] [--strict]\n"
    "       e2coop campaign --replay SEED --planner NAME [--degraded] [--out DIR]\n"
    "       e2coop campaign --write-scenario SEED FILE [--degraded]\n";

/// Command-line mistakes are bad input too: "e2coop run: --seed: expected ...".
[[noreturn]] void badArgument(const std::string& command, const std::string& option,
                              const std::string& expected) {
  throw InputError(command, option, "expected " + expected);
}

std::string executableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

struct RunOptions {
  std::string scenario, planner, config, out;
  std::uint64_t seed = 1;
  bool json = false;
  double time_limit = 0.0;  ///< s of wall-clock time for the flight; 0: none
  std::vector<double> field_at;  ///< s: write the environment field at these times (with --out)
  std::vector<std::string> scenario_overrides;
  std::vector<std::pair<std::string, double>> planner_overrides;
};

RunOptions parseRun(const std::vector<std::string>& args) {
  RunOptions o;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) badArgument("run", args[i], "a value after it");
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--planner") {
      o.planner = value(i);
    } else if (a == "--config") {
      o.config = value(i);
    } else if (a == "--out") {
      o.out = value(i);
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--field-at") {
      const std::string& v = value(i);
      try {
        std::size_t used = 0;
        const double t = std::stod(v, &used);
        if (used != v.size() || !(t >= 0) || !std::isfinite(t)) throw std::invalid_argument(v);
        o.field_at.push_back(t);
      } catch (const std::exception&) {
        badArgument("run", "--field-at", "a time in seconds >= 0, got '" + v + "'");
      }
    } else if (a == "--time-limit") {
      const std::string& v = value(i);
      try {
        std::size_t used = 0;
        o.time_limit = std::stod(v, &used);
        if (used != v.size() || !(o.time_limit > 0) || !std::isfinite(o.time_limit))
          throw std::invalid_argument(v);
      } catch (const std::exception&) {
        badArgument("run", "--time-limit", "a positive number of seconds, got '" + v + "'");
      }
    } else if (a == "--seed") {
      const std::string& v = value(i);
      try {
        std::size_t used = 0;
        if (v.empty() || v[0] == '-') throw std::invalid_argument(v);
        o.seed = std::stoull(v, &used);
        if (used != v.size()) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        badArgument("run", "--seed", "a non-negative integer, got '" + v + "'");
      }
    } else if (a == "--set") {
      const std::string& kv = value(i);
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        badArgument("run", "--set", "KEY=VALUE, got '" + kv + "'");
      const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
      if (key.rfind("planner.", 0) == 0) {
        try {
          std::size_t used = 0;
          const double d = std::stod(val, &used);
          if (used != val.size() || !std::isfinite(d)) throw std::invalid_argument(val);
          o.planner_overrides.emplace_back(key.substr(8), d);
        } catch (const std::exception&) {
          throw InputError("--set", key, "a finite number, got '" + val + "'");
        }
      } else {
        o.scenario_overrides.push_back(kv);
      }
    } else if (!a.empty() && a[0] == '-') {
      badArgument("run", a,
                  "one of --planner --config --seed --out --json --set --field-at --time-limit");
    } else if (o.scenario.empty()) {
      o.scenario = a;
    } else {
      badArgument("run", a, "a single scenario file (already have '" + o.scenario + "')");
    }
  }
  if (o.scenario.empty()) badArgument("run", "SCENARIO", "a scenario file");
  if (o.planner.empty()) badArgument("run", "--planner", "a planner name from the configuration");
  if (o.config.empty()) o.config = defaultPlannerConfig();
  if (!o.field_at.empty() && o.out.empty()) badArgument("run", "--field-at", "--out DIR as well");
  return o;
}

/// The command's exit status for an error, after its one-line message.
int reportError(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    std::cerr << "e2coop: " << e.what() << "\n";
    return kBadInput;
  } catch (const PluginError& e) {
    std::cerr << "e2coop: " << e.what() << "\n";
    return kPluginError;
  } catch (const std::exception& e) {
    std::cerr << "e2coop: error: " << e.what() << "\n";
    return kFailure;
  } catch (...) {
    std::cerr << "e2coop: error: unknown exception\n";
    return kFailure;
  }
}

/// Loads the modules the configuration names (all found when it names none) into the registry.
PluginLoader& loadPlugins(const PlannerConfig& config) {
  static PluginLoader loader;
  loader.loadAll(config.plugins, PlannerRegistry::global());
  return loader;
}

}  // namespace

std::string defaultPlannerConfig() {
  const std::filesystem::path prefix = std::filesystem::path(executableDir()).parent_path();
  return (prefix / "share" / "e2coop" / "planners.yaml").string();
}

int run(const std::vector<std::string>& args) {
  const RunOptions o = parseRun(args);
  const Scenario scenario = loadScenario(o.scenario, o.scenario_overrides);
  const PlannerConfig config = loadPlannerConfig(o.config);
  loadPlugins(config);
  const auto& entry = config.find(o.planner);
  auto planner = instantiate(config, o.planner, PlannerRegistry::global(), o.planner_overrides);

  // The flight, its files and its report, in a child process: a planner module that crashes or
  // overruns --time-limit ends the command with a message instead of a core dump or a hang, and
  // leaves no output behind (the files are written, atomically, only after the flight).
  auto fly = [&]() -> int {
    Simulator simulator(scenario, *planner, o.seed);
    Flight flight;
    if (o.field_at.empty()) {
      flight = simulator.run(o.planner, entry.type);
    } else {
      // Fly step by step, keeping the swarm's snapshot at each requested time for the field files.
      std::vector<FieldSnapshot> snapshots;
      std::vector<double> pending = o.field_at;
      std::sort(pending.begin(), pending.end());
      auto take = [&] {
        while (!pending.empty() && simulator.time() + 1e-9 >= pending.front()) {
          snapshots.push_back(fieldSnapshot(simulator, scenario, *planner));
          pending.erase(pending.begin());
        }
      };
      const auto t0 = std::chrono::steady_clock::now();
      take();
      while (simulator.step()) take();
      take();
      flight = simulator.finish(o.planner, entry.type);
      flight.metrics.wall_time_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (const auto& snap : snapshots) writeFieldSnapshot(o.out, snap);
    }
    if (!o.out.empty()) writeFlight(o.out, flight);
    if (o.json) {
      std::cout << toJson(flight.metrics) << std::endl;
    } else {
      std::cout << summary(flight, scenario);
      if (!o.out.empty()) std::cout << "  outputs:  " << o.out << "/{metrics.json,trajectory.csv,obstacles.csv}\n";
    }
    return kOk;
  };
  const std::string who = "planner '" + o.planner + "' (type " + entry.type + ", module " +
                          PlannerRegistry::global().get(entry.type).module + ")";
  const auto t0 = std::chrono::steady_clock::now();
  const ChildOutcome outcome = runInChild(
      [&](int) {
        try {
          return fly();
        } catch (const InputError&) {
          return reportError(std::current_exception());
        } catch (const std::exception& e) {
          std::cerr << "e2coop: run: " << who << " failed while flying " << o.scenario << ": "
                    << e.what() << "; nothing was written\n";
          return kFailure;
        }
      },
      [&] {
        return o.time_limit > 0 &&
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
                   o.time_limit;
      },
      0.0);
  if (outcome.kind == ChildOutcome::Kind::Exited) return outcome.code;
  if (outcome.kind == ChildOutcome::Kind::Killed) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", o.time_limit);
    std::cerr << "e2coop: run: " << who << " did not finish " << o.scenario << " within --time-limit "
              << limit << " s; the flight was stopped and nothing was written\n";
  } else {
    std::cerr << "e2coop: run: " << who << " crashed while flying " << o.scenario << " ("
              << outcome.describe() << "); nothing was written\n";
  }
  return kFailure;
}

int planners(const std::vector<std::string>& args) {
  std::string config_path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--config" && i + 1 < args.size()) {
      config_path = args[++i];
    } else {
      badArgument("planners", args[i], "--config PLANNERS.yaml");
    }
  }
  if (config_path.empty()) config_path = defaultPlannerConfig();
  const PlannerConfig config = loadPlannerConfig(config_path);
  const PluginLoader& loader = loadPlugins(config);
  const auto& registry = PlannerRegistry::global();
  for (const auto& p : config.planners) instantiate(config, p.name, registry);  // type, parameters
  std::cout << "Modules:\n";
  for (const auto& m : loader.loaded()) {
    std::cout << "  " << m.name << "  " << m.path << "  (" << m.types.size() << " planner types)\n";
  }
  std::cout << "Planner types:\n";
  for (const auto& [name, type] : registry.types()) {
    std::cout << "  " << name << "  [module " << type.module << "]  " << type.description << "\n";
    const auto planner = type.create();
    for (const auto& spec : planner->paramSpecs()) {
      std::cout << "      " << spec.name << " = " << spec.format(spec.default_value) << "  ["
                << spec.format(spec.min) << ", " << spec.format(spec.max) << "]  " << spec.meaning
                << "\n";
    }
  }
  std::cout << "Configured planners (" << config.file << "):\n";
  for (const auto& p : config.planners) {
    std::cout << "  " << p.name << "  -> " << p.type;
    for (const auto& [k, v] : p.params) std::cout << "  " << k << "=" << v;
    std::cout << "\n";
  }
  return kOk;
}

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << "e2coop: expected a command (run, bench, campaign or planners); see e2coop --help\n";
    return kBadInput;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return kOk;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  // OMPL's informational messages would drown the command's own output.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    if (command == "run") return run(args);
    if (command == "planners") return planners(args);
    if (command == "bench") return bench(args);
    if (command == "campaign") return campaign(args);
    if (command == "--version") {
      std::cout << "e2coop " << E2COOP_VERSION << "\n";
      return kOk;
    }
    std::cerr << "e2coop: " << command << ": unknown command (expected run, bench, campaign or planners; see "
              << "e2coop --help)\n";
    return kBadInput;
  } catch (...) {
    return reportError(std::current_exception());
  }
}

}  // namespace e2coop::cli
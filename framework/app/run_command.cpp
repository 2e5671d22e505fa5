// `e2coop run`: one closed-loop flight of a scenario with a configured planner, in a child process
// (exec/process_pool.hpp), with its metrics, trajectory and field files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/files.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "output.hpp"
#include "viewer.hpp"

namespace e2coop::cli {
namespace {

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
  std::vector<std::string> set;  // the --set arguments, split once all are read
  auto value = [&](std::size_t& i) -> const std::string& { return optionValue("run", args, i); };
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
      o.seed = nonNegativeInteger("run", "--seed", value(i));
    } else if (a == "--set") {
      set.push_back(value(i));
    } else if (!a.empty() && a[0] == '-') {
      badArgument("run", a,
                  "one of --planner --config --seed --out --json --set --field-at --time-limit");
    } else if (o.scenario.empty()) {
      o.scenario = a;
    } else {
      badArgument("run", a, "a single scenario file (already have '" + o.scenario + "')");
    }
  }
  SetArguments split = splitSetArguments("run", set);
  o.scenario_overrides = std::move(split.scenario);
  o.planner_overrides = std::move(split.planner);
  if (o.scenario.empty()) badArgument("run", "SCENARIO", "a scenario file");
  if (o.planner.empty()) badArgument("run", "--planner", "a planner name from the configuration");
  if (o.config.empty()) o.config = defaultPlannerConfig();
  if (!o.field_at.empty() && o.out.empty()) badArgument("run", "--field-at", "--out DIR as well");
  return o;
}

/// Thrown in the child when the parent asked it to stop (--time-limit): nothing is written.
struct Stopped {};
constexpr int kStoppedStatus = 75;

}  // namespace

int run(const std::vector<std::string>& args) {
  const RunOptions o = parseRun(args);
  const Scenario scenario = loadScenario(o.scenario, o.scenario_overrides);
  const PlannerConfig config = loadPlannerConfig(o.config);
  loadPlugins(config);
  const auto& entry = config.find(o.planner);
  auto planner = instantiate(config, o.planner, PlannerRegistry::global(), o.planner_overrides);
  // An output directory that cannot be made is bad input, found before anything flies; it is this
  // command's until it returns, so what an interrupted run left there can go.
  std::unique_ptr<DirectoryLock> lock;
  if (!o.out.empty()) {
    lock = std::make_unique<DirectoryLock>(o.out, "run");
    removeTemporaries(o.out);
  }

  // The flight, its files and its report, in a child process: a planner module that crashes or
  // overruns --time-limit ends the command with a message instead of a core dump or a hang, and
  // leaves no output behind (the files are written, atomically, only after the flight).
  auto fly = [&]() -> int {
    Simulator simulator(scenario, *planner, o.seed);
    // The samples go straight to the output's staged files: a long flight needs no memory for them.
    std::unique_ptr<FlightFiles> files;
    std::unique_ptr<ViewerRecorder> viewer;  // flight.html's data, bounded in size
    if (!o.out.empty()) {
      files = std::make_unique<FlightFiles>(o.out, scenario.threeD());
      simulator.streamSamplesTo(files.get());
      viewer = std::make_unique<ViewerRecorder>(scenario, o.planner, entry.type, *planner);
    }
    // Step by step, keeping the swarm's snapshot at each requested time for the field files.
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
    if (viewer) viewer->record(simulator);
    while (simulator.step()) {
      if (exec::stopRequested()) throw Stopped{};
      take();
      if (viewer) viewer->record(simulator);
    }
    take();
    Flight flight = simulator.finish(o.planner, entry.type);
    flight.metrics.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (exec::stopRequested()) throw Stopped{};
    if (!o.out.empty()) {
      try {
        const std::string viewer_json = viewer->json();
        files->commit(flight, snapshots,  // all files or none
                      {{"viewer.json", viewer_json},
                       {"flight.html", flightHtmlFrom(viewer_json, toJson(flight.metrics) + "\n")}});
      } catch (const std::exception& e) {
        std::cerr << "e2coop: run: --out " << o.out << ": " << e.what()
                  << "; nothing was written\n";
        return kFailure;
      }
    }
    if (o.json) {
      std::cout << toJson(flight.metrics) << "\n";
    } else {
      std::cout << summary(flight, scenario);
      if (!o.out.empty())
        std::cout << "  outputs:  " << o.out
                  << "/{metrics.json,trajectory.csv,obstacles.csv,viewer.json,flight.html}\n";
    }
    return flushStandardOutput("run") ? kOk : kFailure;
  };
  const std::string who = "planner '" + o.planner + "' (type " + entry.type + ", module " +
                          PlannerRegistry::global().get(entry.type).module + ")";
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", o.time_limit);
  const std::string overran = "e2coop: run: " + who + " did not finish " + o.scenario +
                              " within --time-limit " + limit +
                              " s; the flight was stopped and nothing was written\n";
  const exec::StopSignals stop_signals;  // Ctrl-C stops the flight; nothing is written
  const exec::Outcome outcome = exec::runIsolated(
      [&](exec::Channel& channel) {
        try {
          const int status = fly();
          channel.end();
          return status;
        } catch (const Stopped&) {
          return kStoppedStatus;  // the parent says why
        } catch (const InputError&) {
          return reportError(std::current_exception());
        } catch (const OutputError& e) {  // a sample that could not be written (e.g. a full disk)
          std::cerr << "e2coop: run: --out " << o.out << ": " << e.what()
                    << "; nothing was written\n";
          return kFailure;
        } catch (const std::exception& e) {
          std::cerr << "e2coop: run: " << who << " failed while flying " << o.scenario << ": "
                    << e.what() << "; nothing was written\n";
          return kFailure;
        }
      },
      o.time_limit, exec::stopRequested, 2.0);
  // A flight that crashed or was stopped from outside did not remove its staged files itself.
  if (!o.out.empty()) removeTemporaries(o.out);
  using Status = exec::Outcome::Status;
  const bool stopped = (outcome.status == Status::Failed && outcome.exit_code == kStoppedStatus) ||
                       outcome.status == Status::Stopped || outcome.status == Status::TimedOut;
  if (stopped && exec::stopRequested()) {
    std::cerr << "e2coop: run: interrupted; the flight was stopped and nothing was written\n";
    return 130;
  }
  if (stopped) {
    std::cerr << overran;
  } else if (outcome.status == Status::Completed || outcome.status == Status::Failed) {
    return outcome.exit_code;
  } else {
    std::cerr << "e2coop: run: " << who << " crashed while flying " << o.scenario << " ("
              << outcome.describe() << "); nothing was written\n";
  }
  return kFailure;
}

}  // namespace e2coop::cli

#include "cli.hpp"

#include <ompl/util/Console.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "e2coop/errors.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/plugin_loader.hpp"
#include "e2coop/registry.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"
#include "e2coop/vector_path.hpp"
#include "output.hpp"
#include "viewer.hpp"

namespace e2coop::cli {
namespace {


const char* kUsage =
    "usage: e2coop run SCENARIO.yaml --planner NAME [--config PLANNERS.yaml] [--seed N]\n"
    "                  [--out DIR] [--json] [--set KEY=VALUE]... [--field-at T]...\n"
    "                  [--time-limit SECONDS]\n"
    "       e2coop bench BENCH.yaml [--out DIR] [--jobs N] [--shard K/N [--no-merge]] [--merge]\n"
    "                    [--runs R] [--seed S] [--plot] [--set KEY=VALUE]...\n"
    "                    [--slurm [--tasks N] [--slurm-opt ARG]... [--slurm-setup LINE]...\n"
    "                             [--slurm-script-only]]\n"
    "       e2coop planners [--config PLANNERS.yaml]\n"
    "       e2coop campaign [--count N] [--seed S] [--planners A,B,...] [--config PLANNERS.yaml]\n"
    "                       [--degraded] [--jobs J] [--out DIR] [--strict]\n"
    "                       [--shard K/N [--no-merge]] [--merge]\n"
    "                       [--slurm [--tasks N] [--slurm-opt ARG]... [--slurm-setup LINE]...\n"
    "                                [--slurm-script-only]]\n"
    "       e2coop campaign --replay SEED --planner NAME [--degraded] [--out DIR]\n"
    "       e2coop campaign --write-scenario SEED FILE [--degraded]\n"
    "       e2coop view DIR          (re)writes DIR/flight.html from a run --out directory\n";

std::string executableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

}  // namespace

int dispatch(int argc, char** argv);

[[noreturn]] void badArgument(const std::string& command, const std::string& option,
                              const std::string& expected) {
  throw InputError(command, option, "expected " + expected);
}

std::uint64_t nonNegativeInteger(const std::string& command, const std::string& option,
                                 const std::string& v) {
  try {
    std::size_t used = 0;
    if (v.empty() || v[0] == '-') throw std::invalid_argument(v);
    const std::uint64_t n = std::stoull(v, &used);
    if (used == v.size()) return n;
  } catch (const std::exception&) {
  }
  badArgument(command, option, "a non-negative integer, got '" + quoteInput(v) + "'");
}

std::pair<int, int> parseShard(const std::string& command, const std::string& value) {
  const auto slash = value.find('/');
  std::uint64_t k = 0, n = 0;
  if (slash != std::string::npos) {
    k = nonNegativeInteger(command, "--shard", value.substr(0, slash));
    n = nonNegativeInteger(command, "--shard", value.substr(slash + 1));
  }
  if (k < 1 || n < 1 || k > n || n > 1000000)
    badArgument(command, "--shard", "K/N with 1 <= K <= N, got '" + quoteInput(value) + "'");
  return {int(k), int(n)};
}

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

bool flushStandardOutput(const std::string& command) {
  errno = 0;
  std::cout.flush();
  int err = errno;
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed) return true;
  if (errno != 0) err = errno;
  std::cerr << "e2coop: " << command << ": cannot write to standard output: "
            << (err != 0 ? std::strerror(err) : "write error") << "\n";
  return false;
}

/// Loads the modules the configuration names (all found when it names none) into the registry.
PluginLoader& loadPlugins(const PlannerConfig& config) {
  PluginLoader::process().loadAll(config.plugins, PlannerRegistry::global());
  return PluginLoader::process();
}

const std::string& optionValue(const std::string& command, const std::vector<std::string>& args,
                               std::size_t& i) {
  if (i + 1 >= args.size()) badArgument(command, args[i], "a value after it");
  const std::string& next = args[i + 1];
  if (next.size() > 2 && next.compare(0, 2, "--") == 0)
    badArgument(command, args[i], "a value after it, got the option '" + next + "'");
  return args[++i];
}

std::string defaultPlannerConfig() {
  const std::filesystem::path prefix = std::filesystem::path(executableDir()).parent_path();
  return (prefix / "share" / "e2coop" / "planners.yaml").string();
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
    for (const auto& spec : plannerParameters(type)) {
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
  const int status = dispatch(argc, argv);
  // Whatever the command printed must have reached standard output (a command that failed has
  // said why already; one message is enough).
  const std::string command = argc > 1 ? argv[1] : "e2coop";
  if (status == kOk && !flushStandardOutput(command)) return kFailure;
  return status;
}

int dispatch(int argc, char** argv) {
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
  // The vector path E2COOP_VECTOR_PATH asks for is checked before any work (a bench would
  // otherwise report it as every E2Coop flight failing).
  try {
    vectorPath();
  } catch (const std::invalid_argument& e) {
    std::cerr << "e2coop: " << e.what() << "\n";
    return kBadInput;
  }
  // OMPL's informational messages would drown the command's own output.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    if (command == "run") return run(args);
    if (command == "planners") return planners(args);
    if (command == "bench") return bench(args);
    if (command == "campaign") return campaign(args);
    if (command == "view") return viewCommand(args);
    if (command == "--version") {
      std::cout << "e2coop " << E2COOP_VERSION << "\n";
      return kOk;
    }
    std::cerr << "e2coop: " << command << ": unknown command (expected run, bench, campaign, view or planners; see "
              << "e2coop --help)\n";
    return kBadInput;
  } catch (...) {
    return reportError(std::current_exception());
  }
}

}  // namespace e2coop::cli
#pragma once
// The `e2coop` command's subcommands. Each returns the process exit status:
// 0 success, 2 bad input, 3 plugin not loadable, 1 anything else.

#include <cstdint>
#include <exception>
#include <string>
#include <utility>
#include <vector>

namespace e2coop {
class PluginLoader;
struct PlannerConfig;
}  // namespace e2coop

namespace e2coop::cli {

int run(const std::vector<std::string>& args);
int planners(const std::vector<std::string>& args);
int bench(const std::vector<std::string>& args);
int campaign(const std::vector<std::string>& args);
int main(int argc, char** argv);

/// Where the default planner configuration lives (next to the executable's prefix).
std::string defaultPlannerConfig();

/// Exit statuses.
constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kPluginError = 3;

/// Command-line mistakes are bad input too: "e2coop run: --seed: expected ...".
[[noreturn]] void badArgument(const std::string& command, const std::string& option,
                              const std::string& expected);
/// The value after the option args[i] (i moves on to it). Bad input naming the command and the
/// option when there is none, or when the next argument is itself an option ("--..."): `--out
/// --jobs 2` is a missing value, not a directory called "--jobs".
const std::string& optionValue(const std::string& command, const std::vector<std::string>& args,
                               std::size_t& i);
/// A non-negative integer option value ("--seed 7"); anything else is bad input naming the command
/// and the option.
std::uint64_t nonNegativeInteger(const std::string& command, const std::string& option,
                                 const std::string& value);
/// A --shard value "K/N" (1 <= K <= N <= 1000000); anything else is bad input naming the
/// command and --shard.
std::pair<int, int> parseShard(const std::string& command, const std::string& value);
/// The command's exit status for an error (an exception in flight), after its one-line message.
int reportError(const std::exception_ptr& error);

/// Flushes standard output; false, after a one-line message "e2coop: COMMAND: cannot write to
/// standard output: WHY" on standard error, when it could not be written (a full disk, a closed
/// pipe): a report that did not reach its reader is a failure.
bool flushStandardOutput(const std::string& command);

/// The --slurm options of bench and campaign (docs/slurm.md), taken out of a command's arguments.
struct SlurmOptions {
  bool slurm = false, script_only = false;
  int tasks = 0;  ///< 0: the command's default
  std::vector<std::string> sbatch;  ///< --slurm-opt values
  std::vector<std::string> setup;   ///< --slurm-setup lines
  std::vector<std::string> rest;    ///< every other argument, in order
};
SlurmOptions takeSlurmOptions(const std::string& command, const std::vector<std::string>& args);

/// Writes the array and merge jobs' scripts for `command` into OUT/slurm/ and, unless
/// --slurm-script-only, submits them with sbatch and prints the job ids; `units` is how many
/// shards the work has at most (matrix points, cases) and `default_tasks` the tasks without
/// --tasks. The exit status.
int submitToSlurm(const std::string& command, const std::string& name, const SlurmOptions& slurm,
                  const std::string& out, std::size_t units, std::size_t default_tasks);

/// Loads the modules the configuration names (all found when it names none) into the global
/// registry, through the process's one loader.
PluginLoader& loadPlugins(const PlannerConfig& config);

}  // namespace e2coop::cli

#pragma once
// The `e2coop` command's subcommands. Each returns the process exit status:
// 0 success, 2 bad input, 3 plugin not loadable, 1 anything else.

#include <cstdint>
#include <exception>
#include <string>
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
/// A non-negative integer option value ("--seed 7"); anything else is bad input naming the command
/// and the option.
std::uint64_t nonNegativeInteger(const std::string& command, const std::string& option,
                                 const std::string& value);
/// The command's exit status for an error (an exception in flight), after its one-line message.
int reportError(const std::exception_ptr& error);

/// Flushes standard output; false, after a one-line message "e2coop: COMMAND: cannot write to
/// standard output: WHY" on standard error, when it could not be written (a full disk, a closed
/// pipe): a report that did not reach its reader is a failure.
bool flushStandardOutput(const std::string& command);

/// Loads the modules the configuration names (all found when it names none) into the global
/// registry, through the process's one loader.
PluginLoader& loadPlugins(const PlannerConfig& config);

}  // namespace e2coop::cli

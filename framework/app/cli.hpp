#pragma once
// The `e2coop` command's subcommands. Each returns the process exit status:
// 0 success, 2 bad input, 3 plugin not loadable, 1 anything else.

#include <string>
#include <vector>

namespace e2coop::cli {

int run(const std::vector<std::string>& args);
int planners(const std::vector<std::string>& args);
int bench(const std::vector<std::string>& args);
int campaign(const std::vector<std::string>& args);
int main(int argc, char** argv);

/// Where the default planner configuration lives (next to the executable's prefix).
std::string defaultPlannerConfig();

}  // namespace e2coop::cli

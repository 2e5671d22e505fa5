// `--slurm` for bench and campaign: the options, and the submission (e2coop/slurm.hpp does the
// scripts and sbatch).

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/files.hpp"
#include "e2coop/slurm.hpp"

namespace e2coop::cli {
namespace fs = std::filesystem;

namespace {

/// The most array tasks one submission makes (Slurm's default MaxArraySize is 1001).
constexpr int kMaxTasks = 1000;

}  // namespace

SlurmOptions takeSlurmOptions(const std::string& command, const std::vector<std::string>& args) {
  SlurmOptions o;
  bool tasks_given = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) badArgument(command, a, "a value after it");
      return args[++i];
    };
    if (a == "--slurm") {
      o.slurm = true;
    } else if (a == "--slurm-script-only") {
      o.script_only = true;
    } else if (a == "--slurm-opt" || a.rfind("--slurm-opt=", 0) == 0) {
      o.sbatch.push_back(a == "--slurm-opt" ? value() : a.substr(12));  // its value starts with '-'
      checkSlurmOption(command, o.sbatch.back());
    } else if (a == "--slurm-setup") {
      o.setup.push_back(value());
      checkSlurmSetup(command, o.setup.back());
    } else if (a == "--tasks") {
      const std::uint64_t n = nonNegativeInteger(command, "--tasks", value());
      if (n < 1 || n > std::uint64_t(kMaxTasks))
        badArgument(command, "--tasks",
                    "a number of array tasks in [1, " + std::to_string(kMaxTasks) + "], got " +
                        std::to_string(n));
      o.tasks = int(n);
      tasks_given = true;
    } else {
      o.rest.push_back(a);
      // An option's value is never one of ours: step over the values the commands take.
      static const char* const kWithValue[] = {"--out",  "--jobs",   "--shard",   "--runs",
                                               "--seed", "--set",    "--count",   "--planners",
                                               "--config", "--replay", "--planner"};
      if (std::find(std::begin(kWithValue), std::end(kWithValue), a) != std::end(kWithValue) &&
          i + 1 < args.size())
        o.rest.push_back(args[++i]);
      for (int v = 0; a == "--write-scenario" && v < 2 && i + 1 < args.size(); ++v)
        o.rest.push_back(args[++i]);  // SEED FILE
    }
  }
  if (!o.slurm) {
    if (o.script_only) badArgument(command, "--slurm-script-only", "--slurm with it");
    if (!o.sbatch.empty()) badArgument(command, "--slurm-opt", "--slurm with it");
    if (!o.setup.empty()) badArgument(command, "--slurm-setup", "--slurm with it");
    if (tasks_given) badArgument(command, "--tasks", "--slurm with it");
  } else {
    for (const auto& a : o.rest)
      if (a == "--shard" || a == "--merge" || a == "--no-merge")
        badArgument(command, a, "no " + a + " with --slurm (each task runs its shard; the merge "
                                            "job merges)");
  }
  return o;
}

int submitToSlurm(const std::string& command, const std::string& name, const SlurmOptions& slurm,
                  const std::string& out, std::size_t units, std::size_t default_tasks) {
  SlurmSubmission s;
  s.command = command;
  s.name = "e2coop-" + command + (name.empty() ? "" : "-" + name);
  std::error_code ec;
  s.executable = fs::read_symlink("/proc/self/exe", ec).string();
  if (ec) throw std::runtime_error("cannot find this program's path (/proc/self/exe): " + ec.message());
  s.workdir = fs::current_path().string();
  s.out = fs::absolute(out).lexically_normal().string();
  while (s.out.size() > 1 && s.out.back() == '/') s.out.pop_back();
  s.args = slurm.rest;
  if (std::find(s.args.begin(), s.args.end(), "--out") == s.args.end()) {
    s.args.push_back("--out");  // the default directory, named: every task and the merge use it
    s.args.push_back(out);
  }
  s.has_jobs = std::find(s.args.begin(), s.args.end(), "--jobs") != s.args.end();
  // The merge writes what a local run writes, the figures too (plot_bench.py).
  if (command == "bench" && std::find(s.args.begin(), s.args.end(), "--plot") == s.args.end())
    s.merge_args.push_back("--plot");
  const std::size_t wanted = slurm.tasks > 0 ? std::size_t(slurm.tasks) : default_tasks;
  s.tasks = int(std::max<std::size_t>(1, std::min({wanted, units, std::size_t(kMaxTasks)})));
  if (slurm.tasks > s.tasks)
    std::cerr << "e2coop " << command << ": " << s.tasks << " tasks, not " << slurm.tasks
              << ": there are only " << units << (command == "bench" ? " matrix points" : " cases")
              << "\n";
  s.options = slurm.sbatch;
  s.setup = slurm.setup;
  checkSlurmPaths(command, s);
  const SlurmScripts scripts = writeSlurmScripts(s);
  if (slurm.script_only) {
    std::cout << "e2coop " << command << ": wrote " << scripts.tasks << " (" << s.tasks
              << (s.tasks == 1 ? " array task" : " array tasks") << ") and " << scripts.merge
              << "; submit them with\n  id=$(sbatch --parsable " << shellQuote(scripts.tasks)
              << ") && sbatch --dependency=afterok:$id " << shellQuote(scripts.merge) << "\n";
    return kOk;
  }
  const SlurmJobs jobs = submitSlurm(scripts);
  std::cout << slurmSubmittedText(s, scripts, jobs) << std::flush;
  return kOk;
}

}  // namespace e2coop::cli

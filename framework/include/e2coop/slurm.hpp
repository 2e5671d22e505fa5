#pragma once
// Handing a bench or a campaign to Slurm (`--slurm`, docs/slurm.md): an array job with one task
// per shard, each running this program on its shard (`--shard K/N --no-merge`) into one output
// directory on a shared filesystem, and a merge job that runs after every task succeeded
// (`--dependency=afterok`) and builds the results from what the shards wrote (`--merge`). Both
// are batch scripts in OUT/slurm/, submitted with sbatch. A failed or cancelled task is rerun by
// submitting the same command again: the shards skip what is done.

#include <string>
#include <vector>

namespace e2coop {

/// What to submit.
struct SlurmSubmission {
  std::string command;     ///< "bench" or "campaign"
  std::string name;        ///< the jobs' name: e2coop-COMMAND-NAME (a bench's name, "campaign")
  std::string executable;  ///< this program, an absolute path
  std::string workdir;     ///< where the command was given (the scripts run there), absolute
  std::string out;         ///< the shared output directory, absolute
  /// The command's arguments as given, without the --slurm options; the scripts add the shard
  /// (and --jobs, from the task's CPUs, unless given) or --merge.
  std::vector<std::string> args;
  bool has_jobs = false;  ///< args hold --jobs
  std::vector<std::string> merge_args;  ///< added for the merge job only (a bench's --plot)
  int tasks = 1;          ///< array tasks (shards)
  std::vector<std::string> options;  ///< --slurm-opt: sbatch options, one #SBATCH line each
  std::vector<std::string> setup;    ///< --slurm-setup: shell lines run first (module load ...)
};

/// An sbatch option given with --slurm-opt, checked: one argument starting with '-' ("--name",
/// "--name=value", "-x", "-xvalue" or "-x value"; the value may hold spaces, it is quoted), no
/// line break or NUL, and none of the options the scripts set themselves (--array, --dependency,
/// --chdir, --output, --wrap). Throws InputError(COMMAND, "--slurm-opt", ...).
void checkSlurmOption(const std::string& command, const std::string& option);
/// A --slurm-setup line: one shell command, no line break. Throws InputError.
void checkSlurmSetup(const std::string& command, const std::string& line);
/// The submission's directory paths can go into the scripts (no line break). Throws InputError.
void checkSlurmPaths(const std::string& command, const SlurmSubmission& s);

/// The array job's script: one task per shard.
std::string slurmTaskScript(const SlurmSubmission& s);
/// The merge job's script: submitted with a dependency on the array job.
std::string slurmMergeScript(const SlurmSubmission& s);

struct SlurmScripts {
  std::string tasks, merge;  ///< paths: OUT/slurm/tasks.sbatch, OUT/slurm/merge.sbatch
};
/// Writes both scripts into OUT/slurm/ (atomically, executable).
SlurmScripts writeSlurmScripts(const SlurmSubmission& s);

struct SlurmJobs {
  std::string array_id, merge_id;
};
/// Submits the array job, then the merge job after it (afterok, cancelled should a task fail);
/// cancels the array job if the merge job cannot be submitted. `sbatch` is the program (found on
/// PATH when it has no '/'). Throws std::runtime_error with sbatch's own message on failure.
SlurmJobs submitSlurm(const SlurmScripts& scripts, const std::string& sbatch = "sbatch");

/// What the command prints after submitting: the job ids, how to follow them, where the results
/// and the task logs appear, and how to rerun.
std::string slurmSubmittedText(const SlurmSubmission& s, const SlurmScripts& scripts,
                               const SlurmJobs& jobs);

}  // namespace e2coop

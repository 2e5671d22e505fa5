#include "e2coop/slurm.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "e2coop/errors.hpp"
#include "e2coop/files.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

std::string commandLine(const SlurmSubmission& s) {
  std::string line = shellQuote(s.executable) + " " + shellQuote(s.command);
  for (const auto& a : s.args) line += " " + shellQuote(a);
  return line;
}

std::string slurmDir(const SlurmSubmission& s) { return (fs::path(s.out) / "slurm").string(); }

/// The lines both scripts start with: the shell, what wrote them, and the job's options.
std::string header(const SlurmSubmission& s, const std::string& what,
                   const std::vector<std::string>& own) {
  std::ostringstream os;
  os << "#!/bin/bash\n"
     << "# Written by `e2coop " << s.command << " --slurm` (docs/slurm.md): " << what << ".\n"
     << "# Submit both with the same e2coop command, or by hand: sbatch tasks.sbatch, then\n"
     << "# sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch.\n";
  for (const auto& o : own) os << "#SBATCH " << o << "\n";
  os << "#SBATCH --chdir=" << s.workdir << "\n";
  for (const auto& o : s.options) os << "#SBATCH " << o << "\n";  // the user's: after ours, they win
  os << "set -euo pipefail\n";
  return os.str();
}

std::string lastLine(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  const auto nl = text.find_last_of('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

/// Runs `command` through the shell; its output (stdout and stderr) and exit status.
std::string run(const std::string& command, int& status) {
  std::string said;
  status = -1;
  if (FILE* pipe = ::popen((command + " 2>&1").c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) said.append(buf, n);
    status = ::pclose(pipe);
  }
  return said;
}

/// The job id sbatch --parsable printed ("ID" or "ID;CLUSTER"), or throws.
std::string jobId(const std::string& said, int status, const std::string& script) {
  const std::string line = lastLine(said);
  const std::string id = line.substr(0, line.find(';'));
  const bool digits = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
  if (status != 0 || !digits)
    throw std::runtime_error("sbatch could not submit " + script +
                             (line.empty() ? std::string() : ": " + quoteInput(line)));
  return id;
}

}  // namespace

void checkSlurmOption(const std::string& command, const std::string& option) {
  if (option.size() < 2 || option[0] != '-' ||
      option.find_first_of(std::string("\n\r\0", 3)) != std::string::npos)
    throw InputError(command, "--slurm-opt",
                     "expected an sbatch option such as --partition=NAME or --time=1:00:00 (one argument "
                     "starting with '-', on one line), got '" + quoteInput(option) + "'");
}

std::string slurmTaskScript(const SlurmSubmission& s) {
  const std::string dir = slurmDir(s);
  std::ostringstream os;
  os << header(s, "one array task per shard of " + s.name,
               {"--job-name=" + s.name, "--array=1-" + std::to_string(s.tasks),
                "--output=" + dir + "/task-%A_%a.out"});
  os << "shard=\"${SLURM_ARRAY_TASK_ID:?run this as a Slurm array job (sbatch)}\"\n"
     << "exec " << commandLine(s) << " --shard \"$shard/" << s.tasks << "\" --no-merge";
  if (!s.has_jobs) os << " --jobs \"${SLURM_CPUS_PER_TASK:-1}\"";
  os << "\n";
  return os.str();
}

std::string slurmMergeScript(const SlurmSubmission& s) {
  const std::string dir = slurmDir(s);
  std::ostringstream os;
  os << header(s, "the merge of " + s.name + "'s shards, after every task succeeded",
               {"--job-name=" + s.name + "-merge", "--output=" + dir + "/merge-%j.out",
                "--kill-on-invalid-dep=yes"});
  os << "exec " << commandLine(s) << " --merge\n";
  return os.str();
}

SlurmScripts writeSlurmScripts(const SlurmSubmission& s) {
  const std::string dir = slurmDir(s);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create " + dir + ": " + ec.message());
  SlurmScripts scripts{dir + "/tasks.sbatch", dir + "/merge.sbatch"};
  writeFileAtomically(scripts.tasks, slurmTaskScript(s));
  writeFileAtomically(scripts.merge, slurmMergeScript(s));
  for (const auto& path : {scripts.tasks, scripts.merge}) ::chmod(path.c_str(), 0755);
  return scripts;
}

SlurmJobs submitSlurm(const SlurmScripts& scripts, const std::string& sbatch) {
  SlurmJobs jobs;
  int status = -1;
  std::string said = run(shellQuote(sbatch) + " --parsable " + shellQuote(scripts.tasks), status);
  jobs.array_id = jobId(said, status, scripts.tasks);
  said = run(shellQuote(sbatch) + " --parsable --dependency=afterok:" + jobs.array_id + " " +
                 shellQuote(scripts.merge),
             status);
  try {
    jobs.merge_id = jobId(said, status, scripts.merge);
  } catch (const std::exception& e) {
    // No merge would follow the tasks: take them back rather than leave work without results.
    const fs::path scancel = fs::path(sbatch).has_parent_path()
                                 ? fs::path(sbatch).parent_path() / "scancel"
                                 : fs::path("scancel");
    int ignored = 0;
    run(shellQuote(scancel.string()) + " " + jobs.array_id, ignored);
    throw std::runtime_error(std::string(e.what()) + " (array job " + jobs.array_id +
                             " was cancelled)");
  }
  return jobs;
}

std::string slurmSubmittedText(const SlurmSubmission& s, const SlurmScripts& scripts,
                               const SlurmJobs& jobs) {
  const std::string dir = slurmDir(s);
  std::ostringstream os;
  os << "e2coop " << s.command << ": submitted to Slurm: array job " << jobs.array_id << " ("
     << s.tasks << (s.tasks == 1 ? " task" : " tasks") << ", " << scripts.tasks
     << ") and merge job " << jobs.merge_id << " (runs after every task succeeded, "
     << scripts.merge << ")\n"
     << "  follow:   squeue -j " << jobs.array_id << "," << jobs.merge_id
     << "   (once they have left the queue: scontrol show job " << jobs.merge_id << ")\n"
     << "  output:   " << dir << "/task-" << jobs.array_id << "_K.out, " << dir << "/merge-"
     << jobs.merge_id << ".out\n"
     << "  results:  " << s.out
     << (s.command == "bench" ? "/{results.db,summary.csv,report.html}"
                              : "/{cases.csv,report.md}")
     << " when job " << jobs.merge_id << " has finished\n"
     << "  a task that fails or is cancelled cancels the merge job; submit the same command again "
        "to run what is missing\n";
  return os.str();
}

}  // namespace e2coop

#include "e2coop/slurm.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>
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

/// A value as sbatch reads it on an #SBATCH line: in double quotes, '"' and '\\' escaped.
std::string directiveValue(const std::string& v) {
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// A path in an --output pattern: Slurm expands '%', so a literal one is written '%%'.
std::string literalPattern(const std::string& path) {
  std::string out;
  for (char c : path) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

/// A user's option (checkSlurmOption) as an #SBATCH line: "--name=value" and "-x value" with the
/// value quoted, so that it stays one argument.
std::string userDirective(const std::string& option) {
  if (option.rfind("--", 0) == 0) {
    const auto eq = option.find('=');
    if (eq != std::string::npos)
      return option.substr(0, eq + 1) + directiveValue(option.substr(eq + 1));
    return option;
  }
  if (option.size() > 3 && option[2] == ' ') return option.substr(0, 2) + " " + directiveValue(option.substr(3));
  return option;
}

/// A job name sbatch and squeue show well: letters, digits, '-', '_' and '.'; others '_'.
std::string jobName(const std::string& name) {
  std::string out;
  for (const unsigned char c : name)
    out += (std::isalnum(c) || c == '-' || c == '_' || c == '.') ? char(c) : '_';
  return out;
}

/// The lines both scripts start with: the shell, what wrote them, and the job's options.
std::string header(const SlurmSubmission& s, const std::string& what,
                   const std::vector<std::pair<std::string, std::string>>& own) {
  std::ostringstream os;
  os << "#!/bin/bash\n"
     << "# Written by `e2coop " << s.command << " --slurm` (docs/slurm.md): " << what << ".\n"
     << "# Submit both with the same e2coop command, or by hand: sbatch tasks.sbatch, then\n"
     << "# sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch.\n";
  for (const auto& [name, value] : own)
    os << "#SBATCH " << name << (value.empty() ? "" : "=" + directiveValue(value)) << "\n";
  os << "#SBATCH --chdir=" << directiveValue(s.workdir) << "\n";
  for (const auto& o : s.options) os << "#SBATCH " << userDirective(o) << "\n";  // after ours: they win
  os << "set -euo pipefail\n";
  for (const auto& line : s.setup) os << line << "\n";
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
  const std::string expected =
      "an sbatch option such as --partition=NAME, --time=1:00:00 or \"-p NAME\" (one argument "
      "starting with '-', on one line), got '" + quoteInput(option) + "'";
  const bool long_form = option.rfind("--", 0) == 0;
  const std::string name =
      long_form ? option.substr(0, option.find('=')) : option.substr(0, std::min<std::size_t>(2, option.size()));
  const bool bad_name = name.size() < 2 || name[0] != '-' ||
                        name.find_first_of(" \t") != std::string::npos ||
                        (!long_form && option.size() > 2 && option[2] == ' ' && option.size() == 3);
  if (bad_name || option.find_first_of(std::string("\n\r\0", 3)) != std::string::npos)
    throw InputError(command, "--slurm-opt", "expected " + expected);
  // The two jobs' shape and the paths the command prints are e2coop's.
  static const char* const kOurs[] = {"--array", "-a", "--dependency", "-d", "--chdir", "-D",
                                      "--output", "-o", "--wrap"};
  for (const char* ours : kOurs)
    if (name == ours)
      throw InputError(command, "--slurm-opt",
                       "expected an sbatch option e2coop does not set itself (it sets " + name +
                           " in the scripts it writes), got '" + quoteInput(option) + "'");
}

void checkSlurmSetup(const std::string& command, const std::string& line) {
  if (line.empty() || line.find_first_of(std::string("\n\r\0", 3)) != std::string::npos)
    throw InputError(command, "--slurm-setup",
                     "expected one shell command on one line, such as 'module load ompl', got '" +
                         quoteInput(line) + "'");
}

void checkSlurmPaths(const std::string& command, const SlurmSubmission& s) {
  for (const auto& [what, path] : {std::pair<std::string, std::string>{"--out", s.out},
                                   {"the working directory", s.workdir}})
    if (path.find_first_of(std::string("\n\r\0", 3)) != std::string::npos)
      throw InputError(command, what,
                       "expected a path without a line break for the Slurm scripts, got '" +
                           quoteInput(path) + "'");
}

std::string slurmTaskScript(const SlurmSubmission& s) {
  const std::string dir = slurmDir(s);
  std::ostringstream os;
  os << header(s, "one array task per shard of " + s.name,
               {{"--job-name", jobName(s.name)},
                {"--array", "1-" + std::to_string(s.tasks)},
                {"--output", literalPattern(dir) + "/task-%A_%a.out"}});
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
               {{"--job-name", jobName(s.name) + "-merge"},
                {"--output", literalPattern(dir) + "/merge-%j.out"},
                {"--kill-on-invalid-dep", "yes"}});
  os << "exec " << commandLine(s);
  for (const auto& a : s.merge_args) os << " " << shellQuote(a);
  os << " --merge\n";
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
  if (sbatch.find('/') == std::string::npos) {
    run("command -v " + shellQuote(sbatch) + " >/dev/null", status);
    if (status != 0)
      throw std::runtime_error(
          sbatch + " not found on PATH: is Slurm's client installed, or its module loaded? The "
                   "scripts are written; --slurm-script-only writes them without submitting");
  }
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
    int cancelled = -1;
    run(shellQuote(scancel.string()) + " " + jobs.array_id, cancelled);
    throw std::runtime_error(std::string(e.what()) + " (array job " + jobs.array_id +
                             (cancelled == 0 ? " was cancelled)"
                                             : " could not be cancelled: scancel " +
                                                   jobs.array_id + " by hand)"));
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

// Issue 18 without a cluster: the array and merge scripts `--slurm` writes, the sbatch calls it
// makes (a stand-in sbatch records them), and the command's refusals. tests/slurm/check_slurm.sh
// (ctest slurm_cluster) runs the real thing on a single-node cluster.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command_output.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/files.hpp"
#include "e2coop/slurm.hpp"

namespace e2coop {
namespace {
namespace fs = std::filesystem;

const std::string kSource = E2COOP_SOURCE_DIR;
const std::string kBinary = std::string(E2COOP_BINARY_DIR) + "/bin/e2coop";

std::string temp(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("e2coop_slurm_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

using testing_support::capture;

SlurmSubmission submission(const std::string& out) {
  SlurmSubmission s;
  s.command = "bench";
  s.name = "e2coop-bench-small";
  s.executable = "/opt/e2coop/bin/e2coop";
  s.workdir = "/home/me/study";
  s.out = out;
  s.args = {"my bench.yaml", "--out", out, "--set", "planner.lambda1=0.5", "--runs", "3"};
  s.tasks = 4;
  s.options = {"--partition=short", "--time=0:30:00"};
  return s;
}

TEST(SlurmScripts, TheArrayJobRunsOneShardPerTaskWithTheCommandAsGiven) {
  const std::string script = slurmTaskScript(submission("/shared/out"));
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("#SBATCH --array=\"1-4\"\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --job-name=\"e2coop-bench-small\"\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --output=\"/shared/out/slurm/task-%A_%a.out\"\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --chdir=\"/home/me/study\"\n"), std::string::npos);
  // The user's options come after e2coop's, so that they win.
  EXPECT_GT(script.find("#SBATCH --partition=\"short\"\n"), script.find("#SBATCH --array"));
  EXPECT_NE(script.find("#SBATCH --time=\"0:30:00\"\n"), std::string::npos);
  EXPECT_NE(script.find("exec '/opt/e2coop/bin/e2coop' 'bench' 'my bench.yaml' '--out' "
                        "'/shared/out' '--set' 'planner.lambda1=0.5' '--runs' '3' --shard "
                        "\"$shard/4\" --no-merge --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("${SLURM_ARRAY_TASK_ID:?"), std::string::npos);

  SlurmSubmission with_jobs = submission("/shared/out");
  with_jobs.args.push_back("--jobs");
  with_jobs.args.push_back("8");
  with_jobs.has_jobs = true;
  EXPECT_EQ(slurmTaskScript(with_jobs).find("SLURM_CPUS_PER_TASK"), std::string::npos);
}

TEST(SlurmScripts, TheMergeJobMergesAndIsCancelledWhenATaskFails) {
  const std::string script = slurmMergeScript(submission("/shared/out"));
  EXPECT_NE(script.find("#SBATCH --kill-on-invalid-dep=\"yes\"\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --output=\"/shared/out/slurm/merge-%j.out\"\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --partition=\"short\"\n"), std::string::npos);
  EXPECT_EQ(script.find("--array"), std::string::npos);
  EXPECT_NE(script.find("'--runs' '3' --merge\n"), std::string::npos) << script;
}

TEST(SlurmScripts, ArgumentsWithQuotesStayOneArgumentInTheShell) {
  const std::string dir = temp("quotes");
  SlurmSubmission s = submission(dir);
  s.executable = "/bin/echo";  // the script then prints the arguments it passes
  s.workdir = dir;
  s.args = {"it's", "a b", "$HOME", "\"q\""};
  const SlurmScripts scripts = writeSlurmScripts(s);
  struct stat st {};
  ASSERT_EQ(::stat(scripts.tasks.c_str(), &st), 0);
  EXPECT_TRUE(st.st_mode & S_IXUSR);
  int status = -1;
  const std::string said = capture("SLURM_ARRAY_TASK_ID=3 bash " + scripts.tasks, &status);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(said, "bench it's a b $HOME \"q\" --shard 3/4 --no-merge --jobs 1\n");
  // Outside an array job the task script says so and does nothing.
  capture("env -u SLURM_ARRAY_TASK_ID bash " + scripts.tasks + " 2>/dev/null", &status);
  EXPECT_NE(status, 0);
}

TEST(SlurmOptions, AnOptionIsOneArgumentStartingWithADashOnOneLine) {
  EXPECT_NO_THROW(checkSlurmOption("bench", "--partition=short"));
  EXPECT_NO_THROW(checkSlurmOption("bench", "-t"));
  EXPECT_NO_THROW(checkSlurmOption("bench", "-p short"));
  EXPECT_NO_THROW(checkSlurmOption("bench", "--comment=a study of N"));
  for (const std::string bad : {"partition=short", "", "-", "--time=1\n#SBATCH --array=1-9",
                                "--time 1:00", "-p "}) {
    try {
      checkSlurmOption("bench", bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bench: --slurm-opt: expected an sbatch option"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SlurmOptions, TheOptionsThatShapeTheJobsAreE2CoopsOwn) {
  for (const std::string ours : {"--array=1-9%2", "-a 1-3", "--dependency=afterany:3", "--chdir=/x",
                                 "-D/x", "--output=o.txt", "-o o.txt", "--wrap=true"}) {
    try {
      checkSlurmOption("campaign", ours);
      ADD_FAILURE() << ours;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("campaign: --slurm-opt: expected an sbatch option e2coop "
                                           "does not set itself"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SlurmScripts, PathsNamesAndValuesStayWhole) {
  // Spaces, quotes and '%' in the directory, odd characters in the name, a value with spaces,
  // a set-up line: each as sbatch and the shell read it.
  SlurmSubmission s = submission("/shared/my out %x");
  s.name = "e2coop-bench-my \"odd\" name";
  s.options = {"--comment=a \"quoted\" study", "-p short"};
  s.setup = {"module load ompl/1.5"};
  const std::string script = slurmTaskScript(s);
  EXPECT_NE(script.find("#SBATCH --output=\"/shared/my out %%x/slurm/task-%A_%a.out\"\n"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("#SBATCH --job-name=\"e2coop-bench-my__odd__name\"\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --comment=\"a \\\"quoted\\\" study\"\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH -p \"short\"\n"), std::string::npos);
  EXPECT_NE(script.find("set -euo pipefail\nmodule load ompl/1.5\n"), std::string::npos);
  EXPECT_NE(slurmMergeScript(s).find("set -euo pipefail\nmodule load ompl/1.5\n"), std::string::npos);
  SlurmSubmission broken = submission("/shared/a\nb");
  EXPECT_THROW(checkSlurmPaths("bench", broken), InputError);
  EXPECT_THROW(checkSlurmSetup("bench", "a\nb"), InputError);
}

/// A stand-in sbatch in DIR: records its arguments in DIR/calls, prints ID (the next of 41, 42,
/// ...) as --parsable does, or fails on the call numbered `fail_on`; scancel records too.
std::string fakeSbatch(const std::string& dir, int fail_on = 0) {
  const std::string sbatch = dir + "/sbatch";
  std::ofstream(sbatch) << "#!/bin/bash\nn=$(( $(cat " << dir << "/count 2>/dev/null || echo 0) + 1 ))\n"
                        << "echo $n > " << dir << "/count\necho \"sbatch $*\" >> " << dir << "/calls\n"
                        << "[ $n -eq " << fail_on << " ] && { echo 'sbatch: error: Invalid partition name specified' >&2; exit 1; }\n"
                        << "echo \"$((40 + n));cluster\"\n";
  std::ofstream(dir + "/scancel") << "#!/bin/bash\necho \"scancel $*\" >> " << dir << "/calls\n";
  ::chmod(sbatch.c_str(), 0755);
  ::chmod((dir + "/scancel").c_str(), 0755);
  return sbatch;
}

TEST(SlurmSubmit, TheMergeJobDependsOnTheArrayJob) {
  const std::string dir = temp("submit");
  const SlurmScripts scripts = writeSlurmScripts(submission(dir));
  const SlurmJobs jobs = submitSlurm(scripts, fakeSbatch(dir));
  EXPECT_EQ(jobs.array_id, "41");
  EXPECT_EQ(jobs.merge_id, "42");
  EXPECT_EQ(readFile(dir + "/calls"), "sbatch --parsable " + scripts.tasks +
                                          "\nsbatch --parsable --dependency=afterok:41 " +
                                          scripts.merge + "\n");
  const std::string text = slurmSubmittedText(submission(dir), scripts, jobs);
  EXPECT_NE(text.find("array job 41 (4 tasks"), std::string::npos) << text;
  EXPECT_NE(text.find("squeue -j 41,42"), std::string::npos) << text;
  EXPECT_NE(text.find(dir + "/{results.db,summary.csv,report.html} when job 42"), std::string::npos);
}

TEST(SlurmSubmit, AMergeJobThatCannotBeSubmittedCancelsTheArrayJob) {
  const std::string dir = temp("submit_fails");
  const SlurmScripts scripts = writeSlurmScripts(submission(dir));
  try {
    submitSlurm(scripts, fakeSbatch(dir, 2));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("Invalid partition name specified"), std::string::npos) << what;
    EXPECT_NE(what.find("array job 41 was cancelled"), std::string::npos) << what;
  }
  EXPECT_NE(readFile(dir + "/calls").find("scancel 41\n"), std::string::npos);
}

TEST(SlurmCommand, RefusesWhatCannotWorkWithAOneLineMessage) {
  const std::string dir = temp("command");
  const std::string bench = kSource + "/benchmarks/paper/fig16_front.yaml";
  struct Case {
    std::string args, message;
    int status;
  };
  const Case cases[] = {
      {"bench " + bench + " --tasks 3", "e2coop: bench: --tasks: expected --slurm with it", 2},
      {"bench " + bench + " --slurm --shard 1/2", "bench: --shard: expected no --shard with --slurm", 2},
      {"bench " + bench + " --slurm --tasks 0", "bench: --tasks: expected a number of array tasks in [1, 1000], got 0", 2},
      {"bench " + bench + " --slurm --slurm-opt partition=x", "bench: --slurm-opt: expected an sbatch option", 2},
      {"campaign --count 4 --slurm", "campaign: --slurm: expected --out DIR with it", 2},
      {"campaign --replay 3 --planner E2Coop --slurm --out " + dir + "/r", "campaign: --slurm: expected a campaign to run", 2},
      {"bench " + bench + " --merge --shard 1/2", "bench: --merge: expected no --shard with it", 2},
      {"campaign --count 4 --merge", "campaign: --merge: expected --out DIR with it", 2},
      {"bench " + bench + " --slurm --slurm-opt=--array=1-3", "bench: --slurm-opt: expected an sbatch option e2coop does not set itself", 2},
      {"bench " + bench + " --slurm-setup 'module load x'", "bench: --slurm-setup: expected --slurm with it", 2},
      {"bench " + bench + " --out " + dir + "/empty_shard --shard 12/12", "bench: --shard 12/12: expected a shard that has a matrix point: the matrix has 11, so N is at most 11", 2},
      {"campaign --count 2 --shard 3/3 --out " + dir + "/c3", "campaign: --shard 3/3: expected a shard that has a case", 2},
      {"bench " + bench + " --out " + dir + "/never --merge", "bench: --out " + dir + "/never: expected a directory the shards of this bench wrote into", 2},
      {"campaign --count 4 --merge --out " + dir + "/never_c", "campaign: --out " + dir + "/never_c: expected a directory the shards of this campaign journaled into", 2},
      // No sbatch on PATH: a clear failure, after the scripts were written.
      {"bench " + bench + " --out " + dir + "/no_sbatch --slurm", "sbatch not found on PATH", 1},
  };
  for (const Case& c : cases) {
    int status = -1;
    const std::string said = capture("PATH=/nonexistent " + kBinary + " " + c.args + " 2>&1", &status);
    EXPECT_EQ(status, c.status) << c.args << "\n" << said;
    EXPECT_NE(said.find(c.message), std::string::npos) << c.args << "\n" << said;
    EXPECT_EQ(said.find('\n'), said.size() - 1) << c.args << "\n" << said;  // one line
  }
  EXPECT_TRUE(fs::exists(dir + "/no_sbatch/slurm/tasks.sbatch"));
  // A merge into a directory that is not there leaves none behind.
  EXPECT_FALSE(fs::exists(dir + "/never"));
  EXPECT_FALSE(fs::exists(dir + "/never_c"));
}

TEST(SlurmCommand, ScriptOnlyWritesBothScriptsAndSubmitsNothing) {
  const std::string dir = temp("script_only");
  int status = -1;
  const std::string said = capture("cd " + dir + " && PATH=/nonexistent " + kBinary + " bench " +
                                       kSource + "/benchmarks/paper/fig16_front.yaml --out out "
                                       "--slurm --tasks 50 --slurm-script-only --slurm-opt=--qos=low 2>&1",
                                   &status);
  ASSERT_EQ(status, 0) << said;
  // 11 matrix points: no more tasks than points.
  EXPECT_NE(said.find("11 tasks, not 50: there are only 11 matrix points"), std::string::npos) << said;
  const std::string tasks = readFile(dir + "/out/slurm/tasks.sbatch");
  EXPECT_NE(tasks.find("#SBATCH --array=\"1-11\"\n"), std::string::npos) << tasks;
  EXPECT_NE(tasks.find("#SBATCH --qos=\"low\"\n"), std::string::npos) << tasks;
  EXPECT_NE(tasks.find("#SBATCH --chdir=\"" + fs::canonical(dir).string() + "\"\n"), std::string::npos);
  // The merge writes the figures too, as `bench --plot` does.
  EXPECT_NE(readFile(dir + "/out/slurm/merge.sbatch").find("'--out' 'out' '--plot' --merge\n"),
            std::string::npos)
      << readFile(dir + "/out/slurm/merge.sbatch");
  EXPECT_TRUE(fs::exists(dir + "/out/logs/experiment.txt"));  // the directory is claimed
  // A second experiment into that directory is refused before any script is written.
  const std::string other = capture("cd " + dir + " && " + kBinary + " bench " + kSource +
                                        "/benchmarks/paper/fig16_front.yaml --out out --runs 2 "
                                        "--slurm --slurm-script-only 2>&1",
                                    &status);
  EXPECT_EQ(status, 2) << other;
  EXPECT_NE(other.find("a directory of another experiment"), std::string::npos) << other;
}

}  // namespace
}  // namespace e2coop

// `e2coop bench` end to end, CI-sized: a small sweep through OMPL's Benchmark into logs that
// ompl_benchmark_statistics turns into a database with the metric columns; shards merged give the
// rows of one unsharded run; a throwing planner is a failed run and the sweep finishes; an
// interrupted run resumes without redoing or duplicating points.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "command_output.hpp"
#include "e2coop/bench.hpp"
#include "e2coop/bench_runner.hpp"
#include "e2coop/ompl/benchmark_log.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/scenario.hpp"

namespace e2coop {
namespace {
namespace fs = std::filesystem;

const std::string kSource = E2COOP_SOURCE_DIR;
const std::string kBinary = std::string(E2COOP_BINARY_DIR) + "/bin/e2coop";
const std::string kFixtures = std::string(E2COOP_BINARY_DIR) + "/tests/plugins";

std::string temp(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("e2coop_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

using testing_support::capture;

/// A benchmark file over demo_single: E2Coop and PPSO (or `planners`), two speeds, two runs.
std::string benchFile(const std::string& name, const std::string& planners = "[E2Coop, PPSO]",
                      const std::string& extra = "") {
  const std::string config = temp(name + "_planners.yaml");
  write(config,
        "plugins: [e2coop_planners, e2coop_baselines, fixture_faulty_planners]\n"
        "planner_configs:\n  E2Coop: {type: e2coop/E2Coop}\n  PPSO: {type: baselines/PPSO}\n"
        "  Throws: {type: fixture/Throws}\n  Segfaults: {type: fixture/Segfaults}\n"
        "  Hangs: {type: fixture/Hangs}\n");
  const std::string file = temp(name + ".yaml");
  write(file, "name: " + name + "\nscenario: " + kSource +
                  "/benchmarks/scenarios/demo_single.yaml\nconfig: " + config +
                  "\nplanners: " + planners + "\nruns: 2\nseed: 3\nsweep:\n  obstacles[0].speed: [5, 10]\n" + extra);
  return file;
}

int bench(const std::string& file, const std::string& out, const std::string& extra = "") {
  int status = -1;
  const std::string output =
      capture("E2COOP_PLUGIN_PATH=" + kFixtures + " " + kBinary + " bench " + file + " --out " +
                  out + " --jobs 2 " + extra + " 2>&1",
              &status);
  // What the command said, when it failed: these tests have failed now and then on a loaded
  // machine for reasons the status alone does not tell.
  if (status != 0) std::fprintf(stderr, "bench %s exited %d:\n%s\n", file.c_str(), status, output.c_str());
  return status;
}

std::string sql(const std::string& db, const std::string& query) {
  return capture("sqlite3 -batch " + db + " \"" + query + "\"");
}

/// The deterministic part of every run, sorted: experiment parameter, planner, flight metrics.
std::string runRows(const std::string& db) {
  std::string rows = sql(db,
                         "SELECT e.obstacles_0_speed, p.name, r.turning_energy, r.min_obstacle_distance,"
                         " r.min_uav_distance, r.collisions, r.steps FROM runs r JOIN experiments e ON"
                         " r.experimentid = e.id JOIN plannerConfigs p ON r.plannerid = p.id");
  std::vector<std::string> lines;
  std::istringstream in(rows);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::sort(lines.begin(), lines.end());
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(Bench, ASmallSweepGivesLogsADatabaseWithTheMetricColumnsAndASummary) {
  const std::string out = temp("small");
  ASSERT_EQ(bench(benchFile("small"), out), 0);
  EXPECT_TRUE(fs::exists(out + "/logs/small_0000.log"));
  EXPECT_TRUE(fs::exists(out + "/logs/small_0001.log"));
  const std::string columns = sql(out + "/results.db", "PRAGMA table_info(runs)");
  for (const char* c : {"turning_energy", "flight_energy", "min_obstacle_distance", "min_uav_distance",
                        "collisions", "obstacle_violations", "uav_violations", "reached_goal",
                        "total_turning", "path_length", "plan_time_mean_us", "status"})
    EXPECT_NE(columns.find(std::string("|") + c + "|"), std::string::npos) << c;
  EXPECT_EQ(sql(out + "/results.db", "SELECT COUNT(*) FROM runs"), "8\n");
  EXPECT_EQ(sql(out + "/results.db", "SELECT COUNT(*) FROM experiments"), "2\n");
  // OMPL's own tool reads the logs too (Planner Arena's database).
  int status = -1;
  capture("ompl_benchmark_statistics " + out + "/logs/*.log -d " + out + "/again.db 2>&1", &status);
  EXPECT_EQ(status, 0);
  std::ifstream summary(out + "/summary.csv");
  std::string header;
  std::getline(summary, header);
  EXPECT_EQ(header.rfind("point,obstacles[0].speed,planner,runs,time_mean", 0), 0u) << header;
  EXPECT_NE(header.find("turning_energy_mean"), std::string::npos);
  int lines = 0;
  for (std::string l; std::getline(summary, l);) ++lines;
  EXPECT_EQ(lines, 4);  // 2 points x 2 planners
}

// With --plot and stdout a pipe (or a file), the table is written out before the plotter runs:
// its lines come after the table's last line, not inside the table.
TEST(Bench, WithPlotTheFiguresAreListedAfterTheTable) {
  const std::string out = temp("plotted");
  int status = -1;
  const std::string output =
      capture("E2COOP_PLUGIN_PATH=" + kFixtures + " " + kBinary + " bench " + benchFile("plotted") +
                  " --out " + out + " --plot 2>&1",
              &status);
  ASSERT_EQ(status, 0) << output;
  const std::size_t table_end = output.find("matrix points in");
  const std::size_t first_figure = output.find(out + "/figures/");
  ASSERT_NE(table_end, std::string::npos) << output;
  ASSERT_NE(first_figure, std::string::npos) << output;
  EXPECT_LT(table_end, first_figure) << output;
  EXPECT_TRUE(fs::exists(out + "/figures/turning_energy_vs_obstacles0_speed.png"));
}

TEST(Bench, TwoShardsMergedGiveTheRowsOfOneUnshardedRun) {
  const std::string file = benchFile("shards");
  const std::string whole = temp("whole"), one = temp("shard1"), two = temp("shard2");
  ASSERT_EQ(bench(file, whole), 0);
  ASSERT_EQ(bench(file, one, "--shard 1/2"), 0);
  ASSERT_EQ(bench(file, two, "--shard 2/2"), 0);
  // Merge as a user would: the second shard's logs appended to the first shard's database.
  int status = -1;
  capture("ompl_benchmark_statistics -a -d " + one + "/results.db " + two + "/logs/*.log 2>&1", &status);
  ASSERT_EQ(status, 0);
  const std::string merged = runRows(one + "/results.db");
  EXPECT_EQ(std::count(merged.begin(), merged.end(), '\n'), 8);
  EXPECT_EQ(merged, runRows(whole + "/results.db"));
}

/// Runs of `planner` in results.db with the given OMPL status ("Crash", "Timeout") and no solution.
std::string failedRuns(const std::string& db, const std::string& planner, const std::string& status) {
  return sql(db, "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"
                 " WHERE p.name LIKE '%" + planner + "%' AND r.solved = 0 AND r.status ="
                 " (SELECT value FROM enums WHERE name='status' AND description='" + status + "')");
}

TEST(Bench, AThrowingPlannerIsAFailedRunAndTheSweepFinishes) {
  const std::string out = temp("throws");
  ASSERT_EQ(bench(benchFile("throws", "[E2Coop, Throws]"), out), 0);
  EXPECT_EQ(failedRuns(out + "/results.db", "Throws", "Crash"), "4\n");
  EXPECT_EQ(sql(out + "/results.db",
                "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"
                " WHERE p.name LIKE '%E2Coop%' AND r.solved = 1"),
            "4\n");
}

#if defined(__SANITIZE_ADDRESS__)
#define SKIP_WITHOUT_ISOLATION() \
  GTEST_SKIP() << "sanitizer build: bench flights run in process (framework/src/ompl/benchmark.cpp)"
#else
#define SKIP_WITHOUT_ISOLATION() (void)0
#endif

TEST(Bench, APlannerThatCrashesTheProcessIsACrashedRunAndTheSweepFinishes) {
  SKIP_WITHOUT_ISOLATION();
  const std::string out = temp("segfaults");
  ASSERT_EQ(bench(benchFile("segfaults", "[E2Coop, Segfaults]"), out), 0);
  EXPECT_EQ(failedRuns(out + "/results.db", "Segfaults", "Crash"), "4\n");
  EXPECT_EQ(sql(out + "/results.db",
                "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"
                " WHERE p.name LIKE '%E2Coop%' AND r.solved = 1 AND r.turning_energy > 0"),
            "4\n");
}

TEST(Bench, APlannerThatNeverReturnsIsATimedOutRunAndTheSweepFinishes) {
  SKIP_WITHOUT_ISOLATION();
  const std::string out = temp("hangs");
  // 1 s per run, then 2 s to stop before the flight is killed: 2 points in parallel, ~3 s each.
  ASSERT_EQ(bench(benchFile("hangs", "[Hangs, E2Coop]", "time_limit: 1\n"), out, "--runs 1"), 0);
  EXPECT_EQ(failedRuns(out + "/results.db", "Hangs", "Timeout"), "2\n");
  EXPECT_EQ(sql(out + "/results.db",
                "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"
                " WHERE p.name LIKE '%E2Coop%' AND r.solved = 1"),
            "2\n");
}

TEST(Bench, AnInterruptedRunResumesWithoutRedoingOrDuplicatingPoints) {
  const std::string file = benchFile("resume");
  const std::string out = temp("resume");
  ASSERT_EQ(bench(file, out), 0);
  const auto kept = fs::last_write_time(out + "/logs/resume_0000.log");
  fs::remove(out + "/logs/resume_0001.log");                  // as if interrupted before point 1
  write(out + "/logs/.resume_0001.log.tmp.a1B2c3d4e5F6", "partial");  // and left a partial file
  ASSERT_EQ(bench(file, out), 0);
  EXPECT_EQ(fs::last_write_time(out + "/logs/resume_0000.log"), kept);  // not redone
  EXPECT_TRUE(fs::exists(out + "/logs/resume_0001.log"));
  EXPECT_FALSE(fs::exists(out + "/logs/.resume_0001.log.tmp.a1B2c3d4e5F6"));
  EXPECT_EQ(sql(out + "/results.db", "SELECT COUNT(*) FROM runs"), "8\n");
}

TEST(Bench, CtrlCKeepsEveryFinishedLogCompleteAndTheRunResumes) {
  // Twenty points, one at a time; Ctrl-C (SIGINT to the command's process group, as a terminal
  // sends it) as soon as the first log is there.
  const std::string file = temp("sigint.yaml");
  write(file, "name: sigint\nscenario: " + kSource +
                  "/benchmarks/scenarios/demo_single.yaml\nplanners: [E2Coop, PPSO]\nruns: 2\n"
                  "sweep:\n  obstacles[0].speed: [0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5, 6,"
                  " 6.5, 7, 7.5, 8, 8.5, 9, 9.5]\n");
  const std::string out = temp("sigint");
  const std::string err = temp("sigint.err");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    std::freopen(err.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    ::execl(kBinary.c_str(), kBinary.c_str(), "bench", file.c_str(), "--out", out.c_str(), "--jobs",
            "1", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  const fs::path first = out + "/logs/sigint_0000.log";
  for (int i = 0; i < 6000 && !fs::exists(first); ++i) ::usleep(5000);
  ASSERT_TRUE(fs::exists(first));
  ::kill(-pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream in(err);
  const std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(WEXITSTATUS(status), 130) << message;
  EXPECT_NE(message.find("interrupted with "), std::string::npos) << message;
  EXPECT_NE(message.find("run the same command again to resume"), std::string::npos) << message;

  // Every log left is complete: OMPL's tool reads each into 2 planners x 2 runs.
  std::vector<std::string> logs;
  for (const auto& e : fs::directory_iterator(out + "/logs"))
    if (e.path().extension() == ".log") logs.push_back(e.path().string());
  ASSERT_GE(logs.size(), 1u);
  ASSERT_LT(logs.size(), 20u) << "the sweep finished before the interrupt";
  std::map<std::string, fs::file_time_type> finished;
  for (const auto& log : logs) {
    const std::string db = temp("one.db");
    fs::remove(db);
    capture("ompl_benchmark_statistics " + log + " -d " + db + " >/dev/null 2>&1");
    EXPECT_EQ(sql(db, "SELECT COUNT(*) FROM runs WHERE turning_energy IS NOT NULL"), "4\n") << log;
    finished[log] = fs::last_write_time(log);
  }
  // The same command again finishes the rest and redoes nothing.
  int again = -1;
  capture(kBinary + " bench " + file + " --out " + out + " --jobs 2 2>&1", &again);
  EXPECT_EQ(again, 0);
  for (const auto& [log, when] : finished) EXPECT_EQ(fs::last_write_time(log), when) << log;
  EXPECT_EQ(sql(out + "/results.db", "SELECT COUNT(*) FROM runs"), "80\n");
}

/// The processes descended from `root` (children, grandchildren, ...), from /proc.
std::vector<pid_t> descendants(pid_t root) {
  std::map<pid_t, pid_t> parent;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (state != 'Z') parent[std::stoi(name)] = ppid;
  }
  std::vector<pid_t> out;
  for (const auto& [pid, ppid] : parent) {
    for (pid_t p = ppid; p > 1; p = parent.count(p) ? parent[p] : 0) {
      if (p == root) {
        out.push_back(pid);
        break;
      }
    }
  }
  return out;
}

bool running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
}

TEST(Bench, KillingTheCommandWithSigkillLeavesNoWorkerRunning) {
  // Two workers flying a planner that never returns (30 s limit): the command is killed with
  // SIGKILL, which it cannot catch; its workers and their flights must end with it.
  const std::string file = benchFile("sigkill", "[Hangs]", "time_limit: 30\n");
  const std::string out = temp("sigkill");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    ::setenv("E2COOP_PLUGIN_PATH", kFixtures.c_str(), 1);
    ::execl(kBinary.c_str(), kBinary.c_str(), "bench", file.c_str(), "--out", out.c_str(), "--jobs",
            "2", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for the workers and their flights (a worker forks its flights where isolation is on).
  std::vector<pid_t> workers;
  for (int i = 0; i < 2000 && workers.size() < 2; ++i) {
    ::usleep(5000);
    workers = descendants(pid);
  }
  ASSERT_GE(workers.size(), 2u);
  ::usleep(200000);
  workers = descendants(pid);
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  for (int i = 0; i < 500; ++i) {
    bool any = false;
    for (pid_t w : workers) any = any || running(w);
    if (!any) break;
    ::usleep(10000);
  }
  for (pid_t w : workers) EXPECT_FALSE(running(w)) << "process " << w << " outlived the command";
}

TEST(BenchSpec, MatrixIsTheCartesianProductInFileOrder) {
  const BenchSpec spec = parseBenchSpec(
      "scenario: s.yaml\nplanners: [A]\nsweep:\n  swarm.count: [2, 3]\n  planner.lambda1: [0.1, 0.5, 0.9]\n",
      "b.yaml", "/base");
  EXPECT_EQ(spec.scenario, "/base/s.yaml");
  const auto points = expandMatrix(spec);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[1].values[0].second, "2");
  EXPECT_EQ(points[1].values[1].second, "0.5");
  EXPECT_EQ(points[1].scenarioOverrides(), std::vector<std::string>{"swarm.count=2"});
  EXPECT_EQ(points[1].plannerOverrides()[0].second, 0.5);
  const auto a = shard(points, 1, 2), b = shard(points, 2, 2);
  EXPECT_EQ(a.size() + b.size(), points.size());
  EXPECT_EQ(b.front().index, 1u);
}

TEST(BenchSpec, EveryShippedBenchmarkFileLoadsAndEveryPointIsAValidScenario) {
  // benchmarks/paper/ is what reproduce.sh runs, benchmarks/generalization/ what its run.sh runs,
  // benchmarks/three_d/ the 3-D studies:
  // a file that no longer matches the loaders (a key renamed, a range tightened) fails here rather
  // than in a long sweep.
  int files = 0, generalization = 0;
  std::vector<std::filesystem::path> paths;
  int three_d = 0;
  for (const char* dir : {"/benchmarks/paper", "/benchmarks/generalization", "/benchmarks/three_d"})
    for (const auto& entry : std::filesystem::directory_iterator(kSource + dir))
      if (entry.path().extension() == ".yaml" && entry.path().filename() != "planners.yaml")
        paths.push_back(entry.path());
  for (const auto& path : paths) {
    const std::filesystem::directory_entry entry(path);
    ++files;
    generalization += path.parent_path().filename() == "generalization";
    three_d += path.parent_path().filename() == "three_d";
    SCOPED_TRACE(entry.path().string());
    const BenchSpec spec = loadBenchSpec(entry.path().string());
    const auto config = loadPlannerConfig(spec.config);
    for (const auto& planner : spec.planners) EXPECT_NO_THROW(config.find(planner)) << planner;
    for (const BenchPoint& point : expandMatrix(spec)) {
      std::vector<std::string> overrides = spec.set;
      for (const auto& o : point.scenarioOverrides()) overrides.push_back(o);
      EXPECT_NO_THROW(loadScenario(spec.scenario, overrides)) << point.label();
    }
  }
  EXPECT_GE(files, 11 + 8);
  EXPECT_GE(generalization, 8);  // at least eight encounter families
  EXPECT_GE(three_d, 2);
}

TEST(BenchSpec, BadInputNamesTheFileAndKey) {
  auto message = [](const std::string& yaml) {
    try {
      parseBenchSpec(yaml, "b.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("scenario: s.yaml\nplaners: [A]\n").find("b.yaml: planers: unknown key (did you mean 'planners'?)"), std::string::npos);
  EXPECT_NE(message("planners: [A]\n").find("b.yaml: scenario:"), std::string::npos);
  EXPECT_NE(message("scenario: s.yaml\nplanners: []\n").find("b.yaml: planners:"), std::string::npos);
  EXPECT_NE(message("scenario: s.yaml\nplanners: [A]\nruns: 0\n").find("b.yaml: runs:"), std::string::npos);
  EXPECT_NE(message("scenario: s.yaml\nplanners: [A]\nsweep: {planner.lambda1: [x]}\n").find("sweep.planner.lambda1"), std::string::npos);
  EXPECT_NE(message("scenario: [s\n").find("b.yaml: (yaml):"), std::string::npos);
}

// Issue 15 item 5: a time_limit of 1e300 made every run time out at once; `set:
// {planner.lambda1: abc}` failed every point with exit 1 where `run` gives exit 2. Issue 15 item 4:
// list lengths are capped before anything grows with them.
TEST(BenchSpec, BadValuesAreRefusedAtLoadTime) {
  auto message = [](const std::string& yaml) {
    try {
      parseBenchSpec(yaml, "b.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "scenario: s.yaml\nplanners: [A]\n";
  EXPECT_EQ(message(head + "time_limit: 1e300\n"),
            "b.yaml: time_limit: expected a number of seconds in (0, 86400], got '1e300'");
  EXPECT_EQ(message(head + "time_limit: 0\n"),
            "b.yaml: time_limit: expected a number of seconds in (0, 86400], got '0'");
  EXPECT_EQ(parseBenchSpec(head + "time_limit: 86400\n", "b.yaml").time_limit, 86400.0);
  EXPECT_EQ(message(head + "set: {planner.lambda1: abc}\n"),
            "b.yaml: set.planner.lambda1: expected a number for a planner parameter, got 'abc'");
  EXPECT_EQ(message(head + "set: {planner.lambda1: [1, 2]}\n"),
            "b.yaml: set.planner.lambda1: expected a number for a planner parameter, got '[1, 2]'");
  EXPECT_EQ(parseBenchSpec(head + "set: {planner.lambda1: 0.3, swarm.count: 4}\n", "b.yaml").set,
            (std::vector<std::string>{"planner.lambda1=0.3", "swarm.count=4"}));
  std::string values = "[0";
  for (int i = 1; i < 10001; ++i) values += ", " + std::to_string(i);
  EXPECT_EQ(message(head + "sweep: {swarm.count: " + values + "]}\n"),
            "b.yaml: sweep.swarm.count: expected at most 10000 values, got 10001");
  EXPECT_EQ(message("scenario: s.yaml\nplanners: " + values + "]\n"),
            "b.yaml: planners: expected at most 10000 planners, got 10001");
}

TEST(BenchSpec, LoaderRefusesNonRegularAndOversizedFiles) {
  auto message = [](const std::string& path) {
    try {
      loadBenchSpec(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("/dev/zero"), "/dev/zero: (file): expected a regular file, got a device");
  const std::string fifo = temp("bench_fifo");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message(fifo), fifo + ": (file): expected a regular file, got a FIFO");
  fs::remove(fifo);
  const std::string big = temp("bench_big.yaml");
  write(big, std::string(kMaxInputFileBytes + 1, '#'));
  EXPECT_EQ(message(big), big + ": (file): expected at most 16 MiB, got " +
                              std::to_string(kMaxInputFileBytes + 1) + " bytes");
  fs::remove(big);
  try {
    loadPlannerConfig("/dev/zero");
    ADD_FAILURE() << "accepted /dev/zero";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/dev/zero: (file): expected a regular file, got a device");
  }
}

// Issue 15 item 5: with every run timed out, the table showed 0.0 J and 0.00 m (the mean of no
// values); it shows "-".
TEST(BenchSpec, TableShowsMissingMeansAsDashes) {
  BenchSpec spec;
  spec.name = "t";
  BenchPointResult result;
  omplx::LoggedPlanner e2coop, ppso;
  e2coop.name = "geometric_E2Coop";
  ppso.name = "geometric_PPSO";
  for (auto* p : {&e2coop, &ppso}) {
    p->properties = {"turning_energy REAL", "avoidance_energy REAL", "min_obstacle_distance REAL",
                     "min_uav_distance REAL", "collisions INTEGER"};
    p->runs = {{"", "", "", "", ""}, {"", "", "", "", ""}};
  }
  result.experiment.planners = {e2coop, ppso};
  const std::string table = benchTable(spec, {result});
  EXPECT_EQ(table.find("0.0"), std::string::npos) << table;
  EXPECT_EQ(table.find('%'), std::string::npos) << table;  // no saving against a missing mean
  std::istringstream lines(table);
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("(single point)", 0) != 0) continue;
    ++rows;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    // "(single", "point)", the planner, the runs, five means; no savings.
    ASSERT_EQ(f.size(), 9u) << line;
    for (std::size_t i = 4; i < 9; ++i) EXPECT_EQ(f[i], "-") << line;
  }
  EXPECT_EQ(rows, 2) << table;
}

}  // namespace
}  // namespace e2coop

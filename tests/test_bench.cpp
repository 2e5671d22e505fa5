// `e2coop bench` end to end, CI-sized: a small sweep through OMPL's Benchmark into logs that
// ompl_benchmark_statistics turns into a database with the metric columns; shards merged give the
// rows of one unsharded run; a throwing planner is a failed run and the sweep finishes; an
// interrupted run resumes without redoing or duplicating points.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "e2coop/bench.hpp"
#include "e2coop/errors.hpp"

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

std::string capture(const std::string& command, int* status = nullptr) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int raw = pipe ? ::pclose(pipe) : -1;
  if (status) *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return out;
}

/// A benchmark file over demo_single: E2Coop and PPSO (or `planners`), two speeds, two runs.
std::string benchFile(const std::string& name, const std::string& planners = "[E2Coop, PPSO]") {
  const std::string config = temp(name + "_planners.yaml");
  write(config,
        "plugins: [e2coop_planners, e2coop_baselines, fixture_throwing_planner]\n"
        "planner_configs:\n  E2Coop: {type: e2coop/E2Coop}\n  PPSO: {type: baselines/PPSO}\n"
        "  Throws: {type: fixture/Throws}\n");
  const std::string file = temp(name + ".yaml");
  write(file, "name: " + name + "\nscenario: " + kSource +
                  "/benchmarks/scenarios/demo_single.yaml\nconfig: " + config +
                  "\nplanners: " + planners + "\nruns: 2\nseed: 3\nsweep:\n  obstacles[0].speed: [5, 10]\n");
  return file;
}

int bench(const std::string& file, const std::string& out, const std::string& extra = "") {
  int status = -1;
  capture("E2COOP_PLUGIN_PATH=" + kFixtures + " " + kBinary + " bench " + file + " --out " + out +
              " --jobs 2 " + extra + " 2>&1",
          &status);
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

TEST(Bench, AThrowingPlannerIsAFailedRunAndTheSweepFinishes) {
  const std::string out = temp("throws");
  ASSERT_EQ(bench(benchFile("throws", "[E2Coop, Throws]"), out), 0);
  const std::string crashed = sql(out + "/results.db",
                                  "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"
                                  " WHERE p.name LIKE '%Throws%' AND r.solved = 0 AND r.status ="
                                  " (SELECT value FROM enums WHERE name='status' AND description='Crash')");
  EXPECT_EQ(crashed, "4\n");
  EXPECT_EQ(sql(out + "/results.db",
                "SELECT COUNT(*) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id"
                " WHERE p.name LIKE '%E2Coop%' AND r.solved = 1"),
            "4\n");
}

TEST(Bench, AnInterruptedRunResumesWithoutRedoingOrDuplicatingPoints) {
  const std::string file = benchFile("resume");
  const std::string out = temp("resume");
  ASSERT_EQ(bench(file, out), 0);
  const auto kept = fs::last_write_time(out + "/logs/resume_0000.log");
  fs::remove(out + "/logs/resume_0001.log");                  // as if interrupted before point 1
  write(out + "/logs/resume_0001.log.tmp.12345", "partial");  // and left a partial file
  ASSERT_EQ(bench(file, out), 0);
  EXPECT_EQ(fs::last_write_time(out + "/logs/resume_0000.log"), kept);  // not redone
  EXPECT_TRUE(fs::exists(out + "/logs/resume_0001.log"));
  EXPECT_FALSE(fs::exists(out + "/logs/resume_0001.log.tmp.12345"));
  EXPECT_EQ(sql(out + "/results.db", "SELECT COUNT(*) FROM runs"), "8\n");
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

}  // namespace
}  // namespace e2coop

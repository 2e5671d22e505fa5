// The command `e2coop` as users run it (INTERFACES.md, "The command"): the real binary, its exit
// status, standard output and standard error kept apart, and the files it writes with --out.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "e2coop/bench_runner.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSource = E2COOP_SOURCE_DIR;
const std::string kBinary = std::string(E2COOP_BINARY_DIR) + "/bin/e2coop";
const std::string kDemo = kSource + "/benchmarks/scenarios/demo_single.yaml";
const std::string kFront = kSource + "/benchmarks/scenarios/obstacle_in_front.yaml";

// Every metric key INTERFACES.md promises.
const std::vector<std::string> kMetricKeys = {
    "scenario",         "planner",          "planner_type",         "seed",
    "reached_goal",     "collisions",       "obstacle_violations",  "uav_violations",
    "min_obstacle_distance", "min_uav_distance", "turning_energy", "flight_energy",
    "total_turning",    "path_length",      "flight_time",          "steps",
    "plan_time_mean_us", "plan_time_p99_us", "wall_time_s",         "uavs"};

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// A fresh path under the test temporary directory (nothing is created).
std::string tempPath(const std::string& stem) {
  static int counter = 0;
  return testing::TempDir() + "e2coop_cli_" + std::to_string(::getpid()) + "_" +
         std::to_string(counter++) + "_" + stem;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string writeTemp(const std::string& stem, const std::string& content) {
  const std::string path = tempPath(stem);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

struct Result {
  int status = -1;
  std::string out, err;
};

// Runs the binary from the source directory with `args`, stdout and stderr to separate files.
Result runCli(const std::vector<std::string>& args) {
  const std::string out = tempPath("stdout"), err = tempPath("stderr");
  std::string command = "cd " + quote(kSource) + " && " + quote(kBinary);
  for (const auto& a : args) command += " " + quote(a);
  command += " >" + quote(out) + " 2>" + quote(err) + " </dev/null";
  const int raw = std::system(command.c_str());
  Result r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

std::size_t lineCount(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Replaces the values of the timing fields, which differ from run to run, by a placeholder.
std::string withoutTiming(const std::string& json) {
  static const std::regex timing(
      R"re("(plan_time_mean_us|plan_time_p99_us|wall_time_s)": *(-?[0-9][0-9.eE+-]*|null))re");
  return std::regex_replace(json, timing, "\"$1\": T");
}

long long intField(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": *(-?[0-9]+)"))) return -1;
  return std::stoll(m[1]);
}

bool hasTempLeftovers(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

/// The entries of `dir` but the filesystem's lost+found and the output directory's lock.
std::size_t entryCount(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename() != "lost+found" && e.path().filename() != ".lock";
  return n;
}

// --- successful runs --------------------------------------------------------------------------

TEST(CliRun, JsonIsExactlyOneObjectWithEveryMetric) {
  const Result r = runCli({"run", kDemo, "--planner", "E2Coop", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_GE(r.out.size(), 3u);
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_EQ(r.out.substr(r.out.size() - 2), "}\n");
  EXPECT_EQ(lineCount(r.out), 1u) << r.out;
  for (const auto& key : kMetricKeys) {
    EXPECT_NE(r.out.find("\"" + key + "\": "), std::string::npos) << key << " missing in " << r.out;
  }
  EXPECT_NE(r.out.find("\"planner\": \"E2Coop\""), std::string::npos);
  EXPECT_NE(r.out.find("\"planner_type\": \"e2coop/E2Coop\""), std::string::npos);
  EXPECT_NE(r.out.find("\"scenario\": \"demo_single\""), std::string::npos);
  EXPECT_EQ(intField(r.out, "seed"), 1);  // the default seed
  EXPECT_NE(r.out.find("\"uavs\": ["), std::string::npos);
}

TEST(CliRun, OutWritesEveryFileAtomically) {
  const std::string dir = tempPath("out") + "/nested";  // created, parents too
  const Result r = runCli({"run", kDemo, "--planner", "E2Coop", "--out", dir, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(dir + "/metrics.json"));
  ASSERT_TRUE(fs::is_regular_file(dir + "/trajectory.csv"));
  ASSERT_TRUE(fs::is_regular_file(dir + "/obstacles.csv"));
  EXPECT_FALSE(hasTempLeftovers(dir));

  const std::string metrics = readFile(dir + "/metrics.json");
  ASSERT_FALSE(metrics.empty());
  EXPECT_EQ(metrics.front(), '{');
  EXPECT_EQ(metrics.substr(metrics.size() - 2), "}\n");
  for (const auto& key : kMetricKeys) {
    EXPECT_NE(metrics.find("\"" + key + "\": "), std::string::npos) << key;
  }
  // The same flight as --json printed.
  EXPECT_EQ(withoutTiming(metrics), withoutTiming(r.out));

  const long long steps = intField(metrics, "steps");
  ASSERT_GT(steps, 0);
  const auto trajectory = lines(readFile(dir + "/trajectory.csv"));
  ASSERT_FALSE(trajectory.empty());
  EXPECT_EQ(trajectory[0], "t,uav,x,y,heading,speed,mode");
  const std::size_t members = 5;  // demo_single
  EXPECT_EQ(trajectory.size() - 1, members * static_cast<std::size_t>(steps + 1));
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    ASSERT_EQ(std::count(trajectory[i].begin(), trajectory[i].end(), ','), 6) << trajectory[i];
  }

  const auto obstacles = lines(readFile(dir + "/obstacles.csv"));
  ASSERT_GE(obstacles.size(), 2u);
  EXPECT_EQ(obstacles[0], "t,obstacle,x,y");
  for (std::size_t i = 1; i < obstacles.size(); ++i) {
    ASSERT_EQ(std::count(obstacles[i].begin(), obstacles[i].end(), ','), 3) << obstacles[i];
  }
  fs::remove_all(fs::path(dir).parent_path());
}

TEST(CliRun, SameSeedSameMetrics) {
  const std::string a = tempPath("seed_a"), b = tempPath("seed_b");
  const Result ra = runCli({"run", kDemo, "--planner", "E2Coop", "--seed", "7", "--out", a});
  const Result rb = runCli({"run", kDemo, "--planner", "E2Coop", "--seed", "7", "--out", b});
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  const std::string ma = readFile(a + "/metrics.json"), mb = readFile(b + "/metrics.json");
  ASSERT_FALSE(ma.empty());
  EXPECT_EQ(intField(ma, "seed"), 7);
  EXPECT_EQ(withoutTiming(ma), withoutTiming(mb));
  EXPECT_EQ(readFile(a + "/trajectory.csv"), readFile(b + "/trajectory.csv"));
  EXPECT_EQ(readFile(a + "/obstacles.csv"), readFile(b + "/obstacles.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(CliRun, DifferentSeedsDifferentFlights) {
  const std::string a = tempPath("seed_1"), b = tempPath("seed_2");
  const Result ra = runCli({"run", kFront, "--planner", "E2Coop", "--set", "obstacles[0].speed=5",
                            "--seed", "1", "--out", a});
  const Result rb = runCli({"run", kFront, "--planner", "E2Coop", "--set", "obstacles[0].speed=5",
                            "--seed", "2", "--out", b});
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  const std::string ta = readFile(a + "/trajectory.csv"), tb = readFile(b + "/trajectory.csv");
  ASSERT_FALSE(ta.empty());
  EXPECT_NE(ta, tb);
  // The planner really planned (the flight avoided at some point).
  EXPECT_NE(ta.find(",avoiding"), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(CliPlanners, ListsE2CoopWithLambda1AndItsRange) {
  const Result r = runCli({"planners"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("e2coop/E2Coop"), std::string::npos) << r.out;
  bool found = false;
  for (const auto& line : lines(r.out)) {
    if (line.find("lambda1") != std::string::npos &&
        std::regex_search(line, std::regex(R"(\[0(\.0*)?, 1(\.0*)?\])"))) {
      found = true;
    }
  }
  EXPECT_TRUE(found) << "no lambda1 line with its range [0, 1] in:\n" << r.out;
  EXPECT_NE(r.out.find("planners.yaml"), std::string::npos);  // the configuration it read
}

// --- bad input: exit status 2, one line on stderr naming the file and the key, no outputs -----

// Runs `args` plus --out to a fresh path and checks status 2, a single-line message containing
// every one of `expected`, nothing on stdout and no output directory.
void expectBadInput(std::vector<std::string> args, std::initializer_list<std::string> expected) {
  const std::string out = tempPath("bad_out");
  args.push_back("--out");
  args.push_back(out);
  const Result r = runCli(args);
  EXPECT_EQ(r.status, 2) << "stderr: " << r.err << "stdout: " << r.out;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << r.err;
  for (const auto& e : expected) {
    EXPECT_NE(r.err.find(e), std::string::npos) << "'" << e << "' not in: " << r.err;
  }
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(out)) << out << " was created";
  EXPECT_FALSE(fs::exists(out + "/metrics.json"));
}

std::vector<std::string> runDemo(std::initializer_list<std::string> extra) {
  std::vector<std::string> args = {"run", kDemo, "--planner", "E2Coop"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(CliBadInput, MissingScenarioFile) {
  const std::string missing = tempPath("no_such_scenario.yaml");
  expectBadInput({"run", missing, "--planner", "E2Coop"}, {missing});
}

TEST(CliBadInput, YamlSyntaxError) {
  const std::string file = writeTemp("syntax.yaml", "name: broken\nswarm: {count: 5, speed: [1,\n");
  expectBadInput({"run", file, "--planner", "E2Coop"}, {file});
  fs::remove(file);
}

TEST(CliBadInput, UnknownKeySuggestsNearest) {
  const std::string file = writeTemp("cuont.yaml", "swarm:\n  cuont: 5\n");
  expectBadInput({"run", file, "--planner", "E2Coop"},
                 {file, "swarm.cuont", "did you mean 'count'"});
  fs::remove(file);
}

TEST(CliBadInput, WrongType) {
  const std::string file = writeTemp("type.yaml", "swarm:\n  count: abc\n");
  expectBadInput({"run", file, "--planner", "E2Coop"}, {file, "swarm.count"});
  fs::remove(file);
}

TEST(CliBadInput, NegativeUavRadiusBySet) {
  expectBadInput(runDemo({"--set", "swarm.uav_radius=-1"}), {"swarm.uav_radius"});
}

TEST(CliBadInput, NanSpeedBySet) {
  expectBadInput(runDemo({"--set", "swarm.speed=nan"}), {"swarm.speed"});
}

TEST(CliBadInput, ZeroTimeStep) {
  expectBadInput(runDemo({"--set", "time_step=0"}), {"time_step"});
}

TEST(CliBadInput, ZeroCount) {
  expectBadInput(runDemo({"--set", "swarm.count=0"}), {"swarm.count"});
}

TEST(CliBadInput, DestinationAtStart) {
  const std::string file =
      writeTemp("dest.yaml", "swarm:\n  center: [10, 20]\n  destination: [10, 20]\n");
  expectBadInput({"run", file, "--planner", "E2Coop"}, {file, "swarm.destination"});
  fs::remove(file);
  expectBadInput(runDemo({"--set", "swarm.destination=[0, 0]"}), {"swarm.destination"});
}

TEST(CliBadInput, OverlappingMembers) {
  expectBadInput(runDemo({"--set", "swarm.radius=0.1"}), {"swarm.radius"});
}

TEST(CliBadInput, UnknownPlannerNamesTheConfigFile) {
  expectBadInput({"run", kDemo, "--planner", "Nope"}, {"Nope", "planners.yaml"});
}

TEST(CliBadInput, MisspeltPlannerParameterBySet) {
  expectBadInput(runDemo({"--set", "planner.lamda1=0.3"}),
                 {"lamda1", "did you mean 'lambda1'"});
}

TEST(CliBadInput, OutOfRangePlannerParameterBySet) {
  expectBadInput(runDemo({"--set", "planner.lambda1=2"}), {"lambda1"});
}

TEST(CliBadInput, PlannerConfigWithUnknownParameter) {
  const std::string config = writeTemp(
      "planners_particlez.yaml", "planner_configs: {X: {type: e2coop/E2Coop, particlez: 3}}\n");
  expectBadInput({"run", kDemo, "--planner", "X", "--config", config}, {config, "particlez"});
  fs::remove(config);
}

TEST(CliBadInput, PlannerConfigWithUnknownType) {
  const std::string config =
      writeTemp("planners_nope.yaml", "planner_configs: {X: {type: e2coop/Nope}}\n");
  expectBadInput({"run", kDemo, "--planner", "X", "--config", config}, {config, "e2coop/Nope"});
  fs::remove(config);
}

TEST(CliBadInput, BadSeed) {
  expectBadInput(runDemo({"--seed", "abc"}), {"--seed", "abc"});
  expectBadInput(runDemo({"--seed", "-3"}), {"--seed"});
}

TEST(CliBadInput, UnknownOption) {
  expectBadInput(runDemo({"--frobnicate"}), {"--frobnicate"});
}

// An option where a value was due is a missing value: `--out --json` used to make a directory
// called "--json", `--write-scenario 139 --degraded` a file called "--degraded".
TEST(CliBadInput, AnOptionWhereAValueWasDueIsAMissingValue) {
  expectBadInput(runDemo({"--out", "--json"}),
                 {"run: --out: expected a value after it, got the option '--json'"});
  expectBadInput({"bench", kDemo, "--out", "--jobs", "2"},
                 {"bench: --out: expected a value after it, got the option '--jobs'"});
  expectBadInput({"campaign", "--count", "2", "--planners", "--degraded"},
                 {"campaign: --planners: expected a value after it, got the option '--degraded'"});
  expectBadInput({"campaign", "--write-scenario", "139", "--degraded"},
                 {"campaign: --write-scenario: expected SEED FILE after it"});
  expectBadInput({"campaign", "--write-scenario", "139"},
                 {"campaign: --write-scenario: expected SEED FILE after it"});
  EXPECT_FALSE(fs::exists("--json"));
  EXPECT_FALSE(fs::exists("--degraded"));
}

TEST(CliBadInput, MissingPlanner) {
  expectBadInput({"run", kDemo}, {"--planner"});
}

TEST(CliBadInput, UnreadablePlannerConfig) {
  const std::string config = tempPath("no_such_planners.yaml");
  expectBadInput(runDemo({"--config", config}), {config});
}

// Issue 15 item 4: /dev/zero as a scenario grew until the kernel killed the process, a FIFO
// blocked for ever, a 5 MB unknown key took a minute and was echoed whole.
TEST(CliBadInput, ScenarioThatIsNotARegularFile) {
  expectBadInput({"run", "/dev/zero", "--planner", "E2Coop"},
                 {"/dev/zero: (file): expected a regular file, got a device"});
  const std::string fifo = tempPath("scenario_fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectBadInput({"run", fifo, "--planner", "E2Coop"},
                 {fifo + ": (file): expected a regular file, got a FIFO"});
  fs::remove(fifo);
}

TEST(CliBadInput, HugeUnknownKeyGivesAShortMessage) {
  const std::string file = writeTemp("huge_key.yaml", "? " + std::string(5 << 20, 'k') + "\n: 1\n");
  const std::string out = tempPath("huge_out");
  const Result r = runCli({"run", file, "--planner", "E2Coop", "--out", out});
  EXPECT_EQ(r.status, 2) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_NE(r.err.find(std::string(80, 'k') + "... (5242880 bytes): unknown key"),
            std::string::npos)
      << r.err.substr(0, 500);
  fs::remove(file);
}

// Issue 15 item 5: these passed the loader and failed in flight with exit 1.
TEST(CliBadInput, OutOfRangeSpeedAndCentreBySet) {
  expectBadInput(runDemo({"--set", "swarm.speed=1e308"}), {"--set: swarm.speed: expected"});
  expectBadInput(runDemo({"--set", "swarm.center=[-1e308, 0]"}), {"--set: swarm.center[0]:"});
  expectBadInput(runDemo({"--set", "obstacles[0].speed=1e308"}),
                 {"--set: obstacles[0].speed: expected"});
}

// Issue 15 item 5: --seed 18446744073709551615 wrapped silently; --count was unbounded.
TEST(CliBadInput, CampaignSeedOverflowAndCountCap) {
  expectBadInput({"campaign", "--seed", "18446744073709551615", "--count", "2"},
                 {"campaign: --seed: expected"});
  expectBadInput({"campaign", "--seed", "18446744073709551614", "--count", "3"},
                 {"campaign: --seed: expected"});
  expectBadInput({"campaign", "--count", "10000001"},
                 {"campaign: --count: expected at most 10000000 cases, got 10000001"});
}

// Issue 15 item 5: a text planner value in `set:` failed every point with exit 1; a huge
// time_limit timed every run out.
TEST(CliBadInput, BenchFileValuesCheckedAtLoadTime) {
  const std::string head =
      "scenario: " + kDemo + "\nplanners: [E2Coop]\nruns: 1\n";
  const std::string text = writeTemp("bench_set.yaml", head + "set: {planner.lambda1: abc}\n");
  expectBadInput({"bench", text}, {text + ": set.planner.lambda1: expected a number"});
  const std::string limit = writeTemp("bench_limit.yaml", head + "time_limit: 1e300\n");
  expectBadInput({"bench", limit}, {limit + ": time_limit: expected"});
  fs::remove(text);
  fs::remove(limit);
}

// Found by scripts/probe.sh: a planner value given to bench by --set was not checked at all
// (`--set planner.lambda1=abc` or a misspelt parameter changed nothing and exited 0), and
// `planner.particles=1e9` flew with 1 particle (OMPL reads integer parameters with std::stoi).
// Every planner.* value is checked against the planners that declare it before anything flies.
TEST(CliBadInput, BenchPlannerValuesAreCheckedBeforeAnythingFlies) {
  const std::string head = "scenario: " + kDemo + "\nplanners: [FFPSO, PPSO]\nruns: 1\n";
  const std::string plain = writeTemp("bench_plain.yaml", head);
  expectBadInput({"bench", plain, "--set", "planner.lambda1=abc"},
                 {"--set: planner.lambda1: a finite number, got 'abc'"});
  expectBadInput({"bench", plain, "--set", "planner.particles=1e9"},
                 {"--set: planner.particles: a value planner 'FFPSO' accepts (range [1, 1000], an "
                  "integer), got 1000000000"});
  expectBadInput({"bench", plain, "--set", "planner.particles=2.5"}, {"an integer), got 2.5"});
  expectBadInput({"bench", plain, "--set", "planner.particlez=30"},
                 {"--set: planner.particlez: a parameter of one of the planners benched (did you "
                  "mean 'particles'?)"});
  expectBadInput({"bench", plain, "--set", "swarm.count"}, {"bench: --set: expected KEY=VALUE"});
  const std::string in_file = writeTemp("bench_set_range.yaml", head + "set: {planner.particles: 0}\n");
  expectBadInput({"bench", in_file}, {in_file + ": set.planner.particles: a value planner 'FFPSO'"});
  const std::string sweep =
      writeTemp("bench_sweep_range.yaml", head + "sweep: {planner.particles: [10, 5000]}\n");
  expectBadInput({"bench", sweep}, {sweep + ": sweep.planner.particles: a value planner 'FFPSO'",
                                    "got 5000"});
  for (const auto& f : {plain, in_file, sweep}) fs::remove(f);
}

TEST(CliBadInput, PlannersCommandChecksTheConfig) {
  const std::string config =
      writeTemp("planners_list_nope.yaml", "planner_configs: {X: {type: e2coop/Nope}}\n");
  const Result r = runCli({"planners", "--config", config});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(config), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("e2coop/Nope"), std::string::npos) << r.err;
  fs::remove(config);
}

TEST(CliBadInput, UnknownCommand) {
  const Result r = runCli({"fly"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("fly"), std::string::npos) << r.err;
}

}  // namespace

namespace e2coop {
namespace {

Result runWithPlugins(const std::string& plugins_yaml) {
  const std::string config = writeTemp(
      "planners_plugins.yaml",
      "plugins: " + plugins_yaml + "\nplanner_configs: {E2Coop: {type: e2coop/E2Coop}}\n");
  Result r = runCli({"run", kDemo, "--planner", "E2Coop", "--config", config});
  fs::remove(config);
  return r;
}

TEST(CliPlugins, AModuleThatCannotBeLoadedExitsWithStatus3NamingTheFile) {
  const Result r = runWithPlugins("[no_such_module]");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("no_such_module: module not found"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  const std::string fixture = std::string(E2COOP_BINARY_DIR) + "/tests/plugins/libfixture_old_api.so";
  const Result old = runWithPlugins("[" + fixture + "]");
  EXPECT_EQ(old.status, 3) << old.err;
  EXPECT_NE(old.err.find(fixture), std::string::npos) << old.err;
  EXPECT_NE(old.err.find("API version"), std::string::npos) << old.err;
}

/// `e2coop run` with a planner of the faulty fixture module; --out DIR is `out`.
Result runFaulty(const std::string& type, const std::string& out,
                 const std::vector<std::string>& extra = {}) {
  const std::string fixture = std::string(E2COOP_BINARY_DIR) + "/tests/plugins/libfixture_faulty_planners.so";
  const std::string config =
      writeTemp("planners_faulty.yaml", "plugins: [" + fixture + "]\nplanner_configs: {Faulty: {type: " + type + "}}\n");
  std::vector<std::string> args = {"run", kDemo, "--planner", "Faulty", "--config", config, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  Result r = runCli(args);
  fs::remove(config);
  return r;
}

TEST(CliFaults, APlannerThatCrashesTheProcessEndsRunWithAMessageAndNoOutput) {
  const std::string out = tempPath("segfault_out");
  const Result r = runFaulty("fixture/Segfaults", out);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("e2coop: run: planner 'Faulty' (type fixture/Segfaults, module "
                       "fixture_faulty_planners) crashed while flying"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
  // Not a file, not a temporary: the crashed flight's staged files are removed by the command.
  EXPECT_EQ(entryCount(out), 0u);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliFaults, APlannerThatNeverReturnsIsStoppedAtTheTimeLimit) {
  const std::string out = tempPath("hang_out");
  const Result r = runFaulty("fixture/Hangs", out, {"--time-limit", "0.5"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("did not finish"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("within --time-limit 0.5 s"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  EXPECT_EQ(entryCount(out), 0u);
}

TEST(CliFaults, APlannerThatThrowsEndsRunWithItsMessage) {
  const Result r = runFaulty("fixture/Throws", tempPath("throw_out"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("e2coop: run: planner 'Faulty' (type fixture/Throws, module "
                       "fixture_faulty_planners) failed while flying"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("fixture planner always fails"), std::string::npos) << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
}

TEST(CliFaults, ABadTimeLimitIsBadInput) {
  const Result r = runCli({"run", kDemo, "--planner", "E2Coop", "--time-limit", "-3"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--time-limit: expected a positive number of seconds, got '-3'"),
            std::string::npos)
      << r.err;
}

// --- output errors (issue 15.6) ------------------------------------------------------------------

// Runs the binary through `sh -c` with `prefix` (shell commands before it) and stdout to `out`.
Result runCliShell(const std::string& prefix, const std::vector<std::string>& args,
                   const std::string& out) {
  const std::string err = tempPath("stderr");
  std::string inner = prefix + "cd " + quote(kSource) + " && exec " + quote(kBinary);
  for (const auto& a : args) inner += " " + quote(a);
  inner += " >" + quote(out) + " 2>" + quote(err) + " </dev/null";
  const int raw = std::system(("sh -c " + quote(inner)).c_str());
  Result r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.err = readFile(err);
  fs::remove(err);
  return r;
}

TEST(CliOutput, AFullStandardOutputIsAFailureWithAOneLineMessage) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", kDemo, "--planner", "E2Coop", "--json"},
        std::vector<std::string>{"run", kDemo, "--planner", "E2Coop"},
        std::vector<std::string>{"planners"}, std::vector<std::string>{"--version"},
        std::vector<std::string>{"--help"}}) {
    const Result r = runCliShell("", args, "/dev/full");
    EXPECT_EQ(r.status, 1) << args[0] << ": " << r.err;
    std::size_t ours = 0;
    for (const auto& line : lines(r.err)) ours += line.rfind("e2coop:", 0) == 0;
    EXPECT_EQ(ours, 1u) << r.err;
    EXPECT_NE(r.err.find("cannot write to standard output"), std::string::npos) << r.err;
  }
}

TEST(CliVectorPath, AnUnknownVectorPathIsRefusedBeforeAnyWork) {
  const std::string out = tempPath("vector_path_out");
  const Result r = runCliShell("export E2COOP_VECTOR_PATH=avx9; ",
                               {"bench", kSource + "/benchmarks/paper/fig16_front.yaml", "--out", out},
                               "/dev/null");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err, "e2coop: E2COOP_VECTOR_PATH: unknown path 'avx9' (expected baseline or avx2)\n");
  EXPECT_FALSE(fs::exists(out));
  // The baseline path is always there, and flies the same flight as the default.
  const std::string a = tempPath("vector_path_a"), b = tempPath("vector_path_b");
  EXPECT_EQ(runCliShell("export E2COOP_VECTOR_PATH=baseline; ",
                        {"run", kFront, "--planner", "E2Coop", "--out", a}, "/dev/null").status, 0);
  EXPECT_EQ(runCli({"run", kFront, "--planner", "E2Coop", "--out", b}).status, 0);
  EXPECT_EQ(readFile(a + "/trajectory.csv"), readFile(b + "/trajectory.csv"));
  EXPECT_FALSE(readFile(a + "/trajectory.csv").empty());
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(CliOutput, AnOutThatIsAFileIsBadOutputBeforeFlying) {
  const std::string file = writeTemp("a_file", "not a directory\n");
  for (const std::string& out : {file, file + "/sub"}) {
    const Result r = runCli({"run", kDemo, "--planner", "E2Coop", "--out", out});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err, "e2coop: run: --out " + out + ": cannot create directory " + out +
                         ": Not a directory\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_EQ(readFile(file), "not a directory\n");
  fs::remove(file);
}


// A full disk while the flight's files are written leaves none of them (nor a temporary): a small
// tmpfs that holds trajectory.csv but not the rest, or, where no tmpfs can be mounted, a file size
// limit.
TEST(CliOutput, AFullDiskLeavesNoFlightFileBehind) {
  const std::string reference = tempPath("full_reference");
  ASSERT_EQ(runCli({"run", kDemo, "--planner", "E2Coop", "--out", reference}).status, 0);
  const auto pages = [](std::uintmax_t bytes) { return (bytes + 4095) / 4096; };
  const std::uintmax_t trajectory = pages(fs::file_size(reference + "/trajectory.csv"));
  fs::remove_all(reference);

  const std::string mount = tempPath("tmpfs");
  fs::create_directories(mount);
  const std::string size = std::to_string((trajectory + 1) * 4096);
  const bool mounted =
      std::system(("mount -t tmpfs -o size=" + size + " tmpfs " + quote(mount) + " 2>/dev/null")
                      .c_str()) == 0;
  for (const bool field : {false, true}) {
    const std::string out = mount + (field ? "/with_field" : "/plain");
    std::vector<std::string> args = {"run", kDemo, "--planner", "E2Coop", "--out", out};
    if (field) args.insert(args.end(), {"--field-at", "1"});
    const Result r = runCliShell(mounted ? "" : "trap '' XFSZ; ulimit -f 8; ", args, "/dev/null");
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("e2coop: run: --out " + out + ": cannot write " + out + "/"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("nothing was written"), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    ASSERT_TRUE(fs::is_directory(out));
    EXPECT_EQ(entryCount(out), 0u) << "files left in " << out;
  }
  if (mounted) std::system(("umount " + quote(mount)).c_str());
  fs::remove_all(mount);
}

/// Starts `e2coop run` on a flight that never ends (20 members, a destination 1000 km away) with
/// --out `out` and stderr to `err`, and waits until its staged trajectory has passed 4 MiB on disk
/// (about a million samples). Returns the command's pid and the staged file's size.
std::pair<pid_t, std::uintmax_t> startLongFlight(const std::string& out, const std::string& err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::execl(kBinary.c_str(), kBinary.c_str(), "run", kFront.c_str(), "--planner", "FFPSO",
            "--set", "swarm.count=20", "--set", "swarm.destination=[1000000,0]", "--set",
            "max_time=200000", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::uintmax_t staged = 0;
  for (int k = 0; pid > 0 && k < 1200 && staged < (4u << 20); ++k) {
    ::usleep(50000);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec))
      if (e.path().filename().string().rfind(".trajectory.csv.tmp.", 0) == 0)
        staged = std::max(staged, e.file_size(ec));
  }
  return {pid, staged};
}

// A long flight's samples go to disk while it flies (issue 15.4: they were all kept in memory,
// 1.3 GB after 20 s of this flight), and an interrupt leaves neither a file nor a temporary.
TEST(CliOutput, ALongFlightStreamsItsSamplesToDiskAndAnInterruptLeavesNothing) {
  const std::string out = tempPath("long_flight");
  const std::string err = tempPath("long_flight_stderr");
  const auto [pid, staged] = startLongFlight(out, err);
  ASSERT_GT(pid, 0);
  EXPECT_GE(staged, std::uintmax_t(4u << 20)) << "no staged trajectory grew in " << out;
  EXPECT_FALSE(fs::exists(out + "/trajectory.csv"));
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << readFile(err);
  EXPECT_EQ(entryCount(out), 0u) << "files left in " << out;
  fs::remove_all(out);
  fs::remove(err);
}

// kill -9 of the command: its flight dies with it (no orphan keeps writing), and the staged files it
// left are hidden temporaries that the next run into the directory removes before it flies.
TEST(CliOutput, AKilledRunLeavesOnlyHiddenTemporariesThatTheNextRunRemoves) {
  const std::string out = tempPath("killed_flight");
  const std::string err = tempPath("killed_flight_stderr");
  const auto [pid, staged] = startLongFlight(out, err);
  ASSERT_GT(pid, 0);
  ASSERT_GE(staged, std::uintmax_t(4u << 20)) << "no staged trajectory grew in " << out;
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  // The flight's process (a child of the killed one) stops with it: the staged file stops growing.
  std::uintmax_t before = 0, after = 0;
  auto stagedSize = [&] {
    std::uintmax_t size = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec))
      if (e.path().filename().string().rfind(".trajectory.csv.tmp.", 0) == 0)
        size += e.file_size(ec);
    return size;
  };
  ::usleep(300000);
  before = stagedSize();
  ::usleep(700000);
  after = stagedSize();
  EXPECT_EQ(before, after) << "the flight went on writing after its command was killed";
  EXPECT_FALSE(fs::exists(out + "/trajectory.csv"));
  EXPECT_FALSE(fs::exists(out + "/metrics.json"));
  // Only hidden temporaries (and the lock) are left; the next run cleans them and writes its own.
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == ".lock" || name.find(".tmp.") != std::string::npos) << name;
  }
  const Result r = runCli({"run", kDemo, "--planner", "FFPSO", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(hasTempLeftovers(out));
  EXPECT_EQ(entryCount(out), 5u);  // metrics.json, trajectory.csv, obstacles.csv, viewer.json, flight.html
  fs::remove_all(out);
  fs::remove(err);
}

// Found by scripts/probe.sh: a bench whose point logs did not fit on the disk exited 1 with no
// e2coop: line (only a note that the sweep goes on) and printed an empty table naming a results.db
// that was never written.
TEST(CliOutput, ABenchOnAFullDiskSaysSoInOneLineAndWritesNoEmptyResults) {
  const std::string mount = tempPath("bench_tmpfs");
  fs::create_directories(mount);
  if (std::system(("mount -t tmpfs -o size=8k tmpfs " + quote(mount) + " 2>/dev/null").c_str()) != 0) {
    fs::remove_all(mount);
    GTEST_SKIP() << "no tmpfs can be mounted here (not root)";
  }
  const std::string file = writeTemp("bench_full.yaml", "name: full\nscenario: " + kFront +
                                                            "\nplanners: [FFPSO]\nruns: 1\n");
  const std::string out = mount + "/out";
  const Result r = runCli({"bench", file, "--out", out, "--jobs", "1"});
  EXPECT_EQ(r.status, 1) << r.err;
  std::size_t ours = 0;
  for (const auto& line : lines(r.err)) ours += line.rfind("e2coop:", 0) == 0;
  EXPECT_EQ(ours, 1u) << r.err;
  EXPECT_NE(r.err.find("e2coop: bench: none of the 1 matrix points finished"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;  // the point's note
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(out + "/summary.csv"));
  EXPECT_FALSE(fs::exists(out + "/results.db"));
  EXPECT_FALSE(hasTempLeftovers(out));
  EXPECT_FALSE(hasTempLeftovers(out + "/logs"));
  std::system(("umount " + quote(mount)).c_str());
  fs::remove_all(mount);
  fs::remove(file);
}

// Issue 15 item 4: the --field-at grid grew with the scene's height (two members 100 km apart, one
// north of the other, wrote a 464 MB CSV); it is at most 241 points along the longer side.
TEST(CliOutput, TheFieldGridIsBoundedHoweverFarApartTheMembersAre) {
  const std::string scenario = writeTemp(
      "tall.yaml",
      "max_time: 2\nswarm: {formation: members, members: [[0, 0], [0, 100000]], destination: [400, 0]}\n");
  const std::string out = tempPath("tall_out");
  const Result r = runCli({"run", scenario, "--planner", "FFPSO", "--field-at", "1", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  std::set<std::string> xs, ys;
  std::ifstream csv(out + "/field_1.0.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "x,y,phi");
  std::size_t points = 0;
  while (std::getline(csv, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    xs.insert(line.substr(0, a));
    ys.insert(line.substr(a + 1, b - a - 1));
    ++points;
  }
  EXPECT_EQ(ys.size(), 241u);  // the longer side: 240 intervals
  EXPECT_LE(xs.size(), 241u);
  EXPECT_EQ(points, xs.size() * ys.size());
  fs::remove_all(out);
  fs::remove(scenario);
}

TEST(CliRun, VersionIsTheFrameworkVersion) {
  const Result r = runCli({"--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "e2coop " + std::string(e2coop::frameworkVersion()) + "\n");
}

TEST(CliPlugins, NamedModulesAreLoaded) {
  const Result r = runWithPlugins("[e2coop_planners]");
  EXPECT_EQ(r.status, 0) << r.err;
}

}  // namespace
}  // namespace e2coop

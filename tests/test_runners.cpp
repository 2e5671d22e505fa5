// The bench and campaign runners of the library (bench_runner.hpp, campaign_runner.hpp), in
// process, with fixture planners in a local registry: a sweep resumes and refuses another
// experiment's directory; a stopped sweep keeps its finished logs; an interrupted campaign keeps
// its finished cases and resumes to the records of an uninterrupted one; a crashing planner is a
// recorded failure of its case.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "e2coop/bench_runner.hpp"
#include "e2coop/campaign_runner.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/files.hpp"
#include "e2coop/local_planner.hpp"
#include "e2coop/planner_config.hpp"
#include "e2coop/registry.hpp"

namespace e2coop {
namespace {
namespace fs = std::filesystem;

const std::string kSource = E2COOP_SOURCE_DIR;

/// Flies the shared guidance's arcs (plans nothing) or, as "Crash", crashes its process.
class Fixture final : public LocalPlanner {
 public:
  explicit Fixture(bool crash, double default_gain = 1.0)
      : crash_(crash), specs_{{"gain", default_gain, 0.0, 2.0, false, "unused"}} {}
  const std::vector<ParamSpec>& paramSpecs() const override { return specs_; }
  void setParam(const std::string& name, double value) override {
    if (name != "gain") throw std::invalid_argument("unknown parameter '" + name + "'");
    checkParamValue(paramSpecs()[0], value);
    gain_ = value;
  }
  double getParam(const std::string&) const override { return gain_; }
  void reset(const PlanningContext&, std::uint64_t) override {
    if (crash_) std::raise(SIGSEGV);
  }
  void plan(const SwarmView&, std::vector<Arc>&) override {}

 private:
  bool crash_;
  std::vector<ParamSpec> specs_;
  double gain_ = 1.0;
};

const PlannerRegistry& localRegistry() {
  static const PlannerRegistry r = [] {
    PlannerRegistry reg;
    reg.add({"local/Straight", "the guidance's arcs", "test", [] { return std::make_unique<Fixture>(false); }, {}});
    reg.add({"local/Crash", "crashes", "test", [] { return std::make_unique<Fixture>(true); }, {}});
    return reg;
  }();
  return r;
}

const PlannerConfig& config() {
  static const PlannerConfig c = parsePlannerConfig(
      "planner_configs:\n  Straight: {type: local/Straight}\n  Crash: {type: local/Crash}\n",
      "local.yaml");
  return c;
}

std::string temp(const std::string& name) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("e2coop_runners_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

BenchSpec spec(int runs = 1) {
  return parseBenchSpec("name: local\nscenario: " + kSource +
                            "/benchmarks/scenarios/demo_single.yaml\nplanners: [Straight]\nruns: " +
                            std::to_string(runs) + "\nsweep:\n  obstacles[0].speed: [2, 4, 6]\n",
                        "local_bench.yaml");
}

TEST(BenchRunner, RunsTheMatrixWithALocalRegistryAndResumes) {
  BenchRunOptions o;
  o.out = temp("bench");
  o.jobs = 2;
  std::size_t calls = 0;
  o.on_progress = [&](std::size_t, std::size_t) { ++calls; };
  const BenchRunResult r = runBench(spec(), config(), localRegistry(), o);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.failures, 0);
  EXPECT_EQ(r.points, 3u);
  ASSERT_EQ(r.results.size(), 3u);
  EXPECT_EQ(calls, 4u);  // once at the start, once per point
  EXPECT_TRUE(fs::exists(r.database));
  const std::string csv = readFile(r.summary);
  EXPECT_NE(csv.find("turning_energy_mean"), std::string::npos);
  EXPECT_EQ(r.results[0].experiment.planners.at(0).runs.size(), 1u);

  const BenchRunResult again = runBench(spec(), config(), localRegistry(), o);
  EXPECT_EQ(again.resumed, 3u);
  EXPECT_EQ(readFile(again.summary), csv);
  EXPECT_THROW(runBench(spec(2), config(), localRegistry(), o), InputError);
}

/// A registry whose local/Straight declares another default for its parameter.
const PlannerRegistry& otherDefaultRegistry() {
  static const PlannerRegistry r = [] {
    PlannerRegistry reg;
    reg.add({"local/Straight", "the guidance's arcs", "test",
             [] { return std::make_unique<Fixture>(false, 1.5); }, {}});
    return reg;
  }();
  return r;
}

const PlannerConfig& twoConfig() {
  static const PlannerConfig c = parsePlannerConfig(
      "planner_configs:\n  Straight: {type: local/Straight}\n"
      "  Other: {type: local/Straight, gain: 0.5}\n",
      "two.yaml");
  return c;
}

BenchSpec specFor(const std::string& scenario, const std::string& planner) {
  return parseBenchSpec("name: local\nscenario: " + scenario + "\nplanners: [" + planner +
                            "]\nruns: 1\nsweep:\n  obstacles[0].speed: [2]\n",
                        "local_bench.yaml");
}

// Issue 15.1: an output directory holds the results of exactly one experiment, identified by a
// hash of everything that decides them; another planner, another parameter default or another
// scenario file is another experiment.
TEST(BenchRunner, ARerunWithAnotherPlannerIsRefusedNamingTheDirectory) {
  const std::string scenario = kSource + "/benchmarks/scenarios/demo_single.yaml";
  BenchRunOptions o;
  o.out = temp("bench_identity");
  const BenchRunResult first = runBench(specFor(scenario, "Straight"), twoConfig(), localRegistry(), o);
  ASSERT_EQ(first.results.size(), 1u);
  const std::string stamp = readFile(o.out + "/logs/experiment.txt");
  EXPECT_EQ(stamp.rfind("identity fnv1a64:", 0), 0u) << stamp;
  EXPECT_NE(stamp.find("planner Straight type local/Straight module test gain="), std::string::npos)
      << stamp;
  try {
    runBench(specFor(scenario, "Other"), twoConfig(), localRegistry(), o);
    ADD_FAILURE() << "another planner was taken as a resume";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(o.out), std::string::npos) << e.what();
  }
  // The same configuration of a type whose declared default changed.
  EXPECT_THROW(runBench(specFor(scenario, "Straight"), twoConfig(), otherDefaultRegistry(), o),
               InputError);
  // The same experiment resumes.
  EXPECT_EQ(runBench(specFor(scenario, "Straight"), twoConfig(), localRegistry(), o).resumed, 1u);
}

TEST(BenchRunner, AnEmptyScenarioFileStillGivesACompleteIdentity) {
  const std::string dir = temp("bench_empty_scenario");
  fs::create_directories(dir);
  const std::string empty = dir + "/empty.yaml";
  std::ofstream(empty).close();
  const ExperimentIdentity a = benchIdentity(specFor(empty, "Straight"), twoConfig(), localRegistry());
  const ExperimentIdentity b = benchIdentity(specFor(empty, "Other"), twoConfig(), localRegistry());
  EXPECT_NE(a.hash, b.hash);
  EXPECT_NE(a.description.find("scenario " + empty + " (0 bytes"), std::string::npos) << a.description;
  EXPECT_NE(a.description.find("sweep obstacles[0].speed 2\n"), std::string::npos) << a.description;
  EXPECT_NE(a.description.find("planner Straight "), std::string::npos) << a.description;
  EXPECT_NE(a.description.find("e2coop " + std::string(frameworkVersion())), std::string::npos);
  // A byte more in the scenario file is another experiment.
  std::ofstream(empty) << "\n";
  EXPECT_NE(benchIdentity(specFor(empty, "Straight"), twoConfig(), localRegistry()).hash, a.hash);
}

/// Whether `dir`/.lock can be locked now (and unlocks it).
bool lockIsFree(const std::string& dir) {
  try {
    const DirectoryLock lock(dir, "test");
    return true;
  } catch (const InputError&) {
    return false;
  }
}

// Issue 15.2: a second bench into a directory that a running bench holds is refused with a
// message naming it; once the first has finished the directory is free again.
TEST(BenchRunner, ASecondBenchIntoALockedDirectoryIsRefused) {
  BenchRunOptions o;
  o.out = temp("bench_lock");
  bool refused = false;
  std::string message;
  o.on_progress = [&](std::size_t, std::size_t) {
    if (!message.empty() || refused) return;
    BenchRunOptions second;
    second.out = o.out;
    try {
      runBench(spec(), config(), localRegistry(), second);
    } catch (const InputError& e) {
      refused = true;
      message = e.what();
    }
  };
  const BenchRunResult r = runBench(spec(), config(), localRegistry(), o);
  EXPECT_TRUE(refused);
  EXPECT_NE(message.find(o.out), std::string::npos) << message;
  EXPECT_NE(message.find("another e2coop command is using"), std::string::npos) << message;
  EXPECT_EQ(r.results.size(), 3u);
  EXPECT_TRUE(lockIsFree(o.out));
  // Another run's temporary (as if it were writing now) is left alone while it holds the lock.
  const std::string in_flight = r.logs + "/.local_x.log.tmp.abcdef";
  std::ofstream(in_flight) << "partial";
  {
    const DirectoryLock held(o.out, "test");  // taken by hand: refused too
    EXPECT_THROW(runBench(spec(), config(), localRegistry(), o), InputError);
    EXPECT_TRUE(fs::exists(in_flight));
    CampaignRunOptions c;
    c.count = 1;
    c.planners = {"Straight"};
    c.out = o.out;
    EXPECT_THROW(runCampaign(c, config(), localRegistry()), InputError);
  }
  EXPECT_EQ(runBench(spec(), config(), localRegistry(), o).resumed, 3u);
  EXPECT_FALSE(fs::exists(in_flight));  // a leftover, once the directory is ours
  for (const auto& e : fs::directory_iterator(o.out))  // results.db's scratch is gone
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(BenchRunner, AStoppedSweepKeepsItsFinishedLogsAndTheSameCallFinishesIt) {
  BenchRunOptions o;
  o.out = temp("bench_stop");
  o.jobs = 1;
  std::size_t done = 0;
  o.on_progress = [&](std::size_t d, std::size_t) { done = d; };
  o.stop = [&] { return done >= 1; };
  const BenchRunResult r = runBench(spec(), config(), localRegistry(), o);
  EXPECT_TRUE(r.interrupted);
  std::size_t logs = 0;
  for (const auto& e : fs::directory_iterator(r.logs)) logs += e.path().extension() == ".log";
  EXPECT_EQ(logs, 1u);
  o.stop = [] { return false; };
  const BenchRunResult rest = runBench(spec(), config(), localRegistry(), o);
  EXPECT_EQ(rest.resumed, 1u);
  EXPECT_EQ(rest.results.size(), 3u);
}

// Issue 18: the shards of one sweep share a directory (--no-merge), and the merge gives the
// results of one unsharded run; a merge with a point missing is refused, naming it.
TEST(BenchRunner, ShardsSharingADirectoryMergeToTheResultsOfOneRun) {
  BenchRunOptions whole;
  whole.out = temp("bench_whole");
  const BenchRunResult reference = runBench(spec(), config(), localRegistry(), whole);
  ASSERT_EQ(reference.results.size(), 3u);

  BenchRunOptions o;
  o.out = temp("bench_shards");
  o.merge = false;
  o.shard_n = 2;
  for (int k = 1; k <= 2; ++k) {
    o.shard_k = k;
    const BenchRunResult r = runBench(spec(), config(), localRegistry(), o);
    EXPECT_EQ(r.results.size(), k == 1 ? 2u : 1u);
    EXPECT_TRUE(r.database.empty());
    EXPECT_FALSE(fs::exists(o.out + "/results.db"));
    EXPECT_FALSE(fs::exists(o.out + "/summary.csv"));
  }
  const BenchRunResult merged = mergeBench(spec(), config(), localRegistry(), o);
  ASSERT_EQ(merged.results.size(), 3u);
  EXPECT_TRUE(fs::exists(merged.database));
  // summary.csv holds OMPL's wall-clock `time` and the timing metrics: compare the flights.
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& a = reference.results[i].experiment.planners.at(0);
    const auto& b = merged.results[i].experiment.planners.at(0);
    EXPECT_EQ(a.values("turning_energy REAL"), b.values("turning_energy REAL"));
    EXPECT_EQ(a.values("min_obstacle_distance REAL"), b.values("min_obstacle_distance REAL"));
    EXPECT_EQ(a.values("steps INTEGER"), b.values("steps INTEGER"));
  }

  const BenchPoint lost = expandMatrix(spec())[1];
  fs::remove(benchLogPath(merged.logs, spec(), lost));
  try {
    mergeBench(spec(), config(), localRegistry(), o);
    ADD_FAILURE() << "merged with a log missing";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1 of 3 are missing (0001)"), std::string::npos) << what;
    EXPECT_NE(what.find("--out " + o.out), std::string::npos) << what;
  }
  // A point its shard recorded as failed (as a shard does when the point's worker crashed or
  // timed out) is a failed point of the merged results, as in a run without shards.
  {
    std::ofstream(benchFailurePath(merged.logs, spec(), lost)) << "killed by signal 9\n";
  }
  std::vector<std::string> notes;
  BenchRunOptions with_notes = o;
  with_notes.on_note = [&](const std::string& note) { notes.push_back(note); };
  const BenchRunResult partial = mergeBench(spec(), config(), localRegistry(), with_notes);
  EXPECT_EQ(partial.failures, 1);
  EXPECT_EQ(partial.results.size(), 2u);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "matrix point 0001 failed in its shard (killed by signal 9); it is not in "
                      "the results");
  // Run again, the shard flies the point and its record goes.
  o.shard_k = 2;
  runBench(spec(), config(), localRegistry(), o);
  EXPECT_TRUE(fs::exists(benchLogPath(merged.logs, spec(), lost)));
  EXPECT_FALSE(fs::exists(benchFailurePath(merged.logs, spec(), lost)));
  EXPECT_EQ(mergeBench(spec(), config(), localRegistry(), o).failures, 0);
}

TEST(BenchRunner, AShardRunsBesideAnotherShardButNotBesideItselfOrAnUnshardedRun) {
  BenchRunOptions o;
  o.out = temp("bench_lock");
  o.merge = false;
  o.shard_n = 2;
  o.shard_k = 1;
  {
    const DirectoryLock other(o.out, "bench", "shard-2-of-2");  // another shard is running
    EXPECT_EQ(runBench(spec(), config(), localRegistry(), o).results.size(), 2u);
  }
  {
    const DirectoryLock same(o.out, "bench", "shard-1-of-2");
    EXPECT_THROW(runBench(spec(), config(), localRegistry(), o), InputError);
  }
  {
    const DirectoryLock whole(o.out, "bench");  // an unsharded run or a merge
    EXPECT_THROW(runBench(spec(), config(), localRegistry(), o), InputError);
  }
  {
    const DirectoryLock shard(o.out, "bench", "shard-2-of-2");
    EXPECT_THROW(mergeBench(spec(), config(), localRegistry(), o), InputError);
  }
}

CampaignRunOptions campaign(const std::string& out, std::vector<std::string> planners) {
  CampaignRunOptions o;
  o.count = 4;
  o.seed = 11;
  o.planners = std::move(planners);
  o.jobs = 1;
  o.out = out;
  return o;
}

TEST(CampaignRunner, AnInterruptedCampaignKeepsItsCasesAndResumesToTheSameRecords) {
  const std::string whole = temp("campaign_whole");
  const CampaignResult reference = runCampaign(campaign(whole, {"Straight"}), config(), localRegistry());
  ASSERT_FALSE(reference.interrupted);

  const std::string out = temp("campaign_cut");
  CampaignRunOptions o = campaign(out, {"Straight"});
  std::size_t done = 0;
  o.on_progress = [&](std::size_t d, std::size_t) { done = d; };
  o.stop = [&] { return done >= 2; };
  const CampaignResult cut = runCampaign(o, config(), localRegistry());
  ASSERT_TRUE(cut.interrupted);
  EXPECT_FALSE(fs::exists(out + "/cases.csv"));
  std::istringstream journal(readFile(out + "/journal.txt"));
  std::size_t lines = 0;
  for (std::string line; std::getline(journal, line);) ++lines;
  EXPECT_EQ(lines, 2u);

  o.stop = [] { return false; };
  const CampaignResult resumed = runCampaign(o, config(), localRegistry());
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.resumed, 2u);
  EXPECT_EQ(readFile(out + "/cases.csv"), readFile(whole + "/cases.csv"));
  // Another campaign into the same directory is refused before anything flies.
  CampaignRunOptions other = campaign(out, {"Straight"});
  other.count = 5;
  EXPECT_THROW(runCampaign(other, config(), localRegistry()), InputError);
}

// Issue 18: a campaign's shards journal side by side into one directory; the merge writes the
// cases.csv of one unsharded campaign, and refuses while a flight is missing.
TEST(CampaignRunner, ShardsJournalSideBySideAndMergeToTheCasesOfOneCampaign) {
  const std::string whole = temp("campaign_whole_for_shards");
  ASSERT_FALSE(runCampaign(campaign(whole, {"Straight"}), config(), localRegistry()).interrupted);

  const std::string out = temp("campaign_shards");
  CampaignRunOptions o = campaign(out, {"Straight"});
  o.merge = false;
  o.shard_n = 3;
  for (int k = 1; k <= 3; ++k) {
    o.shard_k = k;
    const CampaignResult r = runCampaign(o, config(), localRegistry());
    EXPECT_EQ(r.flights, k == 1 ? 2u : 1u);  // cases 0 and 3; 1; 2
    EXPECT_TRUE(fs::exists(out + "/journal.shard-" + std::to_string(k) + "-of-3.txt"));
    EXPECT_FALSE(fs::exists(out + "/cases.csv"));
  }
  CampaignRunOptions merge = campaign(out, {"Straight"});
  merge.merge_only = true;
  const CampaignResult merged = runCampaign(merge, config(), localRegistry());
  EXPECT_TRUE(merged.merged);
  EXPECT_EQ(readFile(out + "/cases.csv"), readFile(whole + "/cases.csv"));
  EXPECT_NE(readFile(out + "/report.md").find("merged from the shards' journals"), std::string::npos);

  // A later unsharded run of the same campaign there resumes from the shards' journals.
  const CampaignResult resumed = runCampaign(campaign(out, {"Straight"}), config(), localRegistry());
  EXPECT_EQ(resumed.resumed, 4u);

  fs::remove(out + "/journal.shard-2-of-3.txt");
  fs::remove(out + "/journal.txt");
  try {
    runCampaign(merge, config(), localRegistry());
    ADD_FAILURE() << "merged with a flight missing";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("1 of 4 are missing (the first: seed 12)"),
              std::string::npos)
        << e.what();
  }
}

TEST(CampaignRunner, ACrashingPlannerIsARecordedFailureOfItsCase) {
  CampaignRunOptions o = campaign("", {"Crash", "Straight"});
  o.count = 2;
  const CampaignResult r = runCampaign(o, config(), localRegistry());
  ASSERT_EQ(r.cases.at("Crash").size(), 2u);
  for (const auto& c : r.cases.at("Crash")) {
    EXPECT_FALSE(c.completed);
    EXPECT_TRUE(c.failed());
    EXPECT_NE(c.error.find("signal"), std::string::npos) << c.error;
  }
  for (const auto& c : r.cases.at("Straight")) EXPECT_TRUE(c.completed) << c.error;
  EXPECT_NE(campaignReport(o, r).find("not completed (signal"), std::string::npos);
}

}  // namespace
}  // namespace e2coop

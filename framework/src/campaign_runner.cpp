#include "e2coop/campaign_runner.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "e2coop/bench_runner.hpp"
#include "e2coop/errors.hpp"
#include "e2coop/exec/process_pool.hpp"
#include "e2coop/files.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

std::string real(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string shortReal(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
std::string minutes(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

/// Everything that decides the campaign's records, for the resume check: the cases (seeds,
/// count, sensing), the per-flight time limit, the planners' configurations with their types'
/// declared parameters, and the framework's version (the case generator is its code).
ExperimentIdentity campaignIdentity(const CampaignRunOptions& o,
                                    const std::vector<std::string>& planners,
                                    const PlannerConfig& config, const PlannerRegistry& registry) {
  std::string description = "e2coop " + std::string(frameworkVersion()) + "\ncampaign seeds " +
                            std::to_string(o.seed) + " count " + std::to_string(o.count) +
                            (o.degraded ? " degraded" : "") + (o.three_d ? " 3-D" : "") +
                            " case_time_limit " +
                            real(o.case_time_limit_s) + "\n";
  for (const auto& name : planners)
    description += "planner " + plannerIdentity(config, name, registry) + "\n";
  return {"fnv1a64:" + hex64(fnv1a64(description)), description};
}

/// A journal line: "planner\tseed\tcompleted\tnon_finite\terror\tmetrics" (metrics: encodeMetrics).
std::string journalLine(const CaseRecord& r) {
  std::string error = r.error;
  for (char& c : error)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return r.planner + "\t" + std::to_string(r.seed) + "\t" + (r.completed ? "1" : "0") + "\t" +
         (r.non_finite ? "1" : "0") + "\t" + error + "\t" +
         (r.completed ? encodeMetrics(r.metrics) : "") + "\n";
}

/// Parses a journal line; false for one that is not complete (an interrupted write).
bool parseJournalLine(const std::string& line, CaseRecord& r) {
  std::vector<std::string> f;
  std::size_t from = 0;
  for (std::size_t tab; (tab = line.find('\t', from)) != std::string::npos; from = tab + 1)
    f.push_back(line.substr(from, tab - from));
  f.push_back(line.substr(from));
  if (f.size() != 6) return false;
  try {
    r.planner = f[0];
    r.seed = std::stoull(f[1]);
    r.completed = f[2] == "1";
    r.non_finite = f[3] == "1";
    r.error = f[4];
    if (r.completed) r.metrics = decodeMetrics(f[5]);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

/// Appends to the journal, one write per record (O_APPEND), so a record is whole or absent.
class Journal {
 public:
  explicit Journal(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot write " + path);
  }
  ~Journal() { ::close(fd_); }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  void append(const std::string& line) {
    if (::write(fd_, line.data(), line.size()) != ssize_t(line.size()))
      throw std::runtime_error("cannot write " + path_);
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace

CaseOutcome CaseRecord::outcome() const {
  CaseOutcome c;
  c.collided = metrics.collisions > 0;
  c.obstacle_violation = metrics.obstacle_violations > 0;
  c.uav_violation = metrics.uav_violations > 0;
  c.reached_goal = metrics.reached_goal;
  c.non_finite = non_finite;
  c.min_obstacle_distance = metrics.min_obstacle_distance;
  c.min_uav_distance = metrics.min_uav_distance;
  return c;
}

int CaseRecord::hits(EpisodeKind kind) const {
  int n = 0;
  for (const auto& e : metrics.episodes) n += e.kind == kind ? 1 : 0;
  return n;
}

bool CaseRecord::failed() const { return !completed || metrics.collisions > 0 || non_finite; }

Flight flyCase(const Scenario& scenario, const PlannerConfig& config, const std::string& planner,
               std::uint64_t seed, const PlannerRegistry& registry) {
  auto local = instantiate(config, planner, registry);
  Simulator simulator(scenario, *local, seed);
  return simulator.run(planner, config.find(planner).type);
}

namespace {

std::vector<std::string> plannersOf(const CampaignRunOptions& o, const PlannerConfig& config) {
  std::vector<std::string> planners = o.planners;
  if (planners.empty())
    for (const auto& p : config.planners) planners.push_back(p.name);
  return planners;
}

}  // namespace

void claimCampaignDirectory(const CampaignRunOptions& o, const PlannerConfig& config,
                            const PlannerRegistry& registry) {
  createOutputDirectory(o.out, "campaign");
  claimExperiment((fs::path(o.out) / "campaign.txt").string(), o.out, "campaign",
                  campaignIdentity(o, plannersOf(o, config), config, registry));
}

CampaignResult runCampaign(const CampaignRunOptions& o, const PlannerConfig& config,
                           const PlannerRegistry& registry) {
  CampaignResult result;
  result.planners = plannersOf(o, config);
  for (const auto& name : result.planners) instantiate(config, name, registry);
  if (o.merge_only && o.out.empty())
    throw InputError("campaign", "--merge", "expected --out DIR, the directory the shards journaled into");
  const bool sharded = o.shard_n > 1;
  const std::string part = shardName(o.shard_k, o.shard_n);

  // The output directory first: a campaign that cannot keep its records does not fly.
  std::unique_ptr<Journal> journal;
  std::map<std::pair<std::string, std::uint64_t>, CaseRecord> journaled;
  std::unique_ptr<DirectoryLock> lock;  // the directory is this campaign's until it returns
  if (!o.out.empty()) {
    // Before the lock, which would create a mistyped directory.
    if (o.merge_only && !fs::exists(fs::path(o.out) / "campaign.txt"))
      throw InputError("campaign", "--out " + o.out,
                       "expected a directory the shards of this campaign journaled into (it has no " +
                           (fs::path(o.out) / "campaign.txt").string() + ")");
    // Shards without a merge share the directory (each shard once); anything else has it alone.
    lock = std::make_unique<DirectoryLock>(o.out, "campaign",
                                           o.merge || o.merge_only ? "" : part);
    claimCampaignDirectory(o, config, registry);
    if (o.merge || o.merge_only) removeTemporaries(o.out);  // of an interrupted run: safe
    std::vector<fs::path> journals;
    for (const auto& entry : fs::directory_iterator(o.out)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("journal", 0) == 0 && name.size() > 4 &&
          name.compare(name.size() - 4, 4, ".txt") == 0)
        journals.push_back(entry.path());
    }
    std::sort(journals.begin(), journals.end());
    for (const auto& path : journals) {
      std::string text = readFile(path.string());
      // Only whole lines: a shard on another node may be writing its last one.
      text.erase(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
      std::istringstream in(text);
      for (std::string line; std::getline(in, line);) {
        CaseRecord r;
        if (parseJournalLine(line, r)) journaled[{r.planner, r.seed}] = r;
      }
    }
    if (!o.merge_only)
      journal = std::make_unique<Journal>(
          (fs::path(o.out) / (sharded ? "journal." + part + ".txt" : "journal.txt")).string());
  }

  // This run's cases (all, or the shard's), generated, parsed and judged for avoidability before
  // anything flies.
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < o.count; ++i)
    if (o.merge_only || int(i % std::size_t(o.shard_n)) == o.shard_k - 1) indices.push_back(i);
  if (indices.empty())
    throw InputError("campaign", "--shard " + std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n),
                     "expected a shard that has a case: the campaign has " + std::to_string(o.count) +
                         ", so N is at most " + std::to_string(o.count));
  std::vector<Avoidability> avoidability;
  for (const std::size_t i : indices)
    avoidability.push_back(assessAvoidability(randomScenario(o.seed + i, o.degraded, o.three_d)));

  if (o.merge_only) {
    std::size_t missing = 0;
    std::uint64_t first = 0;
    for (const auto& name : result.planners) {
      auto& records = result.cases[name];
      for (std::size_t j = 0; j < indices.size(); ++j) {
        const auto it = journaled.find({name, o.seed + indices[j]});
        if (it == journaled.end()) {
          if (missing++ == 0) first = o.seed + indices[j];
          continue;
        }
        records.push_back(it->second);
        records.back().avoidable = avoidability[j].avoidable;
      }
    }
    result.flights = result.resumed = o.count * result.planners.size();
    if (missing > 0)
      throw InputError("campaign", "--out " + o.out,
                       "expected a journaled record of every flight to merge: " + std::to_string(missing) +
                           " of " + std::to_string(result.flights) + " are missing (the first: seed " +
                           std::to_string(first) +
                           "); run the shards again (the same command resumes them)");
    result.merged = true;
    writeFileAtomically((fs::path(o.out) / "cases.csv").string(), campaignCasesCsv(result));
    writeFileAtomically((fs::path(o.out) / "report.md").string(), campaignReport(o, result));
    return result;
  }

  exec::ProcessPool pool(o.jobs);
  std::size_t finished = 0;
  for (const auto& name : result.planners) {
    auto& records = result.cases[name];
    records.resize(indices.size());
    for (std::size_t i = 0; i < indices.size(); ++i) {
      CaseRecord& r = records[i];
      r.seed = o.seed + indices[i];
      r.planner = name;
      if (const auto it = journaled.find({name, r.seed}); it != journaled.end()) {
        r = it->second;
        r.avoidable = avoidability[i].avoidable;
        ++finished;
        continue;
      }
      r.avoidable = avoidability[i].avoidable;
      exec::Task task;
      task.time_limit_s = o.case_time_limit_s;
      task.work = [&config, &registry, name, seed = r.seed, degraded = o.degraded,
                   three_d = o.three_d](exec::Channel& channel) {
        const Flight flight =
            flyCase(randomScenario(seed, degraded, three_d), config, name, seed, registry);
        channel.metrics(encodeMetrics(flight.metrics));
        channel.end(judgeFlight(flight).non_finite ? "non_finite" : "finite");
        return 0;
      };
      task.on_done = [&, i, name](const exec::Outcome& out) {
        if (out.status == exec::Outcome::Status::NotStarted) return;
        if (result.interrupted && !out.ok()) return;  // stopped by the interruption: not a record
        CaseRecord& rec = result.cases[name][i];
        rec.completed = out.ok() && !out.metrics.empty();
        if (rec.completed) {
          rec.metrics = decodeMetrics(out.metrics);
          rec.non_finite = out.result == "non_finite";
        } else if (out.status == exec::Outcome::Status::TimedOut) {
          rec.error = "still flying after " + shortReal(o.case_time_limit_s) + " s";
        } else {
          rec.error = out.error.empty() ? out.describe() : out.error;
        }
        if (journal) journal->append(journalLine(rec));
        ++finished;
        if (o.on_progress) o.on_progress(finished, result.flights);
      };
      pool.submit(std::move(task));
    }
  }
  result.flights = indices.size() * result.planners.size();
  result.resumed = finished;
  if (o.on_progress) o.on_progress(finished, result.flights);
  const auto t0 = std::chrono::steady_clock::now();
  const std::function<bool()> stop = o.stop ? o.stop : exec::stopRequested;
  result.interrupted = !pool.run([&] { return result.interrupted = stop(); });
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (result.interrupted || o.out.empty() || !o.merge) return result;
  writeFileAtomically((fs::path(o.out) / "cases.csv").string(), campaignCasesCsv(result));
  writeFileAtomically((fs::path(o.out) / "report.md").string(), campaignReport(o, result));
  return result;
}

std::string replayCommand(const CaseRecord& r, bool degraded, bool three_d) {
  return "e2coop campaign --replay " + std::to_string(r.seed) + " --planner " + r.planner +
         (degraded ? " --degraded" : "") + (three_d ? " --three-d" : "") + " --out replay-" +
         r.planner + "-" + std::to_string(r.seed) + (degraded ? "-degraded" : "") +
         (three_d ? "-3d" : "");
}

std::string campaignReport(const CampaignRunOptions& o, const CampaignResult& result) {
  std::ostringstream os;
  os << "Campaign: " << o.count << " cases, seeds " << o.seed << ".." << (o.seed + o.count - 1)
     << (o.degraded ? ", degraded (range_noise " + shortReal(kCampaignRangeNoise) + " m, loss " +
                          shortReal(kCampaignLoss) + ")"
                    : ", perfect sensing")
     << (o.three_d ? ", in 3-D" : "")
     << (o.shard_n > 1 && !result.merged ? ", shard " + std::to_string(o.shard_k) + "/" +
                                               std::to_string(o.shard_n) + " of them"
                                         : "");
  if (result.merged) {
    os << ", merged from the shards' journals\n\n";
  } else {
    os << ", " << o.jobs << " jobs, " << minutes(result.wall_s) << " (m:ss)"
       << (result.resumed > 0 ? ", resumed with " + std::to_string(result.resumed) + " flights done"
                              : "")
       << "\n\n";
  }
  os << "| planner | scenarios | avoidable | collisions (cases) | collisions, avoidable | "
        "hit obstacle / member / building (cases) | D_obs violated (cases) | "
        "D_obs violated where holdable (cases) | where jointly holdable (cases) | D_v2v violated "
        "(cases) | goal reached | NaN/inf | not completed |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& name : result.planners) {
    const auto& v = result.cases.at(name);
    std::size_t avoidable = 0, coll = 0, coll_av = 0, ov = 0, fov = 0, jov = 0, uv = 0, goal = 0,
                nf = 0;
    std::size_t bad = 0;
    std::size_t h_obs = 0, h_uav = 0, h_static = 0;
    for (const auto& r : v) {
      avoidable += r.avoidable;
      if (!r.completed) {
        ++bad;
        continue;
      }
      const CaseOutcome c = r.outcome();
      coll += c.collided;
      coll_av += c.collided && r.avoidable;
      h_obs += r.hits(EpisodeKind::CollisionObstacle) > 0;
      h_uav += r.hits(EpisodeKind::CollisionUav) > 0;
      h_static += r.hits(EpisodeKind::CollisionStatic) > 0;
      ov += c.obstacle_violation;
      fov += r.metrics.feasible_obstacle_violations > 0;
      jov += r.metrics.jointly_feasible_obstacle_violations > 0;
      uv += c.uav_violation;
      goal += c.reached_goal;
      nf += c.non_finite;
    }
    os << "| " << name << " | " << v.size() << " | " << avoidable << " | " << coll << " | "
       << coll_av << " | " << h_obs << " / " << h_uav << " / " << h_static << " | " << ov << " | "
       << fov << " | " << jov << " | " << uv << " | " << goal << " | " << nf << " | " << bad
       << " |\n";
  }
  os << "\nFailing cases (collision, NaN/inf or not completed); (A) = avoidable:\n";
  bool any = false;
  for (const auto& name : result.planners) {
    for (const auto& r : result.cases.at(name)) {
      if (!r.failed()) continue;
      any = true;
      std::string hits;
      auto add = [&](const char* what, int n) {
        if (n > 0) hits += (hits.empty() ? "" : ", ") + std::string(what) + " x" + std::to_string(n);
      };
      add("obstacle", r.hits(EpisodeKind::CollisionObstacle));
      add("member", r.hits(EpisodeKind::CollisionUav));
      add("building", r.hits(EpisodeKind::CollisionStatic));
      os << "- " << name << " seed " << r.seed << (r.avoidable ? " (A)" : "") << ": "
         << (!r.completed ? "not completed (" + r.error + ")"
                          : (r.metrics.collisions > 0
                                 ? std::to_string(r.metrics.collisions) +
                                       " collision steps (episodes: " + hits + ")"
                                 : "") +
                                (r.non_finite ? " NaN/inf" : ""))
         << "  `" << replayCommand(r, o.degraded, o.three_d) << "`\n";
    }
  }
  if (!any) os << "- none\n";
  return os.str();
}

std::string campaignCasesCsv(const CampaignResult& result) {
  std::ostringstream os;
  os << "planner,seed,avoidable,completed,collisions,obstacle_violations,uav_violations,"
        "reached_goal,non_finite,min_obstacle_distance,min_uav_distance,steps,turning_energy,"
        "hit_obstacle_episodes,hit_uav_episodes,hit_static_episodes,feasible_obstacle_violations,"
        "avoidance_energy,jointly_feasible_obstacle_violations\n";
  for (const auto& name : result.planners) {
    for (const auto& r : result.cases.at(name)) {
      const FlightMetrics& m = r.metrics;
      const CaseOutcome c = r.outcome();
      os << name << "," << r.seed << "," << r.avoidable << "," << r.completed << ","
         << m.collisions << "," << m.obstacle_violations << "," << m.uav_violations << ","
         << c.reached_goal << "," << c.non_finite << "," << real(c.min_obstacle_distance) << ","
         << real(c.min_uav_distance) << "," << m.steps << "," << real(m.turning_energy) << ","
         << r.hits(EpisodeKind::CollisionObstacle) << "," << r.hits(EpisodeKind::CollisionUav)
         << "," << r.hits(EpisodeKind::CollisionStatic) << "," << m.feasible_obstacle_violations
         << "," << real(m.avoidance_energy) << "," << m.jointly_feasible_obstacle_violations
         << "\n";
    }
  }
  return os.str();
}

}  // namespace e2coop

#include "output.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace e2coop::cli {
namespace {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string real(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

namespace {

constexpr const char* kTrajectoryHeader = "t,uav,x,y,heading,speed,mode\n";
constexpr const char* kObstaclesHeader = "t,obstacle,x,y\n";
// 3-D flights: the same columns, then the altitudes (and the members' climb rates).
constexpr const char* kTrajectoryHeader3 = "t,uav,x,y,heading,speed,mode,z,climb_rate\n";
constexpr const char* kObstaclesHeader3 = "t,obstacle,x,y,z\n";

void appendRow(std::string& out, const TrajectorySample& s, bool three_d) {
  out += real(s.t);
  out += ',';
  out += std::to_string(s.uav);
  for (double v : {s.state.position.x(), s.state.position.y(), s.state.heading, s.state.speed}) {
    out += ',';
    out += real(v);
  }
  out += ',';
  out += toString(s.mode);
  if (three_d) {
    out += ',';
    out += real(s.state.altitude);
    out += ',';
    out += real(s.state.climb_rate);
  }
  out += '\n';
}

void appendRow(std::string& out, const ObstacleSample& s, bool three_d) {
  out += real(s.t);
  out += ',';
  out += std::to_string(s.obstacle);
  out += ',';
  out += real(s.position.x());
  out += ',';
  out += real(s.position.y());
  if (three_d) {
    out += ',';
    out += real(s.altitude);
  }
  out += '\n';
}

}  // namespace

std::string trajectoryCsv(const Flight& flight, bool three_d) {
  std::string csv = three_d ? kTrajectoryHeader3 : kTrajectoryHeader;
  for (const auto& s : flight.trajectory) appendRow(csv, s, three_d);
  return csv;
}

std::string obstaclesCsv(const Flight& flight, bool three_d) {
  std::string csv = three_d ? kObstaclesHeader3 : kObstaclesHeader;
  for (const auto& s : flight.obstacles) appendRow(csv, s, three_d);
  return csv;
}

FlightFiles::FlightFiles(const std::string& dir, bool three_d)
    : dir_(dir),
      three_d_(three_d),
      trajectory_(std::make_unique<StagedFile>(dir + "/trajectory.csv")),
      obstacles_(std::make_unique<StagedFile>(dir + "/obstacles.csv")) {
  trajectory_->append(three_d ? kTrajectoryHeader3 : kTrajectoryHeader);
  obstacles_->append(three_d ? kObstaclesHeader3 : kObstaclesHeader);
}

FlightFiles::~FlightFiles() = default;

void FlightFiles::trajectory(const TrajectorySample& sample) {
  row_.clear();
  appendRow(row_, sample, three_d_);
  trajectory_->append(row_);
}

void FlightFiles::obstacle(const ObstacleSample& sample) {
  row_.clear();
  appendRow(row_, sample, three_d_);
  obstacles_->append(row_);
}

void FlightFiles::commit(const Flight& flight, const std::vector<FieldSnapshot>& snapshots,
                         const std::vector<std::pair<std::string, std::string>>& extra) {
  for (const auto& s : flight.trajectory) trajectory(s);  // samples kept in the flight, if any
  for (const auto& s : flight.obstacles) obstacle(s);
  std::vector<std::unique_ptr<StagedFile>> others;
  auto stage = [&](const std::string& path, const std::string& content) {
    others.push_back(std::make_unique<StagedFile>(path));
    others.back()->append(content);
    return others.back().get();
  };
  std::vector<StagedFile*> files;
  for (const auto& snap : snapshots)
    for (const auto& [path, content] : fieldSnapshotFiles(dir_, snap))
      files.push_back(stage(path, content));
  for (const auto& [name, content] : extra) files.push_back(stage(dir_ + "/" + name, content));
  files.push_back(trajectory_.get());
  files.push_back(obstacles_.get());
  // metrics.json last: its presence says the flight's outputs are complete.
  files.push_back(stage(dir_ + "/metrics.json", toJson(flight.metrics) + "\n"));
  commitTogether(files);  // all of them or none
}

void writeFlight(const std::string& dir, const Flight& flight,
                 const std::vector<FieldSnapshot>& snapshots, bool three_d) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create directory " + dir + ": " + ec.message());
  FlightFiles files(dir, three_d);
  files.commit(flight, snapshots);
}

FieldSnapshot fieldSnapshot(const Simulator& simulator, const Scenario& scenario,
                            const LocalPlanner& planner) {
  // The swarm now: the view the planner will get at the next step (its obstacles are already the
  // perceived ones of this moment; members and time are set here).
  SwarmView view = simulator.lastView();
  view.time = simulator.time();
  view.members = simulator.members();
  view.modes = simulator.modes();
  FieldSnapshot snap;
  snap.t = view.time;
  snap.members = view.members;
  snap.obstacles = view.obstacles;
  snap.d_obs = std::max(scenario.safety.d_obs, 1e-3);
  if (std::optional<EnvironmentField> own = planner.fieldAt(view)) {
    snap.field = std::move(*own);
  } else {
    FieldParams params;
    params.d_obs = snap.d_obs;
    params.uav_radius = scenario.swarm.uav_radius;  // the forbidden radius is d_obs + r + r_uav
    snap.field = EnvironmentField::fromSwarm(view.members, scenario.swarm.destination,
                                             view.obstacles, params);
  }
  return snap;
}

void writeFieldSnapshot(const std::string& dir, const FieldSnapshot& snap) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  writeFilesTogether(fieldSnapshotFiles(dir, snap));
}

std::vector<std::pair<std::string, std::string>> fieldSnapshotFiles(const std::string& dir,
                                                                    const FieldSnapshot& snap) {
  Vec2 lo = snap.field.leader(), hi = snap.field.leader();
  for (const auto& m : snap.members) {
    lo = lo.cwiseMin(m.position);
    hi = hi.cwiseMax(m.position);
  }
  for (const auto& o : snap.obstacles) {
    lo = lo.cwiseMin(o.position);
    hi = hi.cwiseMax(o.position);
  }
  const double margin = 40.0;
  lo -= Vec2(margin, margin);
  hi += Vec2(margin, margin);
  // At most kCells intervals along the longer side, cells square: the file is bounded (about
  // 58,000 points) however far apart the scene's members and obstacles are.
  constexpr int kCells = 240;
  const double w = hi.x() - lo.x(), h = hi.y() - lo.y();
  const int nx = w >= h ? kCells : std::max(1, int(std::ceil(kCells * w / h)));
  const int ny = w >= h ? std::max(1, int(std::ceil(kCells * h / w))) : kCells;
  std::ostringstream csv;
  csv << "x,y,phi\n";
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const Vec2 q(lo.x() + (hi.x() - lo.x()) * i / nx, lo.y() + (hi.y() - lo.y()) * j / ny);
      csv << real(q.x()) << ',' << real(q.y()) << ',' << real(snap.field.value(q)) << '\n';
    }
  }
  char stem[64];
  std::snprintf(stem, sizeof stem, "/field_%.1f", snap.t);
  std::ostringstream json;
  json << "{\"t\": " << real(snap.t) << ", \"leader\": [" << real(snap.field.leader().x()) << ", "
       << real(snap.field.leader().y()) << "], \"d_obs\": " << real(snap.d_obs)
       << ", \"members\": [";
  for (std::size_t i = 0; i < snap.members.size(); ++i)
    json << (i ? ", " : "") << "[" << real(snap.members[i].position.x()) << ", "
         << real(snap.members[i].position.y()) << "]";
  json << "], \"obstacles\": [";
  for (std::size_t i = 0; i < snap.obstacles.size(); ++i)
    json << (i ? ", " : "") << "[" << real(snap.obstacles[i].position.x()) << ", "
         << real(snap.obstacles[i].position.y()) << "]";
  json << "]}\n";
  return {{dir + stem + ".csv", csv.str()}, {dir + stem + ".json", json.str()}};
}

std::string summary(const Flight& flight, const Scenario& scenario) {
  const FlightMetrics& m = flight.metrics;
  std::ostringstream os;
  os << m.planner << " on " << m.scenario << " (seed " << m.seed << ", " << m.uavs.size()
     << " UAVs): " << (m.reached_goal ? "reached the destination" : "did NOT reach the destination")
     << " after " << fixed(m.flight_time, 1) << " s (" << m.steps << " steps)\n";
  os << "  safety:   " << m.collisions << " collisions, " << m.obstacle_violations
     << " obstacle violations (longest " << m.longestEpisode(EpisodeKind::ObstacleViolation) << " steps), "
     << m.uav_violations << " member violations\n";
  os << "  distance: closest to an obstacle " << fixed(m.min_obstacle_distance, 2)
     << " m (d_obs " << fixed(scenario.safety.d_obs, 1)
     << (scenario.threeD() && scenario.safety.d_obs_vertical != scenario.safety.d_obs
             ? ", vertically " + fixed(scenario.safety.d_obs_vertical, 1)
             : std::string())
     << "), between members "
     << fixed(m.min_uav_distance, 2) << " m (d_v2v " << fixed(scenario.safety.d_v2v, 1) << ")\n";
  os << "  energy:   turning " << fixed(m.turning_energy, 1) << " J, flight "
     << fixed(m.flight_energy / 1000.0, 2) << " kJ; total turning " << fixed(m.total_turning, 3)
     << " rad; path " << fixed(m.path_length, 1) << " m\n";
  os << "  planning: " << fixed(m.plan_time_mean_us, 1) << " us per member and step (p99 "
     << fixed(m.plan_time_p99_us, 1) << " us); wall time " << fixed(m.wall_time_s, 3) << " s";
  if (m.rejected_arcs > 0) os << "; " << m.rejected_arcs << " arcs rejected";
  os << "\n";
  return os.str();
}

}  // namespace e2coop::cli

#include "output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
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

std::string trajectoryCsv(const Flight& flight) {
  std::ostringstream os;
  os << "t,uav,x,y,heading,speed,mode\n";
  for (const auto& s : flight.trajectory) {
    os << real(s.t) << ',' << s.uav << ',' << real(s.state.position.x()) << ','
       << real(s.state.position.y()) << ',' << real(s.state.heading) << ',' << real(s.state.speed)
       << ',' << toString(s.mode) << '\n';
  }
  return os.str();
}

std::string obstaclesCsv(const Flight& flight) {
  std::ostringstream os;
  os << "t,obstacle,x,y\n";
  for (const auto& s : flight.obstacles) {
    os << real(s.t) << ',' << s.obstacle << ',' << real(s.position.x()) << ','
       << real(s.position.y()) << '\n';
  }
  return os.str();
}

void writeFlight(const std::string& dir, const Flight& flight,
                 const std::vector<FieldSnapshot>& snapshots) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir + ": " + ec.message());
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& snap : snapshots)
    for (auto& file : fieldSnapshotFiles(dir, snap)) files.push_back(std::move(file));
  files.emplace_back(dir + "/trajectory.csv", trajectoryCsv(flight));
  files.emplace_back(dir + "/obstacles.csv", obstaclesCsv(flight));
  // metrics.json last: its presence says the flight's outputs are complete.
  files.emplace_back(dir + "/metrics.json", toJson(flight.metrics) + "\n");
  writeFilesTogether(files);  // all of them or none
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
  const int nx = 240, ny = int(std::ceil(nx * (hi.y() - lo.y()) / (hi.x() - lo.x())));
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
     << " m (d_obs " << fixed(scenario.safety.d_obs, 1) << "), between members "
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

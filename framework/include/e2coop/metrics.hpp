#pragma once
// The figures of one flight (INTERFACES.md, "Metrics of one flight"), per UAV and in total, and the
// safety episodes behind the violation counts (E2COOP-SPEC section 8: every violation is reported
// with its duration, none is hidden by redefining the metric).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace e2coop {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct UavMetrics {
  int id = 0;
  int collisions = 0;           ///< steps in which this UAV's body touched another body
  int obstacle_violations = 0;  ///< steps in which it was closer than d_obs to an obstacle
  int uav_violations = 0;       ///< steps in which it was closer than d_v2v to another member
  double min_obstacle_distance = kInfinity;  ///< m, centre to obstacle centre
  double min_uav_distance = kInfinity;       ///< m, centre to centre
  double min_static_distance = kInfinity;    ///< m, centre to the nearest building's surface
  double turning_energy = 0.0;  ///< J, the paper's E_n
  double flight_energy = 0.0;   ///< J
  double total_turning = 0.0;   ///< rad, |heading jumps| + |curvature| * length
  double path_length = 0.0;     ///< m
  int avoiding_steps = 0;       ///< steps the local planner decided
  int rejected_arcs = 0;        ///< planner arcs the simulator refused (member held its course)
};

/// A stretch of consecutive steps in which a safeguard distance was entered.
struct SafetyEpisode {
  std::string kind;   ///< "obstacle" (d_obs), "uav" (d_v2v) or "collision"
  int uav = 0;        ///< the member
  int other = 0;      ///< the obstacle's or the other member's index
  double start = 0;   ///< s
  int steps = 0;      ///< duration in planning steps
  double min_distance = kInfinity;  ///< m, closest approach within the episode
};

struct FlightMetrics {
  std::string scenario, planner, planner_type;
  std::uint64_t seed = 0;
  bool reached_goal = false;
  int collisions = 0;           ///< (member, body) contacts summed over steps
  int obstacle_violations = 0;  ///< (member, obstacle) pairs inside d_obs, summed over steps
  int uav_violations = 0;       ///< member pairs inside d_v2v, summed over steps
  double min_obstacle_distance = kInfinity;
  double min_uav_distance = kInfinity;
  double min_static_distance = kInfinity;
  double turning_energy = 0.0, flight_energy = 0.0, total_turning = 0.0, path_length = 0.0;
  double flight_time = 0.0;  ///< s
  int steps = 0;
  int rejected_arcs = 0;
  double plan_time_mean_us = 0.0, plan_time_p99_us = 0.0;  ///< per member, while avoiding
  double wall_time_s = 0.0;
  std::vector<UavMetrics> uavs;
  std::vector<SafetyEpisode> episodes;

  /// Longest episode of `kind`, in steps (0 when none).
  int longestEpisode(const std::string& kind) const;
};

/// The metrics as one JSON object (keys of INTERFACES.md; infinite distances are null). Numbers are
/// printed with round-trip precision so equal flights give equal bytes. Without timing, the
/// wall-clock fields are left out (for comparing runs).
std::string toJson(const FlightMetrics& metrics, bool include_timing = true);

/// Names of the scalar metrics, in the order of toJson, with their OMPL type suffix
/// ("BOOLEAN", "INTEGER", "REAL"), and their values as strings for a given flight.
struct MetricField {
  std::string name;
  std::string type;
};
const std::vector<MetricField>& scalarMetricFields();
std::vector<std::string> scalarMetricValues(const FlightMetrics& metrics);

/// The metrics as one line of text and back, exactly (numbers as hexadecimal floating point): how a
/// flight flown in a child process (isolation.hpp) reports to its parent. decodeMetrics throws
/// std::invalid_argument on text that encodeMetrics did not write.
std::string encodeMetrics(const FlightMetrics& metrics);
FlightMetrics decodeMetrics(const std::string& line);

}  // namespace e2coop

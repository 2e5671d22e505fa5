#pragma once
// The figures of one flight (INTERFACES.md, "Metrics of one flight"), per UAV and in total, and the
// safety episodes behind the violation counts (E2COOP-SPEC section 8: every violation is reported
// with its duration, none is hidden by redefining the metric).

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace e2coop {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct UavMetrics {
  int id = 0;
  int collisions = 0;           ///< steps in which this UAV's body touched another body
  int obstacle_violations = 0;  ///< steps in which it was closer than d_obs to an obstacle
  int feasible_obstacle_violations = 0;  ///< of those, steps where holding d_obs was feasible
  /// of those, steps where holding it was feasible by the joint criterion (feasibility.hpp)
  int jointly_feasible_obstacle_violations = 0;
  int uav_violations = 0;       ///< steps in which it was closer than d_v2v to another member
  double min_obstacle_distance = kInfinity;  ///< m, surface to surface (< 0: overlap)
  double min_uav_distance = kInfinity;       ///< m, surface to surface (< 0: overlap)
  double min_static_distance = kInfinity;    ///< m, centre to the nearest building's surface
  double turning_energy = 0.0;  ///< J, the paper's E_n
  double flight_energy = 0.0;   ///< J
  double reference_flight_energy = 0.0;  ///< J, its flight energy with nothing to avoid
  double avoidance_energy = 0.0;         ///< J, flight_energy - reference_flight_energy
  double total_turning = 0.0;   ///< rad, |heading jumps| + |curvature| * length
  double path_length = 0.0;     ///< m
  int avoiding_steps = 0;       ///< steps the local planner decided
  int rejected_arcs = 0;        ///< planner arcs the simulator refused (member held its course)
};

/// What a safety episode is: a safeguard distance entered, or a body touched. Declared in the
/// order of the names, so that ordering episodes by kind orders them as by name (metrics.json lists
/// episodes by start, kind, uav, other); tests/test_metrics.cpp checks it.
enum class EpisodeKind {
  CollisionObstacle,  ///< "collision_obstacle": the member's body touched a dynamic obstacle
  CollisionStatic,    ///< "collision_static": the member's body touched a building
  CollisionUav,       ///< "collision_uav": the member's body touched another member's
  ObstacleViolation,  ///< "obstacle": the member was closer than d_obs to an obstacle
  UavViolation,       ///< "uav": the member was closer than d_v2v to another member
};

/// One kind with its name in metrics.json and on the wire, and its meaning (docs/metrics.md).
struct EpisodeKindDecl {
  EpisodeKind kind;
  const char* name;
  const char* meaning;
};
/// Every kind, in the enum's order.
const std::vector<EpisodeKindDecl>& episodeKindDecls();
/// The kind's name ("obstacle", "uav", "collision_obstacle", "collision_uav", "collision_static").
const char* episodeKindName(EpisodeKind kind);
/// The kind of that name; nullopt for any other text.
std::optional<EpisodeKind> episodeKindFromName(std::string_view name);
/// A contact (collision_*) rather than a safeguard violation.
bool isCollision(EpisodeKind kind);
/// Writes the kind's name.
std::ostream& operator<<(std::ostream& os, EpisodeKind kind);

/// A stretch of consecutive steps in which a safeguard distance was entered or a body touched.
struct SafetyEpisode {
  EpisodeKind kind = EpisodeKind::ObstacleViolation;
  int uav = 0;        ///< the member
  int other = 0;      ///< the obstacle's, the building's or the other member's index
  double start = 0;   ///< s
  int steps = 0;      ///< duration in planning steps
  double min_distance = kInfinity;  ///< m, closest approach within the episode (0: a collision)

  SafetyEpisode() = default;
  SafetyEpisode(EpisodeKind kind_, int uav_, int other_, double start_, int steps_,
                double min_distance_)
      : kind(kind_),
        uav(uav_),
        other(other_),
        start(start_),
        steps(steps_),
        min_distance(min_distance_) {}
};

struct FlightMetrics {
  std::string scenario, planner, planner_type;
  std::uint64_t seed = 0;
  bool reached_goal = false;
  int collisions = 0;           ///< (member, body) contacts summed over steps
  int obstacle_violations = 0;  ///< (member, obstacle) pairs inside d_obs, summed over steps
  /// Of those, the pairs whose encounter could have held d_obs (feasibility.hpp).
  int feasible_obstacle_violations = 0;
  /// Of those, the pairs whose encounter could also have held d_obs jointly with the other
  /// obstacles detected (the joint criterion, feasibility.hpp).
  int jointly_feasible_obstacle_violations = 0;
  /// m: over the encounters that could not hold d_obs, the most a member came closer (surface to
  /// surface) than the best manoeuvre of the criterion's family would have kept (0: never).
  double infeasible_shortfall = 0.0;
  int uav_violations = 0;       ///< member pairs inside d_v2v, summed over steps
  double min_obstacle_distance = kInfinity;
  double min_uav_distance = kInfinity;
  double min_static_distance = kInfinity;
  double turning_energy = 0.0, flight_energy = 0.0, total_turning = 0.0, path_length = 0.0;
  /// J: the flight energy of the same swarm on the same scenario with no obstacles and no
  /// buildings (referenceFlight), and what avoiding cost above it.
  double reference_flight_energy = 0.0, avoidance_energy = 0.0;
  double flight_time = 0.0;  ///< s
  int steps = 0;
  int rejected_arcs = 0;
  double plan_time_mean_us = 0.0, plan_time_p99_us = 0.0;  ///< per member, while avoiding
  double wall_time_s = 0.0;
  std::vector<UavMetrics> uavs;
  std::vector<SafetyEpisode> episodes;

  /// Longest episode of `kind`, in steps (0 when none).
  int longestEpisode(EpisodeKind kind) const;
};

/// The one declaration of the flight metrics: every field of FlightMetrics, UavMetrics and
/// SafetyEpisode that is written out, and the derived figures, in the order of metrics.json.
/// toJson, scalarMetricFields/scalarMetricValues (the OMPL log properties), encodeMetrics/
/// decodeMetrics (the wire format) and docs/metrics.md (metricsMarkdown) are all made from it.
enum class MetricType { Boolean, Integer, Real, String };
/// The type's name in an OMPL benchmark log property ("BOOLEAN", "INTEGER", "REAL", "STRING").
const char* omplTypeName(MetricType type);

/// Flags of a declared metric.
enum MetricFlag : unsigned {
  kMetricOmplLog = 1u,  ///< one of the OMPL benchmark log's run properties (scalarMetricFields)
  kMetricTiming = 2u,   ///< wall-clock: differs between equal flights, left out by toJson(m, false)
};

template <class Record>
struct MetricDeclOf {
  /// A figure computed from the record (not stored, not on the wire).
  using Derived = int (*)(const Record&);
  using Field =
      std::variant<bool Record::*, int Record::*, std::uint64_t Record::*, double Record::*,
                   std::string Record::*, EpisodeKind Record::*, Derived>;

  const char* name;     ///< the JSON key and the OMPL property name
  const char* unit;     ///< "" for a name or a flag
  const char* meaning;  ///< one line, for docs/metrics.md
  Field field;          ///< where the value is
  unsigned flags = 0;   ///< MetricFlag bits

  bool derived() const { return std::holds_alternative<Derived>(field); }
  bool timing() const { return (flags & kMetricTiming) != 0; }
  bool omplLog() const { return (flags & kMetricOmplLog) != 0; }
  /// From the field: bool BOOLEAN; int, uint64 and derived INTEGER; double REAL; text and
  /// EpisodeKind (by name) STRING.
  MetricType type() const {
    return std::visit(
        [](auto p) {
          using P = decltype(p);
          if constexpr (std::is_same_v<P, bool Record::*>)
            return MetricType::Boolean;
          else if constexpr (std::is_same_v<P, double Record::*>)
            return MetricType::Real;
          else if constexpr (std::is_same_v<P, std::string Record::*> ||
                             std::is_same_v<P, EpisodeKind Record::*>)
            return MetricType::String;
          else
            return MetricType::Integer;
        },
        field);
  }
};
using MetricDecl = MetricDeclOf<FlightMetrics>;        ///< a figure of the whole flight
using UavMetricDecl = MetricDeclOf<UavMetrics>;        ///< a figure of one member ("uavs")
using EpisodeFieldDecl = MetricDeclOf<SafetyEpisode>;  ///< a field of an episode ("episodes")

/// In the order of toJson; after them toJson writes "uavs" and "episodes".
const std::vector<MetricDecl>& flightMetricDecls();
const std::vector<UavMetricDecl>& uavMetricDecls();
const std::vector<EpisodeFieldDecl>& episodeFieldDecls();

/// docs/metrics.md: the tables of the declaration (name, unit, type, notes, meaning) and the
/// episode kinds.
std::string metricsMarkdown();

/// The metrics as one JSON object (keys of INTERFACES.md; infinite distances are null). Numbers are
/// printed with round-trip precision so equal flights give equal bytes. Without timing, the
/// wall-clock fields are left out (for comparing runs).
std::string toJson(const FlightMetrics& metrics, bool include_timing = true);

/// Names of the scalar metrics, in the order of toJson, with their OMPL type suffix
/// ("BOOLEAN", "INTEGER", "REAL"), and their values as strings for a given flight: the declared
/// metrics flagged kMetricOmplLog.
struct MetricField {
  std::string name;
  std::string type;
};
const std::vector<MetricField>& scalarMetricFields();
std::vector<std::string> scalarMetricValues(const FlightMetrics& metrics);

/// The metrics as one line of text and back, exactly (numbers as hexadecimal floating point): how a
/// flight flown in a child process (exec/process_pool.hpp) reports to its parent. Every declared
/// field but the derived ones, in the declaration's order. decodeMetrics throws
/// std::invalid_argument on text that encodeMetrics did not write.
std::string encodeMetrics(const FlightMetrics& metrics);
FlightMetrics decodeMetrics(const std::string& line);

}  // namespace e2coop

#pragma once
// The scenario file (INTERFACES.md, "Scenario file"): loaded, overridden by path, validated in full
// before anything runs. Every invalid input raises InputError naming the file, the key and what was
// expected.
//
// Every key's type, default, valid range, unit and meaning is declared once, in the scenario schema
// (e2coop/scenario_schema.hpp, framework/src/scenario_schema.cpp); the comments below only say how
// a field holds its key's value. The initial values here are the schema's defaults (a test checks
// that they agree).

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

/// A point-like dynamic obstacle at t = 0. Its velocity is kept as speed plus direction so that
/// `--set obstacles[0].speed=V` changes the speed and keeps the direction.
struct ObstacleSpec {
  Vec2 position{0, 0};   ///< m
  double speed = 0.0;    ///< m/s
  double heading = 0.0;  ///< rad (the file's heading_deg), meaningful even when speed is 0
  double radius = 0.5;   ///< m
  /// m; 0 when the start is `position`, else the start was derived from it (placeInterceptors).
  double intercept_distance = 0.0;
  // 3-D scenarios only (docs/scenario.md, "3-D"); a 2-D scenario leaves them as they are here.
  enum class Shape { Sphere, Cylinder };
  /// m, the body centre's altitude at t = 0; NaN until loaded (then the swarm's altitude when the
  /// file gives none).
  double altitude = std::numeric_limits<double>::quiet_NaN();
  double climb_rate = 0.0;       ///< m/s, vertical speed (positive up)
  Shape shape = Shape::Sphere;   ///< a sphere of `radius`, or a vertical cylinder of it
  double height = 0.0;           ///< m, a cylinder's height (centred on `altitude`)
  Vec2 velocity() const;
};

/// A large static obstacle (building) for the FCL world. 2-D footprint plus a height.
struct StaticObstacleSpec {
  enum class Shape { Box, Cylinder, Sphere };
  Shape shape = Shape::Box;
  Vec2 center{0, 0};                 ///< m
  Eigen::Vector3d size{1, 1, 1};     ///< m, boxes only
  double yaw = 0.0;                  ///< rad (the file's yaw_deg), boxes only
  double radius = 1.0;               ///< m, cylinders and spheres
  double height = 10.0;              ///< m, cylinders
  /// m, 3-D scenarios: the altitude of a box's or a cylinder's base, of a sphere's centre. A 2-D
  /// scenario centres every building on the plane z = 0 instead.
  double altitude = 0.0;
};

struct SwarmSpec {
  int count = 5;                       ///< N (with formation: members, the number of members)
  std::string formation = "circle";    ///< "circle" or "members" (explicit positions)
  double radius = 20.0;                ///< tau, m
  Vec2 center{0, 0};                   ///< m (with formation: members, the members' centroid)
  double heading = 0.0;                ///< rad (the file's heading_deg)
  double speed = 10.0;                 ///< v_s, m/s
  Vec2 destination{400, 0};            ///< m
  double uav_radius = 0.3;             ///< m
  std::string vehicle = "quad_industrial";  ///< energy-model preset name
  std::vector<Vec2> members;           ///< m (formation: members)
  // 3-D scenarios only.
  double altitude = 0.0;  ///< m, the initial swarm centre's (circle: every member's)
  /// m, the destination's; NaN until loaded (then `altitude` when the file gives none).
  double destination_altitude = std::numeric_limits<double>::quiet_NaN();
  /// m, formation: members given as [x, y, z]: each member's (empty: every member at `altitude`).
  std::vector<double> member_altitudes;
};

/// 3-D scenarios: the band of altitudes a member's centre must keep to.
struct AltitudeSpec {
  double floor = 0.0;                                        ///< m
  double ceiling = std::numeric_limits<double>::infinity();  ///< m
};

/// What each member's Lidar measures and how the measurements are tracked (docs/e2coop.md,
/// "Perception"). With every noise, dropout and the communication's loss and latency at 0 (the
/// defaults) sensing is perfect and shared, the paper's assumption, and the tracking keys are unused.
struct SensingSpec {
  double detection_range = 50.0;  ///< R_d, m
  double avoid_distance = 30.0;   ///< D_a, m
  /// s: D_a grows by this times the obstacle's (perceived) speed (the paper's prototype: D_a =
  /// 60 m + v_obs x 1 s; E2COOP-SPEC section 8).
  double avoid_lead_time = 0.0;
  /// s: a member that has the obstacle behind it and outside D_a stays avoiding while the obstacle,
  /// at its closing rate, would come within D_a within this time; 0: outside D_a releases it.
  double release_window = 3.0;
  /// 1: a member is released only if the obstacle also recedes from the velocity its guidance
  /// would give it once released; 0: its present velocity alone (the earlier rule).
  int release_guided = 1;
  double range_noise = 0.0;       ///< m, standard deviation
  double bearing_noise = 0.0;     ///< rad (the file's bearing_noise_deg), standard deviation
  double dropout = 0.0;           ///< probability
  /// m/s^2: the Kalman filter's process noise (discrete white-noise acceleration per time_step).
  double process_noise = 1.0;
  double track_timeout = 1.0;     ///< s
};

/// The members' broadcasts of their state and measurements (WiFi in the paper).
struct CommunicationSpec {
  double loss = 0.0;     ///< probability, per receiver
  /// s: delivered at the first step at or after sending + latency (latencySteps()).
  double latency = 0.0;
};

struct SafetySpec {
  double d_obs = 16.0;  ///< D_obs, m: safeguard distance to obstacles (violation threshold)
  double d_v2v = 0.5;   ///< D_v2v, m: safeguard distance between members (violation threshold)
  /// m, 3-D: the safeguard's vertical half-extent around an obstacle; NaN until loaded (then
  /// d_obs: the safeguard a sphere). Vertical offsets count d_obs / d_obs_vertical times.
  double d_obs_vertical = std::numeric_limits<double>::quiet_NaN();
};

/// The shared NOMINAL guidance every planner uses outside avoidance.
struct GuidanceSpec {
  double lookahead = 20.0;        ///< m, distance ahead of the slot the member steers to
  double goal_tolerance = 5.0;    ///< m, the flight ends when the swarm centre is this close to d
  double speed_gain = 0.1;        ///< 1/s, along-track slot error to speed correction
  double max_speed_ratio = 0.2;   ///< the nominal speed stays within v_s * (1 +/- this)
  double max_turn_rate_deg = 30;  ///< deg/s, nominal turning limit (bounded curvature)
  /// Members following the guidance steer apart (turn and speed, separatedArc in simulator.hpp)
  /// when, continuing their arcs, they would come closer than max(d_v2v, 2 uav_radius) +
  /// separation_margin within separation_horizon.
  double separation_margin = 2.0;   ///< m
  double separation_horizon = 3.0;  ///< s
  double separation_gain = 1.0;     ///< weight of the crowding cost; 0 turns it off
  /// 1/s, 3-D: the altitude error to the member's slot turned into a climb rate (within the
  /// vehicle's climb and descent limits).
  double altitude_gain = 0.5;
};

struct Scenario {
  std::string name;
  std::string file;          ///< where it was loaded from ("<string>" when parsed from text)
  double time_step = 0.2;    ///< s
  double max_time = 120.0;   ///< s
  /// 2: the plane z = 0 (every altitude key absent); 3: altitude too (docs/scenario.md, "3-D").
  int dimensions = 2;
  SwarmSpec swarm;
  AltitudeSpec altitude;
  std::vector<ObstacleSpec> obstacles;
  std::vector<StaticObstacleSpec> static_obstacles;
  SensingSpec sensing;
  CommunicationSpec communication;
  SafetySpec safety;
  GuidanceSpec guidance;

  /// Initial member positions (circle formation or explicit members).
  std::vector<Vec2> initialPositions() const;
  /// Initial member altitudes, m (every one 0 in a 2-D scenario).
  std::vector<double> initialAltitudes() const;
  bool threeD() const { return dimensions == 3; }
  /// True when sensing is perfect and shared (no noise, dropout, loss or latency): the simulator
  /// then gives the planners the ground truth within R_d and draws no random numbers for it.
  bool perfectSensing() const;
  /// communication.latency in whole time steps (rounded up).
  int latencySteps() const;
};

/// Every key a scenario file may hold, as the paths `--set` takes ("swarm.count",
/// "obstacles[i].speed", "static_obstacles[i].radius", ...), in the schema's order (sections such
/// as "swarm" themselves are not listed).
std::vector<std::string> scenarioKeys();

/// The key table of docs/scenario.md (a Markdown table: key, type, default, valid, unit, meaning),
/// generated from the schema.
std::string scenarioKeysMarkdown();

/// Loads `path`, applies `overrides` ("key.path=value", e.g. "swarm.count=8",
/// "obstacles[0].speed=3") and validates. Throws InputError.
Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same from YAML text; `file` is the name used in error messages.
Scenario parseScenario(const std::string& yaml, const std::string& file,
                       const std::vector<std::string>& overrides = {});

}  // namespace e2coop

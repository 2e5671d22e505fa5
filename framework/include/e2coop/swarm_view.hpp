#pragma once
// What a local planner sees: the constant context of a flight and the read-only snapshot of one
// step. Plain data (and the narrow StaticWorldQuery), so planner cores depend on nothing else of the
// framework.

#include <cstdint>
#include <vector>

#include "e2coop/energy.hpp"

#include "e2coop/static_world_query.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

/// Constant over one flight.
struct PlanningContext {
  double time_step = 0.2;       ///< s, the planning period dt
  double cruise_speed = 10.0;   ///< v_s, m/s
  Vec2 destination{0, 0};       ///< m, destination of the swarm centre
  std::vector<Vec2> formation_offsets;  ///< slot of each member relative to the swarm centre
  double detection_range = 50;  ///< R_d, m
  double avoid_distance = 30;   ///< D_a, m
  double d_obs = 16;            ///< D_obs, m
  double d_v2v = 0.5;           ///< D_v2v, m
  double uav_radius = 0.3;      ///< m
  double max_turn_rate = 0.5;   ///< rad/s, the shared guidance's turning limit
  /// m/s, the fastest a member may fly (v_s (1 + guidance.max_speed_ratio)): the simulator refuses
  /// a longer arc.
  double max_speed = 12.0;
  /// The members' vehicle (mass, rotors, drag): what the flight energy is computed with.
  VehicleParams vehicle;
  /// The world's static obstacles for planners that check against them (the simulator passes its
  /// FCL World); may be null.
  const StaticWorldQuery* world = nullptr;
  /// 3-D scenarios: true, with the obstacles' vertical safeguard (the scenario's d_obs_vertical,
  /// m); the altitudes and climb rates are in the view's states, and `nominal` arcs carry the
  /// guidance's climb. false: the plane z = 0 (every altitude 0).
  bool three_d = false;
  double d_obs_vertical = 16;
  double altitude_floor = 0.0;      ///< m, 3-D: the band's floor
  double altitude_ceiling = 1e300;  ///< m, 3-D: the band's ceiling (1e300: none)
};

/// One step's snapshot. Every member plans from the same snapshot (two-phase step).
struct SwarmView {
  double time = 0.0;
  int step = 0;
  std::vector<UavState> members;
  /// The arc each member flew in the previous step (for the junction of the fitness' curve C).
  std::vector<Arc> previous_arcs;
  /// The obstacles the swarm perceives (detected within R_d of some member), shared by all.
  std::vector<ObstacleState> obstacles;
  /// Indices into `obstacles` of those the swarm is avoiding (triggered at D_a, not yet passed).
  std::vector<int> threats;
  /// Per member: Avoiding hands the step to the planner; Nominal members follow `nominal`.
  std::vector<Mode> modes;
  /// The shared guidance's arc for every member (a reference the planner may use).
  std::vector<Arc> nominal;
};

}  // namespace e2coop

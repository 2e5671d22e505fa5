#pragma once
// Whether a member could hold its safeguard distance from an obstacle at all (docs/safety.md,
// "Feasible and infeasible violations"). Evaluated once per (member, obstacle) encounter, at the
// step the swarm starts avoiding the obstacle (it came within the avoidance distance D_a of some
// member; Simulator::updateThreats): from then on the member may react (one planning step later),
// at its present speed, turning no faster than the guidance's turn-rate limit; the obstacle keeps
// its velocity. Holding the safeguard is feasible when some
// manoeuvre of a simple family keeps the required centre distance over the whole encounter: fly
// on for one step, turn at a constant rate w (13 rates in [-limit, +limit]) for a time tau (0 up
// to a half circle, in steps of two planning steps), then fly straight. A manoeuvre that would take
// the member into a building before its closest approach to the obstacle is over does not count
// (Encounter::buildings; the member is free to turn back to its route once the obstacle is
// receding). Other members are ignored; other obstacles are ignored unless the encounter lists
// them (Encounter::others: the joint criterion, which asks one manoeuvre to keep its distance from
// every one of them as well). The family is not every possible path, so the test is sufficient,
// not necessary: "infeasible" means no manoeuvre of the family holds it, and a violation in such
// an encounter is not counted against the planner's feasible record.

#include <functional>
#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

struct Encounter {
  Vec2 member{0, 0};    ///< m, position when the encounter starts
  double heading = 0;   ///< rad
  double speed = 0;     ///< m/s, the member's (constant) speed
  Vec2 obstacle{0, 0};  ///< m
  Vec2 obstacle_velocity{0, 0};  ///< m/s
  /// The member's clearance from the buildings at a point (m: surface distance minus its body
  /// radius; <= 0 is contact), or empty when there are none. It is queried sparsely: a clearance c
  /// is taken to hold for the next c / speed seconds of flight.
  std::function<double(const Vec2&)> buildings;
  /// Another obstacle the manoeuvre must keep `required_distance` (centre to centre, m) from over
  /// the same horizon, at constant velocity.
  struct Other {
    Vec2 position{0, 0};
    Vec2 velocity{0, 0};
    double required_distance = 0.0;
  };
  /// The joint criterion's other obstacles (empty: the obstacle alone).
  std::vector<Other> others;
};

struct EncounterLimits {
  double required_distance = 16.0;  ///< m, centre to centre (d_obs + both body radii)
  double max_turn_rate = 0.5;       ///< rad/s
  double time_step = 0.2;           ///< s, the reaction delay and the family's resolution
};

/// True when some manoeuvre of the family keeps the centre distance >= required_distance from the
/// start of the encounter until the obstacle is behind (the horizon covers the pass).
bool canHoldSafeguard(const Encounter& encounter, const EncounterLimits& limits);

/// The best the family can do: the largest least centre distance (m) any of its manoeuvres keeps
/// from the start of the encounter over the same horizon (of those that keep the others' distances,
/// when the encounter lists others). At least required_distance exactly when
/// canHoldSafeguard is true (it is then that distance or more); for an infeasible encounter, the
/// closest approach a planner could not have avoided within the family.
double bestSafeguardDistance(const Encounter& encounter, const EncounterLimits& limits);

}  // namespace e2coop

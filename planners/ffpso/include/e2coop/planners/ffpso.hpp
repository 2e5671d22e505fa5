#pragma once
// FFPSO, the first baseline of the E2Coop paper, as a pure algorithm core.
//
// Source: L. Parker, J. Butterworth, S. Luo, "Fly Safe: Aerial Swarm Robotics using Force Field
// Particle Swarm Optimisation", arXiv:1907.07647 (2019): standard PSO (inertia, personal-best and
// global-best terms) with an extra velocity component from a repellent force field around each
// particle; fitness = the negative distance to the destination. The E2Coop paper (Simulation
// Setup): "A new term repelling particles from one another is introduced to the velocity update
// equation in PSO. The fitness function of a particle is simply the negative of the distance
// between the particle and its destination." The exact repulsion law and constants of Parker et al.
// were not available (BASELINES.md); the law below is the standard 1/d - 1/R_f form proposed there.
//
// Reading (how particles map onto the swarm). In Parker et al. a particle is where a drone is: the
// PSO update moves the drones. A member of our swarm flies one step (dt) per plan() call, so each
// avoiding member runs its own small swarm of particles, each a candidate next position of the
// member within reach of one step, and the member flies to where its particles are after the last
// update. Per avoiding member i and step:
//
//   goal      g_i = d + o_i: the member's own destination, the swarm destination d plus its
//             formation offset o_i (the slot it holds at the destination).
//   reach     R_i = { p_i + l u(h_i + a) : l in [l_min, l_max], a in [a_lo, a_hi] },
//             l_max = v_s dt (the vehicle's speed: "speed clamped to the vehicle's speed"),
//             l_min = min_speed_ratio * l_max, h_i the current heading; [a_lo, a_hi] is the cone
//             |a| <= Phi = dOmega_max + kappa_max l_min / 2 (every point of R_i is the end of a
//             flyable arc, see "arc" below) intersected with the course limit
//             |h_i + a - course_i| <= max_course_deviation (course_i = direction p_i -> g_i); when
//             the two do not meet, a = -/+Phi (turn back toward the course at full rate). The
//             course limit is not in the source: it is E2Coop's guard against planning backwards,
//             shared so all three planners fly under the same rules; without it a member pushed
//             ahead of an obstacle as fast as itself (obstacle on side, v_obs = 10) fled in front
//             of it for 55 s and the flight missed its 120 s limit.
//   fitness   f(x) = |x - g_i|, minimised (the negative distance, maximised).
//   update    v <- w v + mu1 (pbest - x) + mu2 (gbest - x) + F(x),  mu1, mu2 ~ U[0, c] per
//             particle and iteration (pso.hpp's convention, scalar coefficients);
//             |v| <= l_max (the particle moves at most one step's reach per iteration);
//             x <- P_R(x + v), P_R the projection onto R_i in polar coordinates about p_i
//             (clamp the step length to [l_min, l_max], the direction to the cone);
//             when P_R moved the particle, v becomes the displacement actually made.
//   force     F(x) = sum over sources s within R_s of k_s (1/d - 1/R_s) (x - s)/d,
//             d = max(|x - s|, d_floor), with two source classes of the same law:
//             obstacles (k_o = obstacle_gain, R_o = obstacle_range) at their positions one step
//             ahead (o_j + v_j dt, when the member reaches its candidate), and the other members
//             (k_u = member_gain, R_u = member_range) at their positions one step ahead at
//             constant velocity (p_k + v_k dt u(h_k): no member knows the others' plans).
//             Units: k in m^2, so k/d is a displacement per iteration in m.
//   init      particles uniform in R_i (polar box); particle 0 at the straight continuation
//             (h_i, l_max), particle 1 at the direction to g_i clamped to R_i; initial velocities
//             uniform in +/- initial_velocity * l_max per axis; personal bests start at +inf and
//             the initial positions are evaluated (as pso.hpp).
//   choice    the particle whose CURRENT position has the best fitness after the last iteration.
//             Not the remembered gbest: the fitness has no obstacle term, so the remembered best
//             is always the point of R_i nearest the goal and the force field would never reach
//             the flight. In Parker et al. the drone is where its particle is after the update,
//             force field included; this is the same rule for the one particle the member flies.
//             In expectation a particle settles where c (gbest - x) + F(x) = 0, i.e. at
//             gbest + 2F/c: the flown step is the step toward the goal displaced by the force
//             field, plus the scatter of a swarm that has not converged (the zigzag the E2Coop
//             paper reports).
//   arc       from the chosen point q (direction phi_q, distance l_q from p_i): length
//             l = clamp(l_q, l_min, l_max), initial heading omega = h_i + clamp(phi_q - h_i,
//             +/- dOmega_max) (a heading jump, as E2Coop's arcs may have), curvature
//             kappa = 2 (phi_q - omega) / l clamped to +/- kappa_max, so the chord of the arc
//             points at q (exactly, within Phi) and its end is at distance ~l.
//
// Safety requirement (fair_safety = 1, the default; docs/baselines.md "Fair baselines"): the
// obstacle force field below is the calibrated one moved out to D_j = d_obs + r_j + uav_radius
// (distances enter it as |x - s_j| - (D_j - calibrated_clearance)), and candidates are ranked by
// the requirement first (next_position::SafetyRequirement: inside D_j infeasible, a body contact
// worst). fair_safety = 0 is the calibrated paper behaviour described here, from the obstacle's
// centre, d_obs and the radius ignored (benchmarks/planners.yaml's -paper configurations).
//
// Determinism: one Rng stream per member (Rng::derive(seed, member)); members are planned from the
// same snapshot, so the flight does not depend on planning order; same seed, same flight.
//
// Defaults (see the parameter table in ffpso.cpp for ranges), calibrated on seeds 1-3 against the
// E2Coop paper's observations of FFPSO (BASELINES.md: ~26 m from the obstacle, ~0.5 m between
// members, energy several times E2Coop's, zigzag):
//   particles 24, iterations 6, inertia 0.5, acceleration 1, initial_velocity 0.1: E2Coop's search
//     budget and PSO constants, so the comparison is at equal cost.
//   max_heading_jump_deg 45: FFPSO is a waypoint method (the E2Coop paper: "discrete way points ...
//     independent from each other"), with no turn bound of its own; 45 deg per 0.2 s step bounds it
//     to forward flight. With E2Coop's 15 deg the front member could not turn away in time from
//     D_a = 30 m (closest approach ~21 m at v_obs = 0). max_curvature 0.1 1/m: E2Coop's.
//   max_course_deviation_deg 75: E2Coop's value (see "reach").
//   min_speed_ratio 0.8: the shared guidance's speed band (v_s * (1 - 0.2)); the force field may
//     slow a member, but not to a hover in front of an obstacle (the APF local minimum).
//   obstacle_gain 200 m^2, obstacle_range 60 m: at D_a = 30 m the push is 200 (1/30 - 1/60) =
//     3.3 m per iteration, more than one step's reach, so the force field decides the step as soon
//     as avoidance starts; closest approach 26.3 / 25.1 / 22.7 m at v_obs = 0 / 2 / 4 (front,
//     seed 1). 100 m^2 let the head-on member come within 1.3 m (its push along the line of
//     approach only slows it until noise breaks the symmetry); a longer range only added energy.
//   member_gain 30 m^2, member_range 10 m: the weakest member field (of 5-300 m^2 x 5-20 m) with
//     no collision over both scenarios, v_obs 0-10, seeds 1-3; weaker ones let members end the
//     avoidance side by side (0.1-0.5 m), and the shared NOMINAL guidance, which does not separate
//     members, then flew them into each other.
//   distance_floor 0.1 m: keeps 1/d finite; below the bodies' size, so it never decides a flight.
// Measured against the targets: closest obstacle approach 26 m at v_obs = 0 falling to 16 m at
// v_obs = 10 (front; D_a = 30 m leaves no time to hold 26 m against a fast head-on obstacle, cf.
// E2COOP-SPEC section 8), 7 m on side at v_obs = 10 (the member pushed along the obstacle's
// velocity, the failure the E2Coop paper describes); closest members 4-10 m, not 0.5 m (0.5 m would
// be a body contact with uav_radius 0.3 m); turning energy about 2x E2Coop's, not 5x.
#include <cstdint>
#include <vector>

#include "e2coop/params.hpp"
#include "e2coop/planners/safety_requirement.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/swarm_view.hpp"

namespace e2coop {

struct FFPSOParams {
  int particles;
  int iterations;
  double inertia;
  double acceleration;
  double initial_velocity;
  double obstacle_gain;
  double obstacle_range;
  double member_gain;
  double member_range;
  double distance_floor;
  double max_heading_jump_deg;
  double max_curvature;
  double max_course_deviation_deg;
  double min_speed_ratio;
  int fair_safety;
  double calibrated_clearance;
};

class FFPSO {
 public:
  using Params = FFPSOParams;
  static const ParamTable<Params>& parameters();

  FFPSO();
  void configure(const Params& params) { params_ = params; }
  const Params& params() const { return params_; }
  void reset(const PlanningContext& context, std::uint64_t seed);
  void plan(const SwarmView& view, std::vector<Arc>& arcs);

  /// The force field F(x) of the given obstacle and member sources (positions one step ahead).
  Vec2 force(const Vec2& x, const std::vector<next_position::Body>& obstacles,
             const std::vector<Vec2>& members) const;
  /// Member i's goal g_i = destination + formation offset.
  Vec2 goal(std::size_t member) const;
  /// Plans one member's arc (exposed for tests): `previous` is the arc it flew last step.
  Arc planMember(const UavState& member, const Arc& previous, const Vec2& goal,
                 const std::vector<next_position::Body>& obstacles,
                 const std::vector<Vec2>& members, Rng& rng) const;

 private:
  Params params_;
  PlanningContext context_;
  std::vector<Rng> rngs_;  ///< one stream per member: results do not depend on planning order
};

}  // namespace e2coop

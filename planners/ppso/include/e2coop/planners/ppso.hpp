#pragma once
// PPSO, the second baseline of the E2Coop paper, as a pure algorithm core.
//
// Source: Cai and Yang, "A potential field-based PSO approach for cooperative target searching of
// multi-robots", WCICA 2014 (and their 2013 Int. J. Control paper on dynamic parameter tuning):
// the potential field is the PSO fitness function and each robot plans its own motion, with no
// global coordination. The E2Coop paper (Simulation Setup): "A smoothing field in APF is introduced
// in order to smooth the trajectories of UAVs. Then, PSO is adopted to find the optimal
// trajectories on APF. The fitness value of particles is just the field intensity."
//
// Reading (BASELINES.md's): per avoiding member i and step, the particles are candidate next
// positions within reach of one step, and the fitness is the field intensity there.
//
//   goal      g_i = d + o_i: the member's own destination (swarm destination d plus its formation
//             offset o_i).
//   reach     R_i = { p_i + l u(h_i + a) : l in [l_min, l_max], a in [a_lo, a_hi] }, searched as
//             the box xi = [a, l] by pso::minimise (the project's seeded PSO); l_max = v_s dt,
//             l_min = min_speed_ratio * l_max, h_i the current heading; [a_lo, a_hi] is the cone
//             |a| <= Phi = dOmega_max + kappa_max l_min / 2 intersected with the course limit
//             |h_i + a - course_i| <= max_course_deviation (course_i = direction p_i -> g_i; when
//             they do not meet, a = -/+Phi, turning back at full rate). The course limit is not in
//             the source: it is E2Coop's guard against planning backwards, shared by all three.
//   fitness   U(q) = U_att(q) + U_obs(q) + U_uav(q) + U_smooth(q), minimised, with
//     U_att(q)    = k_a |q - g_i|                                  (conic attraction; its pull has
//                   the same strength k_a everywhere, so far goals do not swamp the repulsion)
//     U_obs(q)    = sum_j k_o / 2 (1/d_j - 1/rho_o)^2 for d_j < rho_o, else 0,
//                   d_j = max(|q - (o_j + v_j dt)|, d_floor)        (Khatib's FIRAS repulsion; the
//                   obstacle where it is when the member reaches q)
//     U_uav(q)    = sum_{k != i} k_u / 2 (1/d_k - 1/rho_u)^2 for d_k < rho_u, else 0,
//                   d_k = max(|q - (p_k + v_k dt u(h_k))|, d_floor) (the other members where they
//                   will be at constant velocity: each member plans alone, without their plans)
//     U_smooth(q) = k_s / 2 |q - q_ahead|^2 / l_max^2,  q_ahead = p_i + l_max u(h_i)
//                   (the smoothing field: a quadratic bowl on the straight continuation of the
//                   member's motion; on the reach circle it is k_s (1 - cos a), so it penalises a
//                   deviation a from the current heading, and speed changes a little)
//   PSO       pso::minimise<2> (v <- w v + mu1 (pbest - xi) + mu2 (gbest - xi), mu ~ U[0, c],
//             clamping at the box, personal bests from +inf, initial positions evaluated); seeds:
//             the straight continuation [0, l_max] and the direction to the goal clamped to the
//             box.
//   arc       from gbest [a, l]: initial heading omega = h_i + clamp(a, +/- dOmega_max) (a heading
//             jump, as E2Coop's arcs may have), curvature kappa = 2 (a - (omega - h_i)) / l clamped
//             to +/- kappa_max, length l: the chord of the arc points at the chosen position.
//
// Safety requirement (fair_safety = 1, the default; docs/baselines.md "Fair baselines"): the
// obstacle U_obs below is the calibrated one moved out to D_j = d_obs + r_j + uav_radius
// (distances enter it as |x - s_j| - (D_j - calibrated_clearance)), and candidates are ranked by
// the requirement first (next_position::SafetyRequirement: inside D_j infeasible, a body contact
// worst). fair_safety = 0 is the calibrated paper behaviour described here, from the obstacle's
// centre, d_obs and the radius ignored (benchmarks/planners.yaml's -paper configurations).
//
// Determinism: one Rng stream per member (Rng::derive(seed, member)); all members plan from the
// same snapshot; same seed, same flight.
//
// Defaults (ranges in the parameter table in ppso.cpp), calibrated on seeds 1-3 against the E2Coop
// paper's observations of PPSO (BASELINES.md: ~16 m from the obstacle, ~0.5 m between members):
//   particles 24, iterations 6, inertia 0.5, acceleration 1, initial_velocity 0.1: E2Coop's search
//     budget and PSO constants (equal cost).
//   max_heading_jump_deg 45: a waypoint method without a turn bound of its own, bounded to forward
//     flight (as FFPSO); max_curvature 0.1 1/m: E2Coop's. max_course_deviation_deg 75: E2Coop's.
//   min_speed_ratio 0.8: the shared guidance's speed band (v_s * (1 - 0.2)).
//   attraction_gain 1 per m: the unit of the field; the other gains are relative to it.
//   obstacle_gain 2e4 m^2, obstacle_range 60 m: the repulsion's pull, k_o (1/d - 1/rho_o) / d^2,
//     equals the attraction's at d ~ 23 m; closest approach 14-18 m at v_obs = 0-4 (front,
//     seeds 1-3, mean 16.2 m: the paper's 16 m). 1e4 gave 12-14 m, 4e4 gave 18-23 m.
//   member_gain 500 m^2, member_range 20 m (below the formation's 23.5 m spacing, so the formation
//     itself is not pushed apart): the weakest member field of those tried (20-500 m^2 x 10-20 m)
//     with no collision over both scenarios, v_obs 0-10, seeds 1-3 (weaker ones left members
//     side by side at the end of the avoidance, and the shared NOMINAL guidance flew them into each
//     other).
//   smoothing_gain 3: a 45 deg deviation costs 0.88, against 0.59 of attraction lost by a 45 deg
//     step off a goal straight ahead; with 1 or 0 the closest approach grows (mean 19-21 m, off
//     the paper's 16 m), with 10 it falls to 13 m.
//   distance_floor 0.1 m: keeps 1/d finite; below the bodies' size.
// Measured against the targets: closest obstacle approach 18 m at v_obs = 0 falling to 11 m at
// v_obs = 10 (front; D_a = 30 m, cf. E2COOP-SPEC section 8), 5 m on side at v_obs = 10; closest
// members 2-13 m. The trajectories are NOT "very zigzag" here: the PSO converges on a smooth field,
// total turning is at or below E2Coop's, and the smoothing field does not lower it in the closed
// loop (seeds 1-3, both scenarios, v_obs 0-10: 119 rad with k_s = 3, 114 rad with k_s = 0); it
// spreads and delays the avoidance turn, which is what the tests assert, per step.
#include <cstdint>
#include <vector>

#include "e2coop/params.hpp"
#include "e2coop/planners/safety_requirement.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/swarm_view.hpp"

namespace e2coop {

struct PPSOParams {
  int particles;
  int iterations;
  double inertia;
  double acceleration;
  double initial_velocity;
  double attraction_gain;
  double obstacle_gain;
  double obstacle_range;
  double member_gain;
  double member_range;
  double smoothing_gain;
  double distance_floor;
  double max_heading_jump_deg;
  double max_curvature;
  double max_course_deviation_deg;
  double min_speed_ratio;
  int fair_safety;
  double calibrated_clearance;
};

/// The field whose intensity is PPSO's fitness, for one member and step.
class PPSOField {
 public:
  /// `obstacles` and `members` are the sources one step ahead; `ahead` is q_ahead and `step` is
  /// l_max; `context` gives the safety requirement the fair configuration moves U_obs out to.
  PPSOField(const PPSOParams& params, const PlanningContext& context, const Vec2& goal,
            const std::vector<next_position::Body>& obstacles, const std::vector<Vec2>& members,
            const Vec2& ahead, double step);

  double attraction(const Vec2& q) const;
  double obstacleRepulsion(const Vec2& q) const;
  double memberRepulsion(const Vec2& q) const;
  double smoothing(const Vec2& q) const;
  /// U(q), the sum of the four terms.
  double operator()(const Vec2& q) const;

 private:
  /// One FIRAS source at distance n (already shifted, see fieldShift).
  double firas(double n, double gain, double range) const;
  const PPSOParams& params_;
  const PlanningContext& context_;
  Vec2 goal_;
  const std::vector<next_position::Body>& obstacles_;
  const std::vector<Vec2>& members_;
  Vec2 ahead_;
  double inv_step2_;
};

class PPSO {
 public:
  using Params = PPSOParams;
  static const ParamTable<Params>& parameters();

  PPSO();
  void configure(const Params& params) { params_ = params; }
  const Params& params() const { return params_; }
  void reset(const PlanningContext& context, std::uint64_t seed);
  void plan(const SwarmView& view, std::vector<Arc>& arcs);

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

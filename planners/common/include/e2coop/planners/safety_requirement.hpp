#pragma once
// The safety requirement the baselines keep in their fair configuration (docs/baselines.md,
// "Fair baselines"): D_obs (PlanningContext::d_obs) measured from an obstacle's body SURFACE, so a
// member's centre keeps
//
//   D_j = d_obs + r_j + r_uav        (r_j = ObstacleState::radius, r_uav =
//   PlanningContext::uav_radius)
//
// from obstacle j's centre, and it never steps into a body it can see (a perceived obstacle, or a
// building of PlanningContext::world). A candidate next position q is judged by its violation
//
//   V(q) = max_j (D_j - |q - s_j|)+ + kContactWeight * [ max_j (r_j + r_uav - |q - s_j|)+
//                                                        + (-staticClearance(q, r_uav))+ ]
//
// (s_j the obstacle one step ahead, where it is when the member gets to q): 0 when q keeps the
// requirement; a body contact outweighs any D_obs shortfall. Candidates are ranked by
// constrainedFitness (Deb's feasibility rule as one scalar): every feasible candidate by its own
// fitness before every infeasible one, those by their violation, so a member that cannot keep D_obs
// (the obstacle came too close too fast) takes the candidate that comes least inside it.

#include <algorithm>
#include <vector>

#include "e2coop/params.hpp"
#include "e2coop/swarm_view.hpp"

namespace e2coop::next_position {

/// An obstacle as the baselines plan against it: its centre one step ahead and its body radius.
struct Body {
  Vec2 position{0, 0};
  double radius = 0.0;
};

/// The centre-to-centre distance the requirement asks of a member from a body of `radius`.
inline double requiredDistance(const PlanningContext& context, double radius) {
  return context.d_obs + radius + context.uav_radius;
}

/// How far a baseline's fair configuration moves its calibrated obstacle field outward, so that the
/// field, which kept `calibrated` m from a small obstacle's centre in the paper's scenarios, keeps
/// D_j instead: distances to the obstacle enter the field as |q - s_j| - shift. 0 in the paper
/// configuration (`fair` false): the field as calibrated, from the obstacle's centre.
inline double fieldShift(const PlanningContext& context, const Body& obstacle, bool fair,
                         double calibrated) {
  return fair ? requiredDistance(context, obstacle.radius) - calibrated : 0.0;
}

/// `table` with the two parameters every baseline declares for the requirement: `fair_safety`
/// (1 fair, the default; 0 the calibrated paper behaviour) and `calibrated_clearance`.
template <class P>
ParamTable<P> withSafetyRequirement(ParamTable<P> table, double calibrated_clearance) {
  table
      .add("fair_safety", &P::fair_safety, 1, 0, 1,
           "1: keep safety.d_obs from the obstacle's surface (obstacle field moved out to "
           "d_obs + radius + uav_radius, steps inside it infeasible); 0: the paper's calibrated "
           "behaviour (obstacle field from the centre, d_obs and radius ignored)")
      .add("calibrated_clearance", &P::calibrated_clearance, calibrated_clearance, 0.0, 1e4,
           "m: the clearance the calibrated obstacle field keeps from a small obstacle's centre; "
           "fair_safety moves the field out by d_obs + radius + uav_radius minus this");
  return table;
}

class SafetyRequirement {
 public:
  static constexpr double kContactWeight = 1e3;
  /// Above any fitness of the baselines (their fields stay below 1e9 at the distance floor).
  static constexpr double kInfeasible = 1e12;

  /// `enforced` false (the paper configuration): rank() passes every fitness through.
  SafetyRequirement(const PlanningContext& context, const std::vector<Body>& obstacles,
                    bool enforced)
      : context_(context), obstacles_(obstacles), enforced_(enforced) {}

  double violation(const Vec2& q) const {
    double shortfall = 0.0, contact = 0.0;
    for (const Body& o : obstacles_) {
      const double d = (q - o.position).norm();
      shortfall = std::max(shortfall, requiredDistance(context_, o.radius) - d);
      contact = std::max(contact, o.radius + context_.uav_radius - d);
    }
    if (context_.world != nullptr && context_.world->hasStaticObstacles())
      contact += std::max(0.0, -context_.world->staticClearance(q, context_.uav_radius));
    return shortfall + kContactWeight * contact;
  }

  static double constrainedFitness(double fitness, double violation) {
    return violation > 0.0 ? kInfeasible + violation : fitness;
  }
  /// The fitness a baseline ranks candidate q by: constrainedFitness when enforced.
  double rank(const Vec2& q, double fitness) const {
    return enforced_ ? constrainedFitness(fitness, violation(q)) : fitness;
  }

 private:
  const PlanningContext& context_;
  const std::vector<Body>& obstacles_;
  bool enforced_;
};

}  // namespace e2coop::next_position

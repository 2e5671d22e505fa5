#pragma once
// Pieces shared by the planners that choose a member's next position (FFPSO, PPSO): the snapshot
// of where everyone will be one step ahead, and the arc that flies toward a chosen point.

#include <algorithm>
#include <cmath>
#include <vector>

#include "e2coop/arc.hpp"
#include "e2coop/planners/safety_requirement.hpp"
#include "e2coop/swarm_view.hpp"

namespace e2coop::next_position {

inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// The arc of `length` from `start` whose chord points along heading + offset: the heading jump
/// at the junction takes what it can (|omega - heading| <= max_jump) and the curvature
/// (|kappa| <= max_curvature) turns the rest over the arc, 2 (offset - jump) / length.
inline Arc arcToward(const Vec2& start, double heading, double offset, double length,
                     double max_jump, double max_curvature) {
  const double omega = std::clamp(offset, -max_jump, max_jump);
  const double kappa =
      length > 0.0 ? std::clamp(2.0 * (offset - omega) / length, -max_curvature, max_curvature)
                   : 0.0;
  return {start, wrapAngle(heading + omega), kappa, length};
}

/// Calls plan(i, obstacles, others) for every avoiding member i, with every perceived obstacle's
/// body where it will be after `dt` at its velocity and every other member where it will be after
/// `dt` flying straight on.
template <class PlanMember>
void forEachAvoiding(const SwarmView& view, double dt, PlanMember&& plan) {
  std::vector<Body> obstacles;
  for (const auto& o : view.obstacles) obstacles.push_back({o.position + o.velocity * dt, o.radius});
  std::vector<Vec2> ahead;
  for (const auto& m : view.members) ahead.push_back(m.position + m.speed * dt * unit(m.heading));
  std::vector<Vec2> others;
  for (std::size_t i = 0; i < view.members.size(); ++i) {
    if (view.modes[i] != Mode::Avoiding) continue;
    others.clear();
    for (std::size_t k = 0; k < ahead.size(); ++k)
      if (k != i) others.push_back(ahead[k]);
    plan(i, obstacles, others);
  }
}

}  // namespace e2coop::next_position

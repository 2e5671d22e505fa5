#include "e2coop/planners/e2coop_adjustment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "e2coop/closest_approach.hpp"

namespace e2coop {

double pathsClosest(const Vec2& a_start, const std::vector<Vec2>& a, const Vec2& b_start,
                    const std::vector<Vec2>& b, bool continuous) {
  if (a.size() != b.size())
    throw std::invalid_argument("pathsClosest: the two paths must have as many steps");
  double least = std::numeric_limits<double>::infinity();
  const std::size_t steps = a.size();
  for (std::size_t h = 0; h < steps; ++h) {
    const double end = (a[h] - b[h]).norm();
    if (!continuous) {
      least = std::min(least, end);
      continue;
    }
    const Vec2& a0 = h == 0 ? a_start : a[h - 1];
    const Vec2& b0 = h == 0 ? b_start : b[h - 1];
    const double over = closestOffset(a0, a[h], b0, b[h]).norm();
    least = std::min(least, h == 0 && over >= (a0 - b0).norm() ? end : over);
  }
  return least;
}

bool movesAway(const AdjustmentInput& a, const AdjustmentInput& b) {
  constexpr double kDistanceTie = 1e-6, kSpeedTie = 1e-9;
  if (std::abs(a.obstacle_distance - b.obstacle_distance) > kDistanceTie)
    return a.obstacle_distance > b.obstacle_distance;
  if (std::abs(a.speed - b.speed) > kSpeedTie) return a.speed > b.speed;
  return a.id > b.id;
}

std::vector<double> levelAdjustments(const std::vector<AdjustmentInput>& members, double d_v2v,
                                     bool scaled, double gain) {
  std::vector<double> delta(members.size(), 0.0);
  for (std::size_t i = 0; i < members.size(); ++i) {
    const AdjustmentInput& a = members[i];
    if (!(a.level > 0.0)) continue;  // outside every field: no contour to move to
    for (std::size_t j = 0; j < members.size(); ++j) {
      if (j == i) continue;
      const AdjustmentInput& b = members[j];
      const double missing = d_v2v - (a.position - b.position).norm();
      if (missing <= 0.0) continue;
      double magnitude = missing / a.level;
      if (scaled) magnitude *= gain * a.gradient_norm * 0.5 * (a.level + b.level);
      delta[i] += movesAway(a, b) ? -magnitude : magnitude;
    }
  }
  return delta;
}

}  // namespace e2coop

#pragma once
// The closest approach of two points moving linearly over one interval: the primitive of every
// continuous check (the simulator's collision metrics, the planners' separation tests). With r0
// the offset between the points at the interval's start and dr its change over the interval, the
// offset at fraction s of the interval is r0 + s dr.

#include <algorithm>
#include <cmath>

#include "e2coop/types.hpp"

namespace e2coop {

/// The s in [0, 1] at which |r0 + s dr| is least (0 when the offset does not change).
inline double closestApproachFraction(const Vec2& r0, const Vec2& dr) {
  const double dd = dr.squaredNorm();
  return dd > 0.0 ? std::clamp(-r0.dot(dr) / dd, 0.0, 1.0) : 0.0;
}

/// The least offset r0 + s dr over s in [0, 1].
inline Vec2 closestOffset(const Vec2& r0, const Vec2& dr) {
  return r0 + closestApproachFraction(r0, dr) * dr;
}

/// The least offset of two points moving linearly from a0 to a1 and from b0 to b1.
inline Vec2 closestOffset(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const Vec2 r0 = a0 - b0;
  return closestOffset(r0, (a1 - b1) - r0);
}

/// Whether an offset moving linearly from r0 to r1 stays beyond `far` on one side, in x or in y,
/// throughout (then its closest approach is beyond `far`): a test of four comparisons that
/// settles most far pairs before closestOffset is worked out. Conservative up to rounding: pass
/// a `far` a hair above the distance that matters.
inline bool apartOnOneSide(const Vec2& r0, const Vec2& r1, double far) {
  return (r0.x() > far && r1.x() > far) || (r0.x() < -far && r1.x() < -far) ||
         (r0.y() > far && r1.y() > far) || (r0.y() < -far && r1.y() < -far);
}

/// 3-D: the surface distance from a member (a sphere of `member_radius` about its centre) to an
/// obstacle whose centre is `horizontal` and `dz` away: a sphere of `radius` (half_height 0) or a
/// vertical cylinder of it, half_height above and below its centre. Vertical offsets count
/// `z_scale` times (the safeguard's metric, d_obs / d_obs_vertical; 1 for the true distance).
inline double surfaceDistance3(const Vec2& horizontal, double dz, double radius, double half_height,
                               double member_radius, double z_scale) {
  if (half_height > 0.0) {
    const double h = std::max(0.0, horizontal.norm() - radius);
    const double v = std::max(0.0, std::abs(dz) - half_height) * z_scale;
    return std::sqrt(h * h + v * v) - member_radius;
  }
  return std::sqrt(horizontal.squaredNorm() + dz * dz * z_scale * z_scale) - radius -
         member_radius;
}

}  // namespace e2coop

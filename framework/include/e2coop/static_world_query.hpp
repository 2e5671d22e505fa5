#pragma once
// What a planner core may ask of the world's static geometry (buildings): the narrow interface in the
// core library that keeps FCL out of the cores. The framework's World (world.hpp) implements it with
// FCL; a test or another host may implement it with anything else.

#include <vector>

#include "e2coop/types.hpp"

namespace e2coop {

class StaticWorldQuery {
 public:
  virtual ~StaticWorldQuery() = default;

  /// Distance from a point (a sphere of `radius` around it) to the nearest static obstacle's
  /// surface; +infinity when there are none.
  virtual double staticClearance(const Vec2& point, double radius = 0.0) const = 0;
  virtual bool hasStaticObstacles() const = 0;

  /// The nearest static surface seen from `point`, as the half-plane clearance(q) ~
  /// (q - surface) . normal: for a convex obstacle a lower bound of the clearance near `point`.
  struct SurfaceHalfPlane {
    Vec2 surface{0, 0};  ///< nearest point of the surface
    Vec2 normal{1, 0};   ///< unit, away from the obstacle (central differences, 5 cm)
    double clearance = 0.0;
  };
  /// One half-plane per static obstacle whose surface is within `max_clearance` of `point` (those
  /// the point is inside of are left out).
  virtual std::vector<SurfaceHalfPlane> nearbySurfaces(const Vec2& point,
                                                       double max_clearance) const = 0;
};

}  // namespace e2coop

#pragma once
// The collision world: FCL bodies for members (spheres), point obstacles (small spheres) and static
// obstacles (boxes, cylinders, spheres), with a dynamic AABB tree broadphase. FCL stays behind this
// interface.

#include <memory>
#include <vector>

#include "e2coop/scenario.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

/// A pair of bodies in contact. Kinds: member, obstacle (dynamic, point-like), static.
struct Contact {
  enum class Kind { Member, Obstacle, Static };
  Kind kind_a, kind_b;
  int index_a, index_b;
};

class World {
 public:
  /// Builds the static geometry of the scenario and one body per member and obstacle. All bodies are
  /// given a vertical extent so that 2-D positions place them in one plane (z = 0).
  World(const Scenario& scenario);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Moves the member and obstacle bodies and refits the broadphase.
  void update(const std::vector<UavState>& members, const std::vector<ObstacleState>& obstacles);

  /// Every pair of bodies that intersect (member-member, member-obstacle, member-static).
  std::vector<Contact> contacts() const;

  /// Distance from a point (a sphere of `radius` around it) to the nearest static obstacle's
  /// surface; +infinity when there are none. Through the static broadphase.
  double staticClearance(const Vec2& point, double radius = 0.0) const;
  bool hasStaticObstacles() const;

  /// The nearest static surface seen from `point`, as the half-plane clearance(q) ~
  /// (q - surface) . normal: for a convex obstacle a lower bound of the clearance near `point`.
  struct SurfaceHalfPlane {
    Vec2 surface{0, 0};  ///< nearest point of the surface
    Vec2 normal{1, 0};   ///< unit, away from the obstacle (central differences, 5 cm)
    double clearance = 0.0;
  };
  /// One half-plane per static obstacle whose surface is within `max_clearance` of `point` (those
  /// the point is inside of are left out), from FCL's nearest points.
  std::vector<SurfaceHalfPlane> nearbySurfaces(const Vec2& point, double max_clearance) const;

  std::size_t memberCount() const;
  std::size_t obstacleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace e2coop

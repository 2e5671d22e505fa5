#pragma once
// The collision world: FCL bodies for members (spheres), point obstacles (small spheres) and static
// obstacles (boxes, cylinders, spheres), with a dynamic AABB tree broadphase. FCL stays behind this
// interface. Planner cores see it only as a StaticWorldQuery (static_world_query.hpp).

#include <memory>
#include <vector>

#include "e2coop/scenario.hpp"
#include "e2coop/static_world_query.hpp"
#include "e2coop/types.hpp"

namespace e2coop {

/// A pair of bodies in contact. Kinds: member, obstacle (dynamic, point-like), static.
struct Contact {
  enum class Kind { Member, Obstacle, Static };
  Kind kind_a, kind_b;
  int index_a, index_b;
};

class World final : public StaticWorldQuery {
 public:
  /// Builds the static geometry of the scenario and one body per member and obstacle. All bodies are
  /// given a vertical extent so that 2-D positions place them in one plane (z = 0).
  World(const Scenario& scenario);
  ~World() override;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Moves the member and obstacle bodies and refits the broadphase.
  void update(const std::vector<UavState>& members, const std::vector<ObstacleState>& obstacles);

  /// Every pair of bodies that intersect (member-member, member-obstacle, member-static).
  std::vector<Contact> contacts() const;

  /// StaticWorldQuery, through the static broadphase and FCL's nearest points.
  double staticClearance(const Vec2& point, double radius = 0.0) const override;
  bool hasStaticObstacles() const override;
  std::vector<SurfaceHalfPlane> nearbySurfaces(const Vec2& point,
                                               double max_clearance) const override;

  std::size_t memberCount() const;
  std::size_t obstacleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace e2coop

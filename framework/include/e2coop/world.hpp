#pragma once
// The collision world: FCL bodies for members (spheres), point obstacles (small spheres) and static
// obstacles (boxes, cylinders, spheres), with a dynamic AABB tree broadphase. FCL stays behind this
// interface. Planner cores see it only as a StaticWorldQuery (static_world_query.hpp).

#include <limits>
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
  /// Builds the static geometry of the scenario and one body per member and obstacle. In 2-D every
  /// body is centred on the plane z = 0; in 3-D each is at its altitude (a building on its base).
  World(const Scenario& scenario);
  ~World() override;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Moves the member and obstacle bodies and refits the broadphase.
  void update(const std::vector<UavState>& members, const std::vector<ObstacleState>& obstacles);

  /// Every pair of bodies that intersect (member-member, member-obstacle, member-static).
  std::vector<Contact> contacts() const;

  /// StaticWorldQuery, through the static broadphase and FCL's nearest points. In a 3-D scenario
  /// these see every building as its footprint, a column through every altitude (the planners
  /// plan in the plane: a conservative view); contacts() and sweptClearance() are 3-D.
  double staticClearance(const Vec2& point, double radius = 0.0) const override;
  bool hasStaticObstacles() const override;
  std::vector<SurfaceHalfPlane> nearbySurfaces(const Vec2& point,
                                               double max_clearance) const override;

  /// What a body of `radius` meets flying `arc` (at constant speed along it), building by
  /// building, checked conservatively: a building's clearance c(p) (the distance of the body's
  /// centre to its surface, 0 inside) changes by at most the distance flown, so over a piece of
  /// the arc of length l between samples c_a and c_b it is at least (c_a + c_b - l) / 2. Pieces
  /// are halved until that bound settles the question: a piece whose bound is below `radius` is
  /// halved until a sample touches (or the piece is shorter than 1 mm: then the bound counts),
  /// and one whose bound could beat `known` (the least surface distance found so far, m) by more
  /// than max(1 cm, 1 % of it) is halved until it cannot. So no contact is missed and the least
  /// surface distance is found to that tolerance (never above it by more).
  struct SweptContact {
    int building;  ///< index in Scenario::static_obstacles
    double s;      ///< arc length at which the contact was first found, m
    double surface;  ///< the least c - radius found for this building, m (< 0)
  };
  struct SweptClearance {
    double surface = std::numeric_limits<double>::infinity();  ///< least c - radius found, m
    std::vector<SweptContact> contacts;  ///< every building the body touched, by index
  };
  /// `altitude` (3-D) is the body's at the arc's start; it climbs arc.climb per metre of the arc.
  SweptClearance sweptClearance(const Arc& arc, double radius, double known,
                                double altitude = 0.0) const;

  std::size_t memberCount() const;
  std::size_t obstacleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace e2coop

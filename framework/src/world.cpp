#include "e2coop/world.hpp"

#include "e2coop/arc.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace e2coop {
namespace {

using Object = fcl::CollisionObjectd;
using Manager = fcl::DynamicAABBTreeCollisionManagerd;

/// What a body is; stored as FCL user data so broadphase callbacks can classify contacts.
struct BodyTag {
  Contact::Kind kind;
  int index;
};

fcl::Transform3d placement(const Vec2& p, double yaw = 0.0, double z = 0.0) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(p.x(), p.y(), z);
  tf.linear() = fcl::AngleAxisd(yaw, fcl::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

std::shared_ptr<fcl::CollisionGeometryd> staticGeometry(const StaticObstacleSpec& s) {
  switch (s.shape) {
    case StaticObstacleSpec::Shape::Box:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case StaticObstacleSpec::Shape::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius, s.height);
    case StaticObstacleSpec::Shape::Sphere:
      return std::make_shared<fcl::Sphered>(s.radius);
  }
  throw std::logic_error("World: unsupported static obstacle shape");
}

/// 3-D: the height of the column a building's footprint stands for in the planners' queries
/// (centred on z = 0, so that every altitude a flight reaches is inside it), m.
constexpr double kFootprintHeight = 2e4;

/// 3-D: the building as its footprint, a column through every altitude (a sphere's is a
/// cylinder of its radius), for the queries of planners that plan in the plane.
std::shared_ptr<fcl::CollisionGeometryd> footprintGeometry(const StaticObstacleSpec& s) {
  switch (s.shape) {
    case StaticObstacleSpec::Shape::Box:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), kFootprintHeight);
    case StaticObstacleSpec::Shape::Cylinder:
    case StaticObstacleSpec::Shape::Sphere:
      return std::make_shared<fcl::Cylinderd>(s.radius, kFootprintHeight);
  }
  throw std::logic_error("World: unsupported static obstacle shape");
}

/// The altitude of a building's centre: 3-D, from its base (a sphere: its centre); 2-D, the
/// plane z = 0 through the middle of every building.
double centreAltitude(const StaticObstacleSpec& s, bool three_d) {
  if (!three_d) return 0.0;
  switch (s.shape) {
    case StaticObstacleSpec::Shape::Box:
      return s.altitude + 0.5 * s.size.z();
    case StaticObstacleSpec::Shape::Cylinder:
      return s.altitude + 0.5 * s.height;
    case StaticObstacleSpec::Shape::Sphere:
      return s.altitude;
  }
  return s.altitude;
}

/// A dynamic obstacle's body: a sphere, or (3-D) a vertical cylinder of its height.
std::shared_ptr<fcl::CollisionGeometryd> obstacleGeometry(double radius, double height) {
  if (height > 0.0) return std::make_shared<fcl::Cylinderd>(radius, height);
  return std::make_shared<fcl::Sphered>(radius);
}

struct ContactCollector {
  std::vector<Contact>* out;
};

bool collectContact(Object* a, Object* b, void* data) {
  const auto* ta = static_cast<const BodyTag*>(a->getUserData());
  const auto* tb = static_cast<const BodyTag*>(b->getUserData());
  // Obstacles pass through each other and through buildings: only contacts with members count.
  if (ta->kind != Contact::Kind::Member && tb->kind != Contact::Kind::Member) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(a, b, request, result);
  if (result.isCollision()) {
    static_cast<ContactCollector*>(data)->out->push_back(
        {ta->kind, tb->kind, ta->index, tb->index});
  }
  return false;  // keep going: we want every contact
}

struct DistanceSearch {
  double best = std::numeric_limits<double>::infinity();
};

bool nearestDistance(Object* a, Object* b, void* data, double& dist) {
  auto* search = static_cast<DistanceSearch*>(data);
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(a, b, request, result);
  search->best = std::min(search->best, result.min_distance);
  dist = search->best;
  return search->best <= 0.0;  // touching: nothing can be nearer
}

// FCL needs a body; a tiny sphere stands for a point.
constexpr double kPointRadius = 1e-6;

/// A sphere of `radius` (at least kPointRadius) at `point`, for distance queries.
std::unique_ptr<Object> probeAt(const Vec2& point, double radius) {
  auto probe = std::make_unique<Object>(std::make_shared<fcl::Sphered>(std::max(radius, kPointRadius)),
                                        placement(point));
  probe->computeAABB();
  return probe;
}

}  // namespace

struct World::Impl {
  std::vector<std::unique_ptr<Object>> members, obstacles, statics;
  /// 3-D: the buildings' footprints (footprintGeometry) for staticClearance and nearbySurfaces;
  /// empty in 2-D, where those queries take the buildings themselves.
  std::vector<std::unique_ptr<Object>> footprints;
  Manager footprint_manager;
  const std::vector<std::unique_ptr<Object>>& queried() const {
    return footprints.empty() ? statics : footprints;
  }
  Manager& queriedManager() { return footprints.empty() ? static_manager : footprint_manager; }
  std::vector<std::unique_ptr<BodyTag>> tags;
  Manager dynamic_manager, static_manager;

  Object* make(std::vector<std::unique_ptr<Object>>& bucket,
               std::shared_ptr<fcl::CollisionGeometryd> geometry, Contact::Kind kind, int index,
               const fcl::Transform3d& tf) {
    bucket.push_back(std::make_unique<Object>(std::move(geometry), tf));
    tags.push_back(std::make_unique<BodyTag>(BodyTag{kind, index}));
    bucket.back()->setUserData(tags.back().get());
    bucket.back()->computeAABB();
    return bucket.back().get();
  }
};

World::World(const Scenario& scenario) : impl_(std::make_unique<Impl>()) {
  const auto positions = scenario.initialPositions();
  const auto altitudes = scenario.initialAltitudes();
  const bool three_d = scenario.threeD();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    auto* o = impl_->make(impl_->members, std::make_shared<fcl::Sphered>(scenario.swarm.uav_radius),
                          Contact::Kind::Member, int(i), placement(positions[i], 0.0, altitudes[i]));
    impl_->dynamic_manager.registerObject(o);
  }
  for (std::size_t j = 0; j < scenario.obstacles.size(); ++j) {
    const auto& spec = scenario.obstacles[j];
    const double height = spec.shape == ObstacleSpec::Shape::Cylinder ? spec.height : 0.0;
    auto* o = impl_->make(impl_->obstacles, obstacleGeometry(spec.radius, height),
                          Contact::Kind::Obstacle, int(j),
                          placement(spec.position, 0.0, three_d ? spec.altitude : 0.0));
    impl_->dynamic_manager.registerObject(o);
  }
  for (std::size_t k = 0; k < scenario.static_obstacles.size(); ++k) {
    const auto& s = scenario.static_obstacles[k];
    auto* o = impl_->make(impl_->statics, staticGeometry(s), Contact::Kind::Static, int(k),
                          placement(s.center, s.yaw, centreAltitude(s, three_d)));
    impl_->static_manager.registerObject(o);
    if (three_d) {
      auto* f = impl_->make(impl_->footprints, footprintGeometry(s), Contact::Kind::Static, int(k),
                            placement(s.center, s.yaw));
      impl_->footprint_manager.registerObject(f);
    }
  }
  impl_->dynamic_manager.setup();
  impl_->static_manager.setup();
  impl_->footprint_manager.setup();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::update(const std::vector<UavState>& members,
                   const std::vector<ObstacleState>& obstacles) {
  if (members.size() != impl_->members.size() || obstacles.size() != impl_->obstacles.size()) {
    throw std::invalid_argument("World::update: body count differs from the scenario's");
  }
  for (std::size_t i = 0; i < members.size(); ++i) {
    impl_->members[i]->setTransform(placement(members[i].position, 0.0, members[i].altitude));
    impl_->members[i]->computeAABB();
  }
  for (std::size_t j = 0; j < obstacles.size(); ++j) {
    impl_->obstacles[j]->setTransform(placement(obstacles[j].position, 0.0, obstacles[j].altitude));
    impl_->obstacles[j]->computeAABB();
  }
  impl_->dynamic_manager.update();
}

std::vector<Contact> World::contacts() const {
  std::vector<Contact> out;
  ContactCollector collector{&out};
  impl_->dynamic_manager.collide(&collector, collectContact);
  if (!impl_->statics.empty()) {
    impl_->dynamic_manager.collide(&impl_->static_manager, &collector, collectContact);
  }
  return out;
}

double World::staticClearance(const Vec2& point, double radius) const {
  if (impl_->statics.empty()) return std::numeric_limits<double>::infinity();
  const double probe_radius = std::max(radius, kPointRadius);
  const auto probe = probeAt(point, radius);
  DistanceSearch search;
  impl_->queriedManager().distance(probe.get(), &search, nearestDistance);
  const double clearance = search.best + (probe_radius - radius);
  return std::max(clearance, 0.0);
}

std::vector<World::SurfaceHalfPlane> World::nearbySurfaces(const Vec2& point,
                                                           double max_clearance) const {
  std::vector<SurfaceHalfPlane> out;
  if (impl_->statics.empty()) return out;
  const auto probe = probeAt(point, 0.0);
  for (const auto& building : impl_->queried()) {
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    fcl::DistanceResultd result;
    fcl::distance(probe.get(), building.get(), request, result);
    const double clearance = result.min_distance + kPointRadius;
    if (!(result.min_distance > 0.0) || clearance > max_clearance) continue;
    const Vec2 surface(result.nearest_points[1].x(), result.nearest_points[1].y());
    const Vec2 away = point - surface;
    if (!(away.norm() > 1e-9)) continue;
    out.push_back({surface, away.normalized(), clearance});
  }
  return out;
}

World::SweptClearance World::sweptClearance(const Arc& arc, double radius, double known,
                                            double altitude) const {
  SweptClearance out;
  if (impl_->statics.empty()) return out;
  // 3-D: the body climbs arc.climb per metre of the arc, so it flies this far per metre (1 in
  // the plane, exactly).
  const double flown = arc.climb == 0.0 ? 1.0 : std::sqrt(1.0 + arc.climb * arc.climb);
  constexpr double kNone = std::numeric_limits<double>::infinity();
  constexpr double kShortestPiece = 1e-3;  // m
  constexpr int kMaxSamples = 4096;        // per building and arc: a bound on the work
  auto probe = probeAt(arc.start, 0.0);
  for (std::size_t k = 0; k < impl_->statics.size(); ++k) {
    const Object* building = impl_->statics[k].get();
    auto clearance = [&](double s) {
      const Vec2 p = arcPoint(arc, s);
      probe->setTransform(placement(p, 0.0, altitude + arc.climb * s));
      probe->computeAABB();
      fcl::DistanceRequestd request;
      fcl::DistanceResultd result;
      fcl::distance(probe.get(), building, request, result);
      return std::max(result.min_distance + kPointRadius, 0.0);
    };
    struct Piece {
      double s0, c0, s1, c1;
    };
    const double c0 = clearance(0.0), c1 = arc.length > 0.0 ? clearance(arc.length) : c0;
    double first_contact = c0 < radius ? 0.0 : c1 < radius ? arc.length : kNone;
    double least = kNone;  // this building's least surface distance found
    std::vector<Piece> pieces{{0.0, c0, arc.length, c1}};
    int samples = 2;
    while (!pieces.empty()) {
      const Piece p = pieces.back();
      pieces.pop_back();
      least = std::min(least, std::min(p.c0, p.c1) - radius);
      out.surface = std::min(out.surface, least);
      const double best = std::min(known, out.surface);
      const double length = (p.s1 - p.s0) * flown;
      const double lower = 0.5 * (p.c0 + p.c1 - length) - radius;  // m, surface
      const bool touched = std::min(p.c0, p.c1) < radius;
      const bool may_touch = lower < 0.0 && !touched;
      const bool may_beat = lower < best - std::max(0.01, 0.01 * best);
      if (!may_touch && !may_beat) continue;
      if (length < kShortestPiece || samples >= kMaxSamples) {
        least = std::min(least, lower);  // the bound counts: conservative
        out.surface = std::min(out.surface, least);
        if (lower < 0.0) first_contact = std::min(first_contact, p.s0);
        continue;
      }
      const double sm = 0.5 * (p.s0 + p.s1), cm = clearance(sm);
      ++samples;
      if (cm < radius) first_contact = std::min(first_contact, sm);
      // The later half first on the stack, so the earlier half is searched first.
      pieces.push_back({sm, cm, p.s1, p.c1});
      pieces.push_back({p.s0, p.c0, sm, cm});
    }
    if (first_contact > 0.0 && first_contact < kNone) {
      // The first contact to 1 mm: from the start (not touching), forward by the clearance left
      // (nothing nearer than that can touch) up to the first contact found.
      for (double s = 0.0; s < first_contact && samples < 2 * kMaxSamples; ++samples) {
        const double c = clearance(s);
        if (c < radius) {
          first_contact = s;
          break;
        }
        s += std::max((c - radius) / flown, kShortestPiece);
      }
    }
    if (first_contact < kNone) out.contacts.push_back({int(k), first_contact, least});
  }
  return out;
}

bool World::hasStaticObstacles() const { return !impl_->statics.empty(); }
std::size_t World::memberCount() const { return impl_->members.size(); }
std::size_t World::obstacleCount() const { return impl_->obstacles.size(); }

}  // namespace e2coop

// The collision world: which contacts are reported (member-member, member-obstacle, member-static
// for every shape) and which are not (obstacle-obstacle, obstacle-static), the static clearance
// against hand-computed distances, and update()'s argument checks.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "e2coop/scenario.hpp"
#include "e2coop/world.hpp"

namespace e2coop {
namespace {

using Kind = Contact::Kind;

// Two members at (0, 0) and (10, 0) with body radius 0.5, flying to (100, 0); extra YAML (obstacles,
// static_obstacles) is appended at the top level.
Scenario scenarioWith(const std::string& extra) {
  const std::string yaml = R"(name: world_test
swarm:
  formation: members
  members: [[0, 0], [10, 0]]
  uav_radius: 0.5
  destination: [100, 0]
)" + extra;
  return parseScenario(yaml, "world_test.yaml");
}

std::vector<UavState> members(const std::vector<Vec2>& positions) {
  std::vector<UavState> out;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    UavState s;
    s.id = static_cast<int>(i);
    s.position = positions[i];
    s.speed = 5.0;
    out.push_back(s);
  }
  return out;
}

std::vector<ObstacleState> obstacles(const std::vector<Vec2>& positions, double radius = 0.5) {
  std::vector<ObstacleState> out;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    ObstacleState s;
    s.id = static_cast<int>(i);
    s.position = positions[i];
    s.radius = radius;
    out.push_back(s);
  }
  return out;
}

// True when `contacts` holds the pair (ka, ia)-(kb, ib) in either order.
bool hasContact(const std::vector<Contact>& contacts, Kind ka, int ia, Kind kb, int ib) {
  return std::any_of(contacts.begin(), contacts.end(), [&](const Contact& c) {
    return (c.kind_a == ka && c.index_a == ia && c.kind_b == kb && c.index_b == ib) ||
           (c.kind_a == kb && c.index_a == ib && c.kind_b == ka && c.index_b == ia);
  });
}

bool involvesMember(const Contact& c) {
  return c.kind_a == Kind::Member || c.kind_b == Kind::Member;
}

// Static obstacles used for contacts and clearance, far from each other:
//   0: box centred at (50, 0), 10 x 2 (x 20 high), yawed 90 deg -> footprint x in [49, 51],
//      y in [-5, 5]
//   1: cylinder centred at (0, 50), radius 3, height 12
//   2: sphere centred at (-50, 0), radius 2
const char* const kStatics = R"(static_obstacles:
  - {type: box, center: [50, 0], size: [10, 2, 20], yaw_deg: 90}
  - {type: cylinder, center: [0, 50], radius: 3, height: 12}
  - {type: sphere, center: [-50, 0], radius: 2}
)";

const char* const kOneObstacle = R"(obstacles:
  - {position: [0, -30], speed: 0, heading_deg: 0, radius: 0.5}
)";

TEST(WorldContacts, NoneWhenApart) {
  World world(scenarioWith(std::string(kOneObstacle) + kStatics));
  EXPECT_EQ(world.memberCount(), 2u);
  EXPECT_EQ(world.obstacleCount(), 1u);
  EXPECT_TRUE(world.hasStaticObstacles());
  EXPECT_TRUE(world.contacts().empty());  // as built from the scenario
  world.update(members({{0, 0}, {1.1, 0}}), obstacles({{0, 1.1}}));
  EXPECT_TRUE(world.contacts().empty());  // 0.1 m gaps
}

TEST(WorldContacts, MemberMemberOverlapAfterUpdate) {
  World world(scenarioWith(kOneObstacle));
  EXPECT_TRUE(world.contacts().empty());
  world.update(members({{0, 0}, {0.9, 0}}), obstacles({{0, -30}}));  // radii 0.5 + 0.5 > 0.9
  const auto contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 0, Kind::Member, 1));
  // Moving apart again clears the contact: the broadphase was refitted.
  world.update(members({{0, 0}, {5, 0}}), obstacles({{0, -30}}));
  EXPECT_TRUE(world.contacts().empty());
}

TEST(WorldContacts, MemberObstacle) {
  World world(scenarioWith(kOneObstacle));
  world.update(members({{0, 0}, {10, 0}}), obstacles({{10.6, 0.4}}));  // 0.72 m < 0.5 + 0.5
  const auto contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 1, Kind::Obstacle, 0));
}

TEST(WorldContacts, MemberStaticYawedBox) {
  World world(scenarioWith(kStatics));
  // (50, 4) is inside the yawed footprint (it would be 3 m off the unyawed one).
  world.update(members({{50, 4}, {10, 0}}), {});
  auto contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 0, Kind::Static, 0));
  // (54, 0) is inside the unyawed footprint but 3 m off the yawed one: no contact.
  world.update(members({{54, 0}, {10, 0}}), {});
  EXPECT_TRUE(world.contacts().empty());
  // Touching the long face from outside: 0.4 m from x = 51 with a 0.5 m body.
  world.update(members({{0, 0}, {51.4, 2}}), {});
  contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 1, Kind::Static, 0));
}

TEST(WorldContacts, MemberStaticCylinder) {
  World world(scenarioWith(kStatics));
  world.update(members({{0, 53.3}, {10, 0}}), {});  // 0.3 m off the side, 0.5 m body
  auto contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 0, Kind::Static, 1));
  world.update(members({{0, 53.6}, {10, 0}}), {});  // 0.6 m off the side
  EXPECT_TRUE(world.contacts().empty());
}

TEST(WorldContacts, MemberStaticSphere) {
  World world(scenarioWith(kStatics));
  world.update(members({{0, 0}, {-47.7, 0}}), {});  // 0.3 m off the surface
  auto contacts = world.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 1, Kind::Static, 2));
  world.update(members({{0, 0}, {-47.4, 0}}), {});  // 0.6 m off the surface
  EXPECT_TRUE(world.contacts().empty());
}

TEST(WorldContacts, EveryMemberStaticPairAtOnce) {
  World world(scenarioWith(kStatics));
  world.update(members({{50, -4}, {0, 46.8}}), {});
  const auto contacts = world.contacts();
  EXPECT_EQ(contacts.size(), 2u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 0, Kind::Static, 0));
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 1, Kind::Static, 1));
}

TEST(WorldContacts, ObstacleObstacleAndObstacleStaticNotReported) {
  World world(scenarioWith(std::string(R"(obstacles:
  - {position: [0, -30], speed: 0, heading_deg: 0, radius: 0.5}
  - {position: [0, -30], speed: 0, heading_deg: 0, radius: 0.5}
  - {position: [50, 0], speed: 0, heading_deg: 0, radius: 0.5}
)") + kStatics));
  // As built: obstacles 0 and 1 coincide, obstacle 2 sits inside the box.
  EXPECT_TRUE(world.contacts().empty());
  // Obstacles overlapping each other and every static shape; members apart from everything.
  world.update(members({{0, 0}, {10, 0}}),
               obstacles({{20, 20}, {20.3, 20}, {0, 50}}));
  EXPECT_TRUE(world.contacts().empty());
  world.update(members({{0, 0}, {10, 0}}), obstacles({{-50, 0}, {-50.5, 0}, {50, 3}}));
  EXPECT_TRUE(world.contacts().empty());
  // A member among them reports only its own contacts.
  world.update(members({{-50, 2.3}, {10, 0}}), obstacles({{-50, 0}, {-50.5, 0}, {-50, 2.8}}));
  const auto contacts = world.contacts();
  EXPECT_TRUE(std::all_of(contacts.begin(), contacts.end(), involvesMember));
  EXPECT_EQ(contacts.size(), 2u);
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 0, Kind::Static, 2));
  EXPECT_TRUE(hasContact(contacts, Kind::Member, 0, Kind::Obstacle, 2));
}

// --- staticClearance -------------------------------------------------------------------------

constexpr double kTol = 1e-6;

TEST(WorldClearance, InfiniteWithoutStaticObstacles) {
  World world(scenarioWith(kOneObstacle));
  EXPECT_FALSE(world.hasStaticObstacles());
  const double c = world.staticClearance(Vec2(0, 0));
  EXPECT_TRUE(std::isinf(c) && c > 0);
  EXPECT_EQ(world.staticClearance(Vec2(1000, -3), 2.0), std::numeric_limits<double>::infinity());
}

TEST(WorldClearance, Box) {
  World world(scenarioWith(R"(static_obstacles:
  - {type: box, center: [0, 0], size: [4, 6, 10]}
)"));
  EXPECT_NEAR(world.staticClearance(Vec2(5, 0)), 3.0, kTol);   // face x = 2
  EXPECT_NEAR(world.staticClearance(Vec2(0, -7)), 4.0, kTol);  // face y = -3
  EXPECT_NEAR(world.staticClearance(Vec2(5, 7)), 5.0, kTol);   // corner (2, 3): 3-4-5
  EXPECT_NEAR(world.staticClearance(Vec2(5, 0), 1.0), 2.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(5, 1), 2.5), 0.5, kTol);
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(5, 0), 4.0), 0.0);  // the sphere reaches in
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(0, 0)), 0.0);       // inside
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(1.5, -2)), 0.0);    // inside, off centre
}

TEST(WorldClearance, YawedBox) {
  World world(scenarioWith(R"(static_obstacles:
  - {type: box, center: [10, 0], size: [4, 6, 10], yaw_deg: 90}
)"));
  // Yawed 90 deg: the footprint is x in [7, 13], y in [-2, 2].
  EXPECT_NEAR(world.staticClearance(Vec2(15, 0)), 2.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(10, 5)), 3.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(10, 5), 0.5), 2.5, kTol);
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(12.5, 0)), 0.0);  // inside only when yawed
  // 45 deg: the corner of a 2 x 2 square points along +x, at distance sqrt(2) from the centre.
  World diamond(scenarioWith(R"(static_obstacles:
  - {type: box, center: [0, 0], size: [2, 2, 10], yaw_deg: 45}
)"));
  EXPECT_NEAR(diamond.staticClearance(Vec2(3, 0)), 3.0 - std::sqrt(2.0), kTol);
  EXPECT_NEAR(diamond.staticClearance(Vec2(2, 2)), 2.0 * std::sqrt(2.0) - 1.0, kTol);  // face
}

TEST(WorldClearance, Cylinder) {
  World world(scenarioWith(R"(static_obstacles:
  - {type: cylinder, center: [0, 0], radius: 3, height: 12}
)"));
  EXPECT_NEAR(world.staticClearance(Vec2(7, 0)), 4.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(6, 8)), 7.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(6, 8), 1.5), 5.5, kTol);
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(1, 1)), 0.0);  // inside
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(3.5, 0), 1.0), 0.0);
}

TEST(WorldClearance, Sphere) {
  World world(scenarioWith(R"(static_obstacles:
  - {type: sphere, center: [1, 1], radius: 2}
)"));
  EXPECT_NEAR(world.staticClearance(Vec2(4, 5)), 3.0, kTol);  // 5 m from the centre
  EXPECT_NEAR(world.staticClearance(Vec2(4, 5), 1.0), 2.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(1, -9)), 8.0, kTol);
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(1.5, 1)), 0.0);  // inside
  EXPECT_DOUBLE_EQ(world.staticClearance(Vec2(4, 5), 3.5), 0.0);
}

TEST(WorldSurfaces, OneHalfPlanePerBuildingWithinReach) {
  World world(scenarioWith(R"(static_obstacles:
  - {type: box, center: [0, 0], size: [4, 6, 10], yaw_deg: 90}
  - {type: cylinder, center: [12, 0], radius: 3, height: 12}
)"));
  // Between the two: the box's face x = 3 (yawed) 2 m away, the cylinder's side 4 m away.
  auto near = world.nearbySurfaces(Vec2(5, 0), 10.0);
  ASSERT_EQ(near.size(), 2u);
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.clearance < b.clearance; });
  EXPECT_NEAR(near[0].clearance, 2.0, kTol);
  EXPECT_NEAR(near[0].surface.x(), 3.0, 1e-4);
  EXPECT_NEAR(near[0].normal.x(), 1.0, 1e-4);  // away from the box: +x
  EXPECT_NEAR(near[1].clearance, 4.0, kTol);
  EXPECT_NEAR(near[1].surface.x(), 9.0, 1e-4);
  EXPECT_NEAR(near[1].normal.x(), -1.0, 1e-4);  // away from the cylinder: -x
  // Each half-plane is a lower bound of its building's clearance near the point (convex buildings).
  World box(scenarioWith(R"(static_obstacles:
  - {type: box, center: [0, 0], size: [4, 6, 10], yaw_deg: 90}
)"));
  for (const Vec2& q : {Vec2(5, 1), Vec2(6, -2), Vec2(4.5, 3)}) {
    EXPECT_LE((q - near[0].surface).dot(near[0].normal), box.staticClearance(q) + 1e-6);
    EXPECT_LE((q - near[1].surface).dot(near[1].normal), (q - Vec2(12, 0)).norm() - 3.0 + 1e-6);
  }
  // Reach and inside.
  EXPECT_EQ(world.nearbySurfaces(Vec2(5, 0), 3.0).size(), 1u);
  EXPECT_EQ(world.nearbySurfaces(Vec2(12, 0), 100.0).size(), 1u);  // inside the cylinder
  World none(scenarioWith(kOneObstacle));
  EXPECT_TRUE(none.nearbySurfaces(Vec2(0, 0), 1e9).empty());
}

TEST(WorldClearance, NearestOfSeveral) {
  World world(scenarioWith(kStatics));
  // From the origin: box face x = 49, cylinder side 47 m, sphere surface 48 m.
  EXPECT_NEAR(world.staticClearance(Vec2(0, 0)), 47.0, kTol);
  EXPECT_NEAR(world.staticClearance(Vec2(45, 0)), 4.0, kTol);    // box face x = 49
  EXPECT_NEAR(world.staticClearance(Vec2(-44, 0)), 4.0, kTol);   // sphere
  EXPECT_NEAR(world.staticClearance(Vec2(0, 40), 1.0), 6.0, kTol);  // cylinder
  // Members and obstacles do not count.
  world.update(members({{45, 0}, {44, 1}}), {});
  EXPECT_NEAR(world.staticClearance(Vec2(45, 0)), 4.0, kTol);
}

// --- update() --------------------------------------------------------------------------------

TEST(WorldUpdate, WrongCountsThrow) {
  World world(scenarioWith(kOneObstacle));
  EXPECT_THROW(world.update(members({{0, 0}}), obstacles({{0, -30}})), std::invalid_argument);
  EXPECT_THROW(world.update(members({{0, 0}, {10, 0}, {20, 0}}), obstacles({{0, -30}})),
               std::invalid_argument);
  EXPECT_THROW(world.update(members({{0, 0}, {10, 0}}), {}), std::invalid_argument);
  EXPECT_THROW(world.update(members({{0, 0}, {10, 0}}), obstacles({{0, -30}, {5, -30}})),
               std::invalid_argument);
  EXPECT_NO_THROW(world.update(members({{0, 0}, {10, 0}}), obstacles({{0, -30}})));
}

TEST(WorldUpdate, MovedWorldKeepsItsBodies) {
  World a(scenarioWith(std::string(kOneObstacle) + kStatics));
  World b(std::move(a));
  EXPECT_EQ(b.memberCount(), 2u);
  EXPECT_EQ(b.obstacleCount(), 1u);
  b.update(members({{0, 0}, {0.5, 0}}), obstacles({{0, -30}}));
  EXPECT_EQ(b.contacts().size(), 1u);
  EXPECT_NEAR(b.staticClearance(Vec2(0, 0)), 47.0, kTol);
}

}  // namespace
}  // namespace e2coop

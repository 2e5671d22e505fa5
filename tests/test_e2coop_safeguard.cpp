// The safeguard shield's core (e2coop_safeguard.hpp): escapes, their margins, walls, and the
// property the shield rests on (a step along an escape leaves that escape's rest).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "e2coop/arc.hpp"
#include "e2coop/planners/e2coop_safeguard.hpp"

namespace e2coop {
namespace safeguard {
namespace {

constexpr double kPi = 3.14159265358979323846;

Family family() {
  Family f;
  f.max_turn_rate = 30.0 * kPi / 180.0;
  f.time_step = 0.2;
  f.wall_horizon = 6.0;
  return f;
}

// The least margin of a manoeuvre found by flying it in small steps (no closed forms), over
// `duration` s: the reference the closed forms are checked against.
double flownMargin(const State& s, const Scene& scene, double rate, double tau, double duration,
                   const Family& f) {
  double least = std::numeric_limits<double>::infinity();
  const double h = 1e-3;
  Vec2 p = s.position;
  double heading = s.heading;
  for (double t = 0.0; t <= duration; t += h) {
    for (const auto& o : scene.threats)
      least = std::min(least, (p - (o.position + o.velocity * t)).norm() - o.keep);
    if (t <= f.wall_horizon)
      for (const auto& w : scene.walls) least = std::min(least, (p - w.point).dot(w.normal) - w.keep);
    if (t < tau) heading += rate * h;
    p += s.speed * h * Vec2(std::cos(heading), std::sin(heading));
  }
  return least;
}

TEST(Safeguard, AStandingObstacleAheadIsEscapedByTurningNotByFlyingOn) {
  const State s{{0, 0}, 0.0, 10.0};
  const Scene scene{{{{100, 0}, {0, 0}, 16.0}}, {}, {}, 0.0};
  // Straight on runs into it: the margin is -16 (the centre passes through it).
  EXPECT_NEAR(escapeMargin(s, scene, 0.0, 0.0, family()), -16.0, 1e-9);
  // Turning away keeps it: the best escape clears the safeguard.
  EXPECT_GT(bestEscape(s, scene, family(), std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_GE(bestEscape(s, scene, family(), 0.0), 0.0);
  // Too close to turn away at the rate limit (radius 19 m at 10 m/s): no escape.
  const Scene near{{{{20, 0}, {0, 0}, 16.0}}, {}, {}, 0.0};
  EXPECT_LT(bestEscape(s, near, family(), 0.0), 0.0);
}

TEST(Safeguard, MarginsAgreeWithFlyingTheManoeuvre) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Family f = family();
  for (int k = 0; k < 40; ++k) {
    const State s{{0, 0}, u(rng) * kPi, 5.0 + 5.0 * std::abs(u(rng))};
    Scene scene;
    scene.threats.push_back({{60.0 * u(rng), 60.0 * u(rng)}, {10.0 * u(rng), 10.0 * u(rng)}, 12.0});
    scene.threats.push_back({{60.0 * u(rng), 60.0 * u(rng)}, {3.0 * u(rng), 3.0 * u(rng)}, 8.0});
    scene.walls.push_back({{40.0 * u(rng), 40.0 * u(rng)}, Vec2(u(rng), u(rng)).normalized(), 1.0});
    const double rate = f.max_turn_rate * u(rng);
    const double tau = 0.2 * std::round(20.0 * std::abs(u(rng)));
    // Long enough for the straight flight's closest approach (closing at most 20 m/s over ~170 m).
    const double reference = flownMargin(s, scene, rate, tau, 200.0, f);
    // Sampled turns and the closed-form straight flight: within centimetres of the fine walk.
    EXPECT_NEAR(escapeMargin(s, scene, rate, tau, f), reference, 0.05) << "case " << k;
  }
}

TEST(Safeguard, ABestEscapeIsTheBestOfItsManoeuvres) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Family f = family();
  for (int k = 0; k < 20; ++k) {
    const State s{{0, 0}, u(rng) * kPi, 8.0};
    const Scene scene{{{{40.0 * u(rng), 40.0 * u(rng)}, {8.0 * u(rng), 8.0 * u(rng)}, 14.0}}, {}, {}, 0.0};
    double best = -std::numeric_limits<double>::infinity();
    const int half = f.rates / 2;
    for (int r = -half; r <= half; ++r) {
      const double rate = f.max_turn_rate * r / half;
      const double longest = r == 0 ? 0.0 : kPi / std::abs(rate);
      for (double tau = 0.0; tau <= longest + 1e-9; tau += f.time_step)
        best = std::max(best, escapeMargin(s, scene, rate, tau, f));
    }
    EXPECT_NEAR(bestEscape(s, scene, f, std::numeric_limits<double>::infinity()), best, 1e-9)
        << "case " << k;
    // With enough = 0 it stops at the first manoeuvre that keeps the safeguard.
    EXPECT_EQ(bestEscape(s, scene, f, 0.0) >= 0.0, best >= 0.0) << "case " << k;
  }
}

TEST(Safeguard, AStepAlongAnEscapeLeavesTheRestOfIt) {
  // The induction the shield rests on: flying the first step of manoeuvre (rate, tau) leaves
  // (rate, tau - dt) from the new state, with the threats moved on, at no smaller margin.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Family f = family();
  for (int k = 0; k < 40; ++k) {
    const State s{{0, 0}, u(rng) * kPi, 6.0 + 4.0 * std::abs(u(rng))};
    const Scene scene{{{{50.0 * u(rng), 50.0 * u(rng)}, {9.0 * u(rng), 9.0 * u(rng)}, 10.0}}, {}, {}, 0.0};
    // One of the family's rates, so that the rest of the manoeuvre is in the family too.
    const int half = f.rates / 2;
    const double rate = f.max_turn_rate * std::round(half * u(rng)) / half;
    const double tau = f.time_step * (1 + int(10.0 * std::abs(u(rng))));
    const double before = escapeMargin(s, scene, rate, tau, f);
    const Arc step{s.position, s.heading, rate / s.speed, s.speed * f.time_step};
    const AfterArc after = flyArc(step, scene, f.time_step);
    EXPECT_NEAR(after.state.speed, s.speed, 1e-12);
    const double rest = escapeMargin(after.state, after.scene, rate, tau - f.time_step, f);
    EXPECT_GE(std::min(after.margin, rest), before - 0.01) << "case " << k;
    if (before >= 0.01) {
      EXPECT_TRUE(keepsEscape(step, scene, f)) << "case " << k;
    }
  }
}

TEST(Safeguard, SmallerKeepDistancesNeverLoseAnEscape) {
  // The shield asks its margin-free tier first and skips the strict tier's search for an arc
  // without an escape there (E2Coop::shieldArc): that rests on every margin growing, rounding
  // included, when the keep distances (threats', walls', buildings') shrink. Random scenes near the
  // boundary, where the answers differ: never an escape with the larger keeps and none without.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Family f = family();
  int strict = 0, loose = 0;
  for (int k = 0; k < 400; ++k) {
    Scene scene;
    const int threats = 1 + k % 3;
    for (int j = 0; j < threats; ++j)
      scene.threats.push_back({{40.0 * u(rng), 40.0 * u(rng)}, {8.0 * u(rng), 8.0 * u(rng)},
                               8.0 + 4.0 * std::abs(u(rng))});
    if (k % 2 == 0) scene.walls.push_back({{0, 25.0 + 10.0 * u(rng)}, {0, -1}, 2.0});
    if (k % 4 == 0) {
      scene.buildings = [](const Vec2& p) { return std::abs(p.y() + 30.0); };
      scene.building_keep = 2.0;
    }
    Scene bare = scene;
    const double margin = 0.5 * std::abs(u(rng));
    for (auto& o : bare.threats) o.keep -= margin;
    for (auto& w : bare.walls) w.keep -= margin;
    bare.building_keep -= margin;
    const double speed = 6.0 + 4.0 * std::abs(u(rng));
    const Arc arc{{0, 0}, u(rng) * kPi, 0.05 * u(rng), speed * f.time_step};
    const bool in_scene = keepsEscape(arc, scene, f), in_bare = keepsEscape(arc, bare, f);
    if (in_scene) {
      EXPECT_TRUE(in_bare) << "case " << k;
    }
    strict += in_scene;
    loose += in_bare && !in_scene;
  }
  EXPECT_GT(strict, 20);  // both answers occur
  EXPECT_GT(loose, 0);    // and the margin matters somewhere
}

TEST(Safeguard, FlyingAlongWithAnObstacleKeepsItsDistance) {
  // Same velocity: the distance never changes, whatever the horizon (no finite cut-off).
  const State s{{0, 0}, 0.0, 10.0};
  const Scene scene{{{{-20, 0}, {10, 0}, 16.0}}, {}, {}, 0.0};
  EXPECT_NEAR(escapeMargin(s, scene, 0.0, 0.0, family()), 4.0, 1e-9);
  // Slightly slower: it is caught up in the end, however late.
  const State slower{{0, 0}, 0.0, 9.9};
  EXPECT_NEAR(escapeMargin(slower, scene, 0.0, 0.0, family()), -16.0, 1e-9);
}

TEST(Safeguard, WallsBlockEscapesOnlyOverTheirHorizon) {
  // A wall 30 m ahead across the way: flying on hits it within 6 s at 10 m/s.
  const State s{{0, 0}, 0.0, 10.0};
  Scene scene{{{{0, -200}, {0, 0}, 1.0}}, {{{30, 0}, {-1, 0}, 1.0}}, {}, 0.0};
  EXPECT_LT(escapeMargin(s, scene, 0.0, 0.0, family()), 0.0);
  // Turning back before it does not.
  EXPECT_GE(bestEscape(s, scene, family(), 0.0), 0.0);
  // 200 m ahead it is beyond the walls' horizon.
  scene.walls[0].point = {200, 0};
  EXPECT_GE(escapeMargin(s, scene, 0.0, 0.0, family()), 0.0);
  Family none = family();
  none.wall_horizon = 0.0;
  scene.walls[0].point = {30, 0};
  EXPECT_GE(escapeMargin(s, scene, 0.0, 0.0, none), 0.0);
}

TEST(Safeguard, NoThreatsNeedNoEscape) {
  const State s{{0, 0}, 0.0, 10.0};
  const Scene scene{{}, {{{5, 0}, {-1, 0}, 1.0}}, {}, 0.0};
  EXPECT_TRUE(std::isinf(bestEscape(s, scene, family(), 0.0)));
  EXPECT_TRUE(keepsEscape(Arc{{0, 0}, 0.0, 0.0, 2.0}, scene, family()));
}

TEST(Safeguard, TheBuildingsTrueDistanceClearsWhatTheirTangentPlaneDoesNot) {
  // A tower (radius 5 m) 12 m beside the straight way ahead, and a threat far off to the side.
  const State s{{0, 0}, 0.0, 10.0};
  const Vec2 tower(30, 12);
  const Vec2 toward = tower.normalized();
  Scene scene{{{{0, -300}, {0, 0}, 1.0}}, {{tower - 5.0 * toward, -toward, 1.0}}, {}, 0.0};
  // Its tangent plane seen from the start cuts across the way beyond the tower: straight on looks
  // blocked.
  EXPECT_LT(escapeMargin(s, scene, 0.0, 0.0, family()), 0.0);
  // The true distance: the way passes 7 m from the tower's surface, 6 m beyond the keep of 1 m.
  // (Where the plane clears a point its margin counts: the result is a lower bound of the 6 m.)
  scene.buildings = [tower](const Vec2& p) { return (p - tower).norm() - 5.0; };
  scene.building_keep = 1.0;
  EXPECT_GE(escapeMargin(s, scene, 0.0, 0.0, family()), 0.0);
  EXPECT_LE(escapeMargin(s, scene, 0.0, 0.0, family()), 6.0 + 1e-9);
  // A tower on the way is met, however the tail is marched.
  const Vec2 on_way(30, 0);
  scene.walls = {{on_way - Vec2(5, 0), Vec2(-1, 0), 1.0}};
  scene.buildings = [on_way](const Vec2& p) { return (p - on_way).norm() - 5.0; };
  EXPECT_LT(escapeMargin(s, scene, 0.0, 0.0, family()), 0.0);
  EXPECT_FALSE(keepsEscape(Arc{{0, 0}, 0.0, 0.0, 2.0}, Scene{{{{2, 0}, {0, 0}, 1.0}}, scene.walls,
                                                              scene.buildings, 1.0},
                           family()));
}

}  // namespace
}  // namespace safeguard
}  // namespace e2coop

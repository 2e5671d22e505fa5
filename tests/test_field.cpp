#include <gtest/gtest.h>

#include <cmath>

#include "e2coop/field.hpp"
#include "e2coop/rng.hpp"
#include "e2coop/vector_path.hpp"

namespace e2coop {
namespace {

std::vector<UavState> circle(int n, double radius, Vec2 centre, double speed) {
  std::vector<UavState> m;
  for (int i = 0; i < n; ++i) {
    UavState u;
    u.id = i;
    u.position = centre + radius * Vec2(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
    u.speed = speed;
    m.push_back(u);
  }
  return m;
}

TEST(Field, SingleSourceValues) {
  EnvironmentField f;
  f.addSource({{0, 0}, {0, 0}, 10.0, 2.0, 20.0, true});
  EXPECT_DOUBLE_EQ(f.value({1, 0}), 10.0 / 4.0);   // plateau: strength / inner^2
  EXPECT_DOUBLE_EQ(f.value({5, 0}), 10.0 / 25.0);  // strength / r^2
  EXPECT_DOUBLE_EQ(f.value({21, 0}), 0.0);         // beyond the influence range
  EXPECT_EQ(f.gradient({1, 0}), Vec2(0, 0));       // flat plateau
  Vec2 g;
  double depth = -1.0;
  f.valueAndGradient({1, 0}, g, 0.0, &depth);
  EXPECT_DOUBLE_EQ(depth, 0.5);  // 1 m into a 2 m forbidden disc
  f.valueAndGradient({5, 0}, g, 0.0, &depth);
  EXPECT_EQ(depth, 0.0);
}

TEST(Field, AnalyticGradientMatchesFiniteDifferences) {
  const auto members = circle(5, 20, {0, 0}, 10);
  std::vector<ObstacleState> obstacles(2);
  obstacles[0].position = {60, 5};
  obstacles[0].velocity = {-5, 0};
  obstacles[1].position = {30, -40};
  obstacles[1].velocity = {0, 12};
  FieldParams params;
  params.d_obs = 8;
  params.moving_obstacles = true;
  const auto field = EnvironmentField::fromSwarm(members, {400, 0}, obstacles, params);
  Rng rng(11);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 q(rng.uniform(-40, 100), rng.uniform(-80, 60));
    const double t = rng.uniform(0, 1);
    // Skip points within a step of a discontinuity (plateau and range edges).
    bool near_edge = false;
    for (const auto& s : field.sources()) {
      const double r = (q - (s.center + s.velocity * t)).norm();
      near_edge = near_edge || std::abs(r - s.inner) < 1e-3 || std::abs(r - s.outer) < 1e-3;
    }
    if (near_edge) continue;
    const double h = 1e-6;
    const Vec2 fd((field.value(q + Vec2(h, 0), t) - field.value(q - Vec2(h, 0), t)) / (2 * h),
                  (field.value(q + Vec2(0, h), t) - field.value(q - Vec2(0, h), t)) / (2 * h));
    const Vec2 g = field.gradient(q, t);
    ASSERT_NEAR((g - fd).norm(), 0.0, 1e-6 * (1 + g.norm())) << q.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 1900);
}

TEST(Field, AnObstaclesForbiddenRadiusKeepsDObsFromItsSurface) {
  // D_obs is measured between the bodies' surfaces: the forbidden radius (centre to centre) adds
  // the obstacle's body radius and the members'.
  const auto members = circle(4, 10, {0, 0}, 8);
  std::vector<ObstacleState> obstacles(2);
  obstacles[0].position = {30, 0};
  obstacles[0].radius = 8.0;
  obstacles[1].position = {-30, 0};
  FieldParams params;
  params.d_obs = 16;
  params.uav_radius = 0.3;
  params.obstacle_range = 20;  // less than the large obstacle's forbidden radius
  EXPECT_DOUBLE_EQ(params.forbiddenRadius(8.0), 24.3);
  const auto field = EnvironmentField::fromSwarm(members, {400, 0}, obstacles, params);
  ASSERT_EQ(field.obstacleCount(), 2u);
  EXPECT_DOUBLE_EQ(field.sources()[1].inner, 24.3);
  EXPECT_DOUBLE_EQ(field.sources()[1].outer, 24.3);  // the range is at least the forbidden radius
  EXPECT_DOUBLE_EQ(field.sources()[2].inner, 16.3);
  EXPECT_DOUBLE_EQ(field.sources()[2].outer, 20.0);
  // Without a member radius (the default) a point obstacle's forbidden radius is D_obs.
  EXPECT_DOUBLE_EQ(FieldParams{}.forbiddenRadius(0.0), FieldParams{}.d_obs);
}

TEST(Field, VirtualLeaderAndStrengths) {
  const auto members = circle(4, 10, {0, 0}, 8);
  std::vector<ObstacleState> obstacles(2);
  obstacles[0].position = {30, 0};
  obstacles[0].velocity = {-3, 0};  // slower than the swarm: strength v_s
  obstacles[1].position = {30, 20};
  obstacles[1].velocity = {0, -12};  // faster: its own speed
  FieldParams params;
  params.leader_advance_factor = 1.0;  // the paper's S_adv = max |pbar p_i|
  const auto field = EnvironmentField::fromSwarm(members, {100, 0}, obstacles, params);
  EXPECT_NEAR((field.leader() - Vec2(10, 0)).norm(), 0.0, 1e-12);
  ASSERT_EQ(field.sources().size(), 3u);
  EXPECT_DOUBLE_EQ(field.sources()[0].strength, 8.0);  // v_s = mean member speed
  EXPECT_DOUBLE_EQ(field.sources()[1].strength, 8.0);
  EXPECT_DOUBLE_EQ(field.sources()[2].strength, 12.0);
  // R_s covers every member.
  for (const auto& m : members)
    EXPECT_LE((m.position - field.leader()).norm(), field.sources()[0].outer);
  // The leader moves with the swarm toward the destination.
  EXPECT_NEAR((field.sources()[0].velocity - Vec2(8, 0)).norm(), 0.0, 1e-12);
}

TEST(Field, MovingSourcesAreEvaluatedWhereTheyWillBe) {
  EnvironmentField f;
  f.addSource({{0, 0}, {2, 0}, 1.0, 0.5, 100.0, true});
  EXPECT_DOUBLE_EQ(f.value({5, 0}, 1.5), f.value({2, 0}, 0.0));
}

TEST(Field, SuperpositionOfSources) {
  EnvironmentField a, b, ab;
  const FieldSource s1{{0, 0}, {0, 0}, 3.0, 1.0, 50.0, true};
  const FieldSource s2{{10, 3}, {0, 0}, 5.0, 2.0, 50.0, true};
  a.addSource(s1);
  b.addSource(s2);
  ab.addSource(s1);
  ab.addSource(s2);
  const Vec2 q(4, -2);
  EXPECT_DOUBLE_EQ(ab.value(q), a.value(q) + b.value(q));
  EXPECT_NEAR((ab.gradient(q) - a.gradient(q) - b.gradient(q)).norm(), 0.0, 1e-15);
}

TEST(Field, AContinuousSourceFallsToZeroAtItsRangeWithTheSameSlope) {
  // The paper's field steps from k / R_o^2 to 0 at R_o; the continuous one is shifted down by that
  // step inside R_o, so its level sets are the same circles and its gradient is unchanged.
  EnvironmentField stepped, continuous;
  stepped.addSource({{0, 0}, {0, 0}, 10.0, 5.0, 50.0, true, false});
  continuous.addSource({{0, 0}, {0, 0}, 10.0, 5.0, 50.0, true, true});
  EXPECT_NEAR(stepped.value({49.999, 0}), 10.0 / (49.999 * 49.999), 1e-15);
  EXPECT_NEAR(continuous.value({49.999, 0}), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(continuous.value({50.001, 0}), 0.0);
  for (const Vec2& q : {Vec2(3, 0), Vec2(20, 10), Vec2(-30, 30)}) {
    EXPECT_NEAR(continuous.value(q), stepped.value(q) - 10.0 / 2500.0, 1e-15);
    EXPECT_NEAR((continuous.gradient(q) - stepped.gradient(q)).norm(), 0.0, 1e-18);
    Vec2 g;
    EXPECT_DOUBLE_EQ(continuous.valueAndGradient(q, g), continuous.value(q));
  }
  // fromSwarm builds continuous sources when asked.
  FieldParams params;
  params.continuous = true;
  std::vector<UavState> members(2);
  members[0].position = {0, 5};
  members[1].position = {0, -5};
  for (auto& m : members) m.speed = 10;
  ObstacleState o;
  o.position = {40, 0};
  const auto field = EnvironmentField::fromSwarm(members, {400, 0}, {o}, params);
  for (const auto& s : field.sources()) EXPECT_TRUE(s.continuous);
}


TEST(Field, ValueAndDepthIsValueAndGradientsValueToTheBit) {
  EnvironmentField f;
  f.addSource({{0, 0}, {0, 0}, 10.0, 5.0, 100.0, true});
  f.addSource({{30, 10}, {2, -1}, 4.0, 8.0, 60.0, true, true});
  f.addSource({{-20, 5}, {0, 0}, 1.0, 2.0, 200.0, false});
  Rng rng(9);
  for (int k = 0; k < 5000; ++k) {
    const Vec2 q(rng.uniform(-80, 80), rng.uniform(-80, 80));
    const double t = rng.uniform(0, 10);
    Vec2 g;
    double d1 = -1.0, d2 = -2.0;
    const double v1 = f.valueAndGradient(q, g, t, &d1);
    EXPECT_EQ(f.valueAndDepth(q, t, &d2), v1);
    EXPECT_EQ(d2, d1);
  }
}

/// Restores the vector path a test changed.
struct VectorPathScope {
  VectorPath saved = vectorPath();
  ~VectorPathScope() { setVectorPath(saved); }
};

TEST(Field, VectorPathValuesAndDepthsAreValueAndDepthToTheBitOnEveryPath) {
  EnvironmentField f;
  f.addSource({{0, 0}, {0, 0}, 10.0, 5.0, 100.0, true});
  f.addSource({{30, 10}, {2, -1}, 4.0, 8.0, 60.0, true, true});
  f.addSource({{-20, 5}, {0, 0}, 1.0, 2.0, 200.0, false});
  f.addSource({{10, -30}, {-3, 4}, 7.0, 6.0, 40.0, false, true});
  Rng rng(11);
  // Random points and times, and the awkward ones: a source's centre (r^2 = 0), exactly on an
  // inner radius (r^2 = inner^2) and on an outer one, where the selects decide.
  std::vector<double> xs, ys, ts;
  for (int k = 0; k < 4000; ++k) {
    xs.push_back(rng.uniform(-90, 90));
    ys.push_back(rng.uniform(-90, 90));
    ts.push_back(rng.uniform(0, 10));
  }
  for (const auto& s : f.sources())
    for (double r : {0.0, s.inner, s.outer}) {
      xs.push_back(s.center.x() + r);
      ys.push_back(s.center.y());
      ts.push_back(0.0);
    }
  const int total = int(xs.size());
  VectorPathScope scope;
  for (VectorPath path : availableVectorPaths()) {
    setVectorPath(path);
    // Batches of every length up to 37, so that every remainder of every vector width is met.
    int done = 0;
    for (int n = 1; done < total; n = n % 37 + 1) {
      const int m = std::min(n, total - done);
      std::vector<double> values(std::size_t(m), -7.0), depths(std::size_t(m), -7.0);
      f.valuesAndDepths(m, &xs[std::size_t(done)], &ys[std::size_t(done)], &ts[std::size_t(done)],
                        values.data(), depths.data());
      for (int i = 0; i < m; ++i) {
        const std::size_t k = std::size_t(done + i);
        double depth = -1.0;
        const double value = f.valueAndDepth({xs[k], ys[k]}, ts[k], &depth);
        ASSERT_EQ(values[std::size_t(i)], value) << vectorPathName(path) << " point " << k;
        ASSERT_EQ(depths[std::size_t(i)], depth) << vectorPathName(path) << " point " << k;
      }
      done += m;
    }
  }
}

TEST(Field, VectorPathsThisCpuLacksAreRefused) {
  EXPECT_TRUE(vectorPathAvailable(VectorPath::Baseline));
  EXPECT_EQ(availableVectorPaths().front(), VectorPath::Baseline);
  VectorPathScope scope;
  if (vectorPathAvailable(VectorPath::Avx2)) {
    setVectorPath(VectorPath::Avx2);
    EXPECT_EQ(vectorPath(), VectorPath::Avx2);
  } else {
    EXPECT_THROW(setVectorPath(VectorPath::Avx2), std::invalid_argument);
  }
  setVectorPath(VectorPath::Baseline);
  EXPECT_EQ(vectorPath(), VectorPath::Baseline);
}

}  // namespace
}  // namespace e2coop

#include <gtest/gtest.h>

#include <cmath>

#include "e2coop/planners/pso.hpp"

namespace e2coop {
namespace {

using V = Eigen::Vector2d;

pso::Options options(int particles, int iterations) {
  pso::Options o;
  o.particles = particles;
  o.iterations = iterations;
  o.inertia = 0.6;
  o.acceleration = 1.5;
  return o;
}

TEST(Pso, FindsTheMinimumOfAShiftedSphere) {
  Rng rng(1);
  const auto r = pso::minimise<2>([](const V& x) { return (x - V(0.7, -1.3)).squaredNorm(); },
                                  V(-5, -5), V(5, 5), {}, options(30, 60), rng);
  EXPECT_NEAR(r.best[0], 0.7, 1e-3);
  EXPECT_NEAR(r.best[1], -1.3, 1e-3);
  EXPECT_EQ(r.evaluations, 30 * 61);  // initial positions are evaluated too
}

TEST(Pso, FindsTheMinimumOfRosenbrock) {
  Rng rng(2);
  const auto rosen = [](const V& x) {
    return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
  };
  const auto r = pso::minimise<2>(rosen, V(-2, -1), V(2, 3), {}, options(40, 200), rng);
  EXPECT_NEAR(r.best[0], 1.0, 2e-2);
  EXPECT_NEAR(r.best[1], 1.0, 4e-2);
}

TEST(Pso, FindsTheGlobalMinimumOfRastriginAmongManyLocalOnes) {
  Rng rng(3);
  const auto rastrigin = [](const V& x) {
    return 20 + x.squaredNorm() - 10 * (std::cos(2 * M_PI * x[0]) + std::cos(2 * M_PI * x[1]));
  };
  const auto r = pso::minimise<2>(rastrigin, V(-5.12, -5.12), V(5.12, 5.12), {}, options(60, 150), rng);
  EXPECT_LT(r.value, 1e-3);
}

TEST(Pso, MinimumOnTheBoundaryIsReachedByClamping) {
  Rng rng(4);
  const auto r = pso::minimise<2>([](const V& x) { return x[0] + x[1]; }, V(0, 0), V(1, 2), {},
                                  options(10, 30), rng);
  EXPECT_DOUBLE_EQ(r.best[0], 0.0);
  EXPECT_DOUBLE_EQ(r.best[1], 0.0);
}

TEST(Pso, SeedsAreEvaluatedAndKeptWhenBest) {
  Rng rng(5);
  // A needle the random particles will not find: only the seed sits on it.
  const auto needle = [](const V& x) { return (x - V(0.123, 0.456)).norm() < 1e-12 ? -1.0 : 0.0; };
  const auto r = pso::minimise<2>(needle, V(-1, -1), V(1, 1), {V(0.123, 0.456)}, options(8, 5), rng);
  EXPECT_DOUBLE_EQ(r.value, -1.0);
}

TEST(Pso, SameSeedSameResultBitForBit) {
  const auto f = [](const V& x) { return std::sin(3 * x[0]) * std::cos(2 * x[1]) + 0.1 * x.squaredNorm(); };
  Rng a(9), b(9), c(10);
  const auto ra = pso::minimise<2>(f, V(-3, -3), V(3, 3), {}, options(12, 8), a);
  const auto rb = pso::minimise<2>(f, V(-3, -3), V(3, 3), {}, options(12, 8), b);
  const auto rc = pso::minimise<2>(f, V(-3, -3), V(3, 3), {}, options(12, 8), c);
  EXPECT_EQ(ra.best[0], rb.best[0]);
  EXPECT_EQ(ra.best[1], rb.best[1]);
  EXPECT_EQ(ra.value, rb.value);
  EXPECT_NE(ra.best[0], rc.best[0]);
}

TEST(Pso, APositionMetAgainTakesItsValueAndTheSearchIsTheSameBitForBit) {
  // The minimum lies beyond the box's corner: particles are held there and meet it again.
  int calls = 0;
  const auto f = [&calls](const V& x) {
    ++calls;
    return std::exp(-x[0]) * std::cos(x[1]) + 0.3 * std::sin(5 * x[0] * x[1]);
  };
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    pso::Options fresh = options(15, 12), reusing = fresh;
    fresh.reuse_repeated = false;
    reusing.reuse_repeated = true;
    Rng a(seed), b(seed);
    calls = 0;
    const auto every = pso::minimise<2>(f, V(0, -0.2), V(2, 0.2), {V(0, 0), V(0, 0)}, fresh, a);
    EXPECT_EQ(calls, every.evaluations);
    EXPECT_EQ(every.reused, 0);
    calls = 0;
    const auto reused = pso::minimise<2>(f, V(0, -0.2), V(2, 0.2), {V(0, 0), V(0, 0)}, reusing, b);
    EXPECT_GT(reused.reused, 0) << "seed " << seed;  // at least the repeated seed
    EXPECT_EQ(calls, reused.evaluations - reused.reused);
    EXPECT_EQ(reused.evaluations, every.evaluations);
    EXPECT_EQ(reused.value, every.value);
    EXPECT_EQ(reused.best[0], every.best[0]);
    EXPECT_EQ(reused.best[1], every.best[1]);
    EXPECT_EQ(a.next(), b.next());  // the same draws were made
  }
}

TEST(Pso, PositionsAreTheSameOnlyToTheBit) {
  // -0.0 == 0.0, but a fitness may tell them apart (atan2, copysign): they are different keys.
  pso::detail::Scored<2> scored(4);
  const auto zero = scored.find(V(0.0, 1.0));
  ASSERT_FALSE(zero.found);
  scored.put(zero, V(0.0, 1.0), 5.0);
  EXPECT_TRUE(scored.find(V(0.0, 1.0)).found);
  EXPECT_EQ(scored.value(scored.find(V(0.0, 1.0))), 5.0);
  EXPECT_FALSE(scored.find(V(-0.0, 1.0)).found);
  EXPECT_FALSE(scored.find(V(0.0, std::nextafter(1.0, 2.0))).found);
}

}  // namespace
}  // namespace e2coop

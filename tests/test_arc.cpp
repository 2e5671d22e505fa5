#include <gtest/gtest.h>

#include <cmath>

#include "e2coop/arc.hpp"
#include "e2coop/box.hpp"
#include "e2coop/closest_approach.hpp"
#include "e2coop/rng.hpp"

namespace e2coop {
namespace {

TEST(Arc, StraightLineLimit) {
  const Arc arc{{1, 2}, M_PI / 6, 0.0, 10.0};
  const Vec2 end = arcEnd(arc);
  EXPECT_NEAR(end.x(), 1 + 10 * std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(end.y(), 2 + 10 * std::sin(M_PI / 6), 1e-12);
  EXPECT_NEAR(arcEndHeading(arc), M_PI / 6, 1e-15);
}

TEST(Arc, QuarterCircleEndPointAndHeading) {
  // Radius 5 to the left, starting east at the origin: centre (0, 5), ends at (5, 5) heading north.
  const double r = 5.0;
  const Arc arc{{0, 0}, 0.0, 1.0 / r, M_PI / 2 * r};
  const Vec2 end = arcEnd(arc);
  EXPECT_NEAR(end.x(), 5.0, 1e-12);
  EXPECT_NEAR(end.y(), 5.0, 1e-12);
  EXPECT_NEAR(arcEndHeading(arc), M_PI / 2, 1e-12);
  // Every point is on the circle.
  for (double s = 0; s <= arc.length; s += 0.3) {
    EXPECT_NEAR((arcPoint(arc, s) - Vec2(0, 5)).norm(), r, 1e-12);
  }
}

TEST(Arc, MatchesThePapersClosedFormAwayFromZeroCurvature) {
  // Spec: p(s) = p0 + [(sin(w + k s) - sin w) / k, (cos w - cos(w + k s)) / k].
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const double w = rng.uniform(-M_PI, M_PI), k = rng.uniform(-1, 1), s = rng.uniform(0, 5);
    if (std::abs(k) < 1e-3) continue;
    const Arc arc{{0.5, -0.25}, w, k, 5};
    const Vec2 p = arcPoint(arc, s);
    EXPECT_NEAR(p.x(), 0.5 + (std::sin(w + k * s) - std::sin(w)) / k, 1e-9);
    EXPECT_NEAR(p.y(), -0.25 + (std::cos(w) - std::cos(w + k * s)) / k, 1e-9);
  }
}

TEST(Arc, ContinuousThroughZeroCurvature) {
  const Arc tiny{{0, 0}, 0.3, 1e-9, 2.0}, zero{{0, 0}, 0.3, 0.0, 2.0};
  // The ends differ by the sagitta kappa L^2 / 2 = 2e-9 m, nothing more.
  EXPECT_NEAR((arcEnd(tiny) - arcEnd(zero)).norm(), 1e-9 * 2.0 * 2.0 / 2.0, 1e-12);
}

TEST(Arc, SamplesAreUniformInArcLengthAndEndAtTheEnd) {
  const Arc arc{{0, 0}, 0.0, 0.2, 3.0};
  std::vector<Vec2> pts;
  sampleArc(arc, 6, pts);
  ASSERT_EQ(pts.size(), 6u);
  EXPECT_NEAR((pts.back() - arcEnd(arc)).norm(), 0.0, 1e-12);
  // Equal chords between consecutive samples (constant curvature, equal arc lengths).
  const double chord = (pts[1] - pts[0]).norm();
  for (std::size_t i = 2; i < pts.size(); ++i) EXPECT_NEAR((pts[i] - pts[i - 1]).norm(), chord, 1e-12);
  EXPECT_NEAR((pts[0] - arc.start).norm(), chord, 1e-12);
}

TEST(Arc, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5 + 4 * M_PI), 0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5), -0.5, 1e-15);
  EXPECT_EQ(wrapAngle(-M_PI), M_PI);
  EXPECT_EQ(wrapAngle(M_PI), M_PI);
}

TEST(Arc, AWalkIsArcPointStepByStep) {
  for (double kappa : {0.0, 1e-7, 0.01, -0.2, 2.0})
    for (double heading : {0.0, 1.0, -2.9}) {
      const Arc arc{{3.0, -4.0}, heading, kappa, 100.0};
      const double ds = 1.7;
      Vec2 walk[64];
      arcWalk(arc, ds, 64, walk);
      EXPECT_EQ(walk[0], arcPoint(arc, ds));  // the first point to the bit
      for (int k = 0; k < 64; ++k)
        EXPECT_LT((walk[k] - arcPoint(arc, ds * (k + 1))).norm(), 1e-12 * (1.0 + ds * (k + 1)))
            << kappa << " " << heading << " " << k;
    }
  Vec2 none[1] = {{7.0, 7.0}};
  arcWalk(Arc{{0, 0}, 0, 0, 1}, 1.0, 0, none);
  EXPECT_EQ(none[0], Vec2(7.0, 7.0));  // no points asked, none written
}

TEST(Arc, WrapAngleIsTheRemainderToTheBit) {
  // The fast path for angles already in (-pi, pi] gives what std::remainder gives.
  Rng rng(11);
  for (int k = 0; k < 20000; ++k) {
    const double a = (rng.uniform() * 2.0 - 1.0) * (k % 2 == 0 ? M_PI * 1.000001 : 40.0);
    double r = std::remainder(a, 2.0 * M_PI);
    if (r <= -M_PI) r += 2.0 * M_PI;
    EXPECT_EQ(wrapAngle(a), r) << a;
  }
}

TEST(Box, DriftingBoxesApartMeanThePathsNeverComeThatClose) {
  // Pairs of paths wandering about a common motion: whenever their drifting boxes (in the frame
  // moving with the common motion, or with a wrong one) are apart by a distance, the two moving
  // linearly between their samples never come that close at the same moment; and of pairs flying
  // side by side, whose boxes of place overlap, the drifting boxes keep most apart.
  Rng rng(41);
  const Vec2 motion(2.0, 0.5);  // per step
  int apart = 0, apart_in_place = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + int(rng.uniform(0, 15));
    const Vec2 a0(rng.uniform(-8, 8), rng.uniform(-8, 8)), b0(rng.uniform(-8, 8), rng.uniform(-8, 8));
    std::vector<Vec2> a, b;
    Vec2 pa = a0, pb = b0;
    for (int k = 0; k < n; ++k) {
      pa += motion + Vec2(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4));
      pb += motion + Vec2(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4));
      a.push_back(pa);
      b.push_back(pb);
    }
    double closest = (a0 - b0).norm();
    Vec2 r0 = a0 - b0;
    for (int k = 0; k < n; ++k) {
      const Vec2 r1 = a[std::size_t(k)] - b[std::size_t(k)];
      closest = std::min(closest, closestOffset(r0, r1 - r0).norm());
      r0 = r1;
    }
    const double clear = 2.0;
    for (const Vec2& drift : {motion, Vec2(Vec2::Zero()), Vec2(-1.0, 3.0)}) {
      if (Box::drifting(a0, a, n, drift).apartFrom(Box::drifting(b0, b, n, drift), clear)) {
        EXPECT_GT(closest, clear) << "trial " << trial;
        apart += drift == motion;
      }
    }
    apart_in_place += Box::of(a0, a, n).apartFrom(Box::of(b0, b, n), clear);
    // With no motion the drifting box is the box of place.
    const Box zero = Box::drifting(a0, a, n, Vec2::Zero()), place = Box::of(a0, a, n);
    EXPECT_EQ(zero.lo, place.lo);
    EXPECT_EQ(zero.hi, place.hi);
  }
  EXPECT_GT(apart, 2 * apart_in_place);
  EXPECT_GT(apart, 500);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  Rng u(7);
  for (int i = 0; i < 10000; ++i) {
    const double v = u.uniform();
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
  }
  EXPECT_NE(Rng::derive(1, 0), Rng::derive(1, 1));
  EXPECT_EQ(Rng::derive(1, 5), Rng::derive(1, 5));
}

}  // namespace
}  // namespace e2coop

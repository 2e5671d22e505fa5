// The batched elementary functions (vector_math.hpp): accuracy against long double, the same
// results to the bit on every vector path, and the edges of their range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "e2coop/rng.hpp"
#include "e2coop/vector_math.hpp"
#include "e2coop/vector_path.hpp"

namespace e2coop {
namespace {

/// |a - b| in units of the last place of b (b a normal double).
double ulps(double a, long double b) {
  const double nearest = double(b);
  const double ulp = std::nextafter(std::fabs(nearest), std::numeric_limits<double>::infinity()) -
                     std::fabs(nearest);
  return double(std::fabs((long double)a - b) / ulp);
}

std::vector<double> arguments() {
  std::vector<double> x;
  Rng rng(21);
  for (int k = 0; k < 20000; ++k) x.push_back(rng.uniform(-708.0, 709.0));
  for (int k = 0; k < 20000; ++k) x.push_back(rng.uniform(-40.0, 0.0));  // the edge response's
  for (int k = 0; k < 2000; ++k) x.push_back(rng.uniform(-1e-6, 1e-6));
  for (double v : {0.0, -0.0, 1.0, -1.0, 0.5 * M_LN2, -0.5 * M_LN2, M_LN2, -708.0, 709.0})
    x.push_back(v);
  return x;
}

TEST(VectorMath, ExpIsWithinOneUlpOfTheTrueValue) {
  const std::vector<double> x = arguments();
  std::vector<double> y(x.size());
  expBatch(int(x.size()), x.data(), y.data());
  double worst = 0.0;
  std::size_t exact = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const long double truth = std::exp((long double)x[i]);
    const double e = ulps(y[i], truth);
    worst = std::max(worst, e);
    exact += y[i] == double(truth);
    ASSERT_LE(e, 1.0) << x[i];
  }
  // Most values are the correctly rounded ones.
  EXPECT_GT(double(exact) / double(x.size()), 0.9) << "worst " << worst << " ulp";
  EXPECT_EQ(y[x.size() - 9], 1.0);  // e^0
  EXPECT_EQ(y[x.size() - 8], 1.0);  // e^-0
}

TEST(VectorMath, ExpGivesTheSameBitsOnEveryPathEveryBatchLengthAndAlone) {
  const std::vector<double> x = arguments();
  const VectorPath saved = vectorPath();
  std::vector<double> reference(x.size());
  setVectorPath(VectorPath::Baseline);
  expBatch(int(x.size()), x.data(), reference.data());
  for (VectorPath path : availableVectorPaths()) {
    setVectorPath(path);
    std::size_t done = 0;
    for (int n = 1; done < x.size(); n = n % 19 + 1) {
      const std::size_t m = std::min(std::size_t(n), x.size() - done);
      std::vector<double> y(m);
      expBatch(int(m), &x[done], y.data());
      for (std::size_t i = 0; i < m; ++i) {
        ASSERT_EQ(std::memcmp(&y[i], &reference[done + i], sizeof(double)), 0)
            << vectorPathName(path) << " " << x[done + i];
        const double one = expOne(x[done + i]);
        ASSERT_EQ(std::memcmp(&one, &reference[done + i], sizeof(double)), 0) << x[done + i];
      }
      done += m;
    }
  }
  setVectorPath(saved);
}

TEST(VectorMath, ExpOutsideItsRangeIsZeroInfinityOrNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> x{-709.0, -1e300, -inf, 709.5, 1e300, inf, nan};
  std::vector<double> y(x.size());
  expBatch(int(x.size()), x.data(), y.data());
  EXPECT_EQ(y[0], 0.0);
  EXPECT_EQ(y[1], 0.0);
  EXPECT_EQ(y[2], 0.0);
  EXPECT_EQ(y[3], inf);
  EXPECT_EQ(y[4], inf);
  EXPECT_EQ(y[5], inf);
  EXPECT_TRUE(std::isnan(y[6]));
  // In place.
  expBatch(int(x.size()), x.data(), x.data());
  EXPECT_EQ(x[0], 0.0);
}

}  // namespace
}  // namespace e2coop

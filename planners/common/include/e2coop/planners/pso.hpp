#pragma once
// Particle swarm optimisation over a box in R^D (paper eq. 6), header-only and seeded.
//
//   v <- mu0 v + mu1 (pbest - x) + mu2 (gbest - x),   x <- x + v,
//   mu1, mu2 ~ U[0, acceleration] drawn independently per particle and iteration (the paper's
//   scalar coefficients; acceleration = 1 is the paper's U[0, 1]).
// Positions leaving the box are clamped to it and the velocity component that left is zeroed.
// Personal bests start at +infinity and the initial positions are evaluated (the MATLAB prototype
// gets both wrong). Seed positions, when given, replace the first random particles.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <vector>

#include "e2coop/rng.hpp"

namespace e2coop::pso {

struct Options {
  int particles = 20;
  int iterations = 10;
  double inertia = 0.5;       ///< mu0
  double acceleration = 1.0;  ///< upper bound of mu1, mu2
  double initial_velocity = 0.1;  ///< initial |v| per dimension, as a fraction of the box width
};

template <int D>
struct Result {
  Eigen::Matrix<double, D, 1> best;
  double value = std::numeric_limits<double>::infinity();
  int evaluations = 0;
};

template <int D, class Fitness>
Result<D> minimise(Fitness&& fitness, const Eigen::Matrix<double, D, 1>& lo,
                   const Eigen::Matrix<double, D, 1>& hi,
                   const std::vector<Eigen::Matrix<double, D, 1>>& seeds, const Options& options,
                   Rng& rng) {
  using Vec = Eigen::Matrix<double, D, 1>;
  const int n = std::max(1, options.particles);
  const Vec width = hi - lo;
  std::vector<Vec> x(n), v(n), pbest(n);
  std::vector<double> pbest_value(n, std::numeric_limits<double>::infinity());
  Result<D> result;
  result.best = lo + 0.5 * width;

  auto evaluate = [&](int i) {
    const double f = fitness(x[i]);
    ++result.evaluations;
    if (f < pbest_value[i]) {
      pbest_value[i] = f;
      pbest[i] = x[i];
    }
    if (f < result.value) {
      result.value = f;
      result.best = x[i];
    }
  };

  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < D; ++d) {
      x[i][d] = i < int(seeds.size()) ? std::clamp(seeds[i][d], lo[d], hi[d])
                                      : rng.uniform(lo[d], hi[d]);
      v[i][d] = options.initial_velocity * width[d] * rng.uniform(-1.0, 1.0);
    }
    pbest[i] = x[i];
    evaluate(i);
  }
  for (int it = 0; it < options.iterations; ++it) {
    for (int i = 0; i < n; ++i) {
      const double mu1 = rng.uniform(0.0, options.acceleration);
      const double mu2 = rng.uniform(0.0, options.acceleration);
      v[i] = options.inertia * v[i] + mu1 * (pbest[i] - x[i]) + mu2 * (result.best - x[i]);
      x[i] += v[i];
      for (int d = 0; d < D; ++d) {
        if (x[i][d] < lo[d] || x[i][d] > hi[d]) {
          x[i][d] = std::clamp(x[i][d], lo[d], hi[d]);
          v[i][d] = 0.0;
        }
      }
      evaluate(i);
    }
  }
  return result;
}

}  // namespace e2coop::pso

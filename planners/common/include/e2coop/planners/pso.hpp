#pragma once
// Particle swarm optimisation over a box in R^D (paper eq. 6), header-only and seeded.
//
//   v <- mu0 v + mu1 (pbest - x) + mu2 (gbest - x),   x <- x + v,
//   mu1, mu2 ~ U[0, acceleration] drawn independently per particle and iteration (the paper's
//   scalar coefficients; acceleration = 1 is the paper's U[0, 1]).
// Positions leaving the box are clamped to it and the velocity component that left is zeroed.
// Personal bests start at +infinity and the initial positions are evaluated (the MATLAB prototype
// gets both wrong). Seed positions, when given, replace the first random particles.
// A position met again (a particle held at a bound, a seed equal to another, a particle that no
// longer moves) takes the value it had: the fitness must be a pure function of the position, and
// the search is then the same, bit for bit, with fewer calls.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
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
  /// A position equal, bit for bit, to one evaluated before in the same search takes its value
  /// without a call (false: every particle of every round calls the fitness).
  bool reuse_repeated = true;
};

template <int D>
struct Result {
  Eigen::Matrix<double, D, 1> best;
  double value = std::numeric_limits<double>::infinity();
  int evaluations = 0;  ///< particle positions scored, the initial ones included
  int reused = 0;       ///< of those, the positions met before (no fitness call)
};

namespace detail {

/// The values of the positions a search has scored, keyed by their bits (so that -0.0 and 0.0,
/// which a fitness may tell apart, are different keys): open addressing, sized for every position
/// of the search, so it never fills.
template <int D>
class Scored {
  static_assert(D > 0, "a fixed number of dimensions");

 public:
  explicit Scored(int capacity) {
    std::size_t size = 16;
    while (size < 2 * std::size_t(std::max(capacity, 1))) size *= 2;
    slots_.resize(size);
    mask_ = size - 1;
  }
  /// The slot of `x`: holds its value if `found`, else is where it goes.
  struct Slot {
    bool found;
    std::size_t index;
  };
  Slot find(const Eigen::Matrix<double, D, 1>& x) const {
    Key key;
    std::memcpy(key.bits, x.data(), sizeof key.bits);
    std::size_t i = hash(key) & mask_;
    while (slots_[i].used) {
      if (std::memcmp(slots_[i].key.bits, key.bits, sizeof key.bits) == 0) return {true, i};
      i = (i + 1) & mask_;
    }
    return {false, i};
  }
  double value(const Slot& slot) const { return slots_[slot.index].value; }
  void put(const Slot& slot, const Eigen::Matrix<double, D, 1>& x, double value) {
    Entry& e = slots_[slot.index];
    std::memcpy(e.key.bits, x.data(), sizeof e.key.bits);
    e.value = value;
    e.used = true;
  }

 private:
  struct Key {
    std::uint64_t bits[D];
  };
  struct Entry {
    Key key{};
    double value = 0.0;
    bool used = false;
  };
  static std::size_t hash(const Key& key) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (int d = 0; d < D; ++d) {
      h ^= key.bits[d] + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdull;
      h ^= h >> 33;
    }
    return std::size_t(h);
  }
  std::vector<Entry> slots_;
  std::size_t mask_ = 0;
};

}  // namespace detail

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

  detail::Scored<D> scored(options.reuse_repeated ? n * (std::max(0, options.iterations) + 1) : 0);
  auto evaluate = [&](int i) {
    double f;
    if (options.reuse_repeated) {
      const auto slot = scored.find(x[i]);
      if (slot.found) {
        f = scored.value(slot);
        ++result.reused;
      } else {
        f = fitness(x[i]);
        scored.put(slot, x[i], f);
      }
    } else {
      f = fitness(x[i]);
    }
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

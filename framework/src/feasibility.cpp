#include "e2coop/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2coop {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kRates = 13;

/// The member's position at time t of the manoeuvre (straight for `delay`, turning at `rate` for
/// `tau`, then straight), from the start of the encounter.
Vec2 flown(const Encounter& e, double delay, double rate, double tau, double t) {
  const Vec2 dir0(std::cos(e.heading), std::sin(e.heading));
  if (t <= delay) return e.member + dir0 * (e.speed * t);
  Vec2 p = e.member + dir0 * (e.speed * delay);
  const double turning = std::min(t - delay, tau);
  double heading = e.heading;
  if (std::abs(rate) < 1e-12) {
    p += dir0 * (e.speed * turning);
  } else {
    const double r = e.speed / rate;  // signed turning radius
    const double h1 = heading + rate * turning;
    p += Vec2(std::sin(h1) - std::sin(heading), std::cos(heading) - std::cos(h1)) * r;
    heading = h1;
  }
  const double straight = t - delay - turning;
  if (straight > 0) p += Vec2(std::cos(heading), std::sin(heading)) * (e.speed * straight);
  return p;
}

/// The time the manoeuvre's closest approach to the obstacle is over: once the member flies
/// straight, the relative motion is linear and the distance only grows after its minimum.
double passed(const Encounter& e, double delay, double rate, double tau) {
  const double end = delay + tau;
  const double heading = e.heading + rate * tau;
  const Vec2 rel = flown(e, delay, rate, tau, end) - (e.obstacle + e.obstacle_velocity * end);
  const Vec2 closing = e.speed * Vec2(std::cos(heading), std::sin(heading)) - e.obstacle_velocity;
  const double c2 = closing.squaredNorm();
  return end + (c2 > 0.0 ? std::max(0.0, -rel.dot(closing) / c2) : 0.0);
}

/// Over the family, the least distance each manoeuvre keeps; stops at the first manoeuvre that
/// keeps `stop_at` (canHoldSafeguard) or, with stop_at infinite, returns the best of them.
double familyBest(const Encounter& e, const EncounterLimits& l, double stop_at) {
  const double need = l.required_distance;
  const double start = (e.member - e.obstacle).norm();
  if (start < need && std::isfinite(stop_at)) return start;
  const double dt = std::max(l.time_step, 1e-3);
  // Long enough for the obstacle to pass whatever the member does: the time to close the present
  // distance plus the safeguard at the slowest closing speed that still matters, and a half turn.
  const double relative = std::max(1.0, (e.obstacle_velocity.norm() + e.speed));
  const double half_turn = l.max_turn_rate > 0 ? kPi / l.max_turn_rate : 0.0;
  const double horizon = std::min(120.0, 2.0 * (start + need) / relative + half_turn + dt);
  const double sample = dt / 4.0;
  double best = 0.0;
  for (int k = 0; k < kRates; ++k) {
    // Rates from 0 outwards, alternating sides: the easy manoeuvres are found first.
    const int side = (k % 2 == 0) ? 1 : -1;
    const double rate = side * l.max_turn_rate * double((k + 1) / 2) / double(kRates / 2);
    const double longest = std::abs(rate) > 0 ? kPi / std::abs(rate) : 0.0;
    for (double tau = 0.0; tau <= longest + 1e-9; tau += 2.0 * dt) {
      // This manoeuvre's least distance; abandoned once it cannot keep stop_at (when finite) or
      // is no better than the best so far.
      const bool holding = std::isfinite(stop_at);
      const double until = e.buildings ? passed(e, dt, rate, tau) : 0.0;
      double least = std::numeric_limits<double>::infinity();
      double clear_until = -1.0;  // the buildings are known to be clear up to this time
      for (double t = 0.0; t <= horizon; t += sample) {
        const Vec2 p = flown(e, dt, rate, tau, t);
        const Vec2 o = e.obstacle + e.obstacle_velocity * t;
        least = std::min(least, (p - o).norm());
        for (const auto& other : e.others)
          if ((p - (other.position + other.velocity * t)).norm() < other.required_distance)
            least = -1.0;  // breaks another obstacle's distance: not a manoeuvre that holds
        if (e.buildings && t <= until && t > clear_until) {
          const double c = e.buildings(p);
          if (!(c > 0.0)) least = -1.0;  // into a building: not a manoeuvre the member has
          clear_until = t + (e.speed > 0.0 ? c / e.speed : std::numeric_limits<double>::infinity());
        }
        if (holding ? least < stop_at : least <= best) break;
      }
      best = std::max(best, least);
      if (best >= stop_at) return best;
      if (std::abs(rate) < 1e-12) break;  // straight on: tau does not matter
    }
  }
  return best;
}

}  // namespace

bool canHoldSafeguard(const Encounter& e, const EncounterLimits& l) {
  return familyBest(e, l, l.required_distance) >= l.required_distance;
}

double bestSafeguardDistance(const Encounter& e, const EncounterLimits& l) {
  return familyBest(e, l, std::numeric_limits<double>::infinity());
}

}  // namespace e2coop

// E2Coop's vertical choice in 3-D (e2coop_vertical.hpp).
#include "e2coop/planners/e2coop_vertical.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2coop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

/// (P(v, 0, w) - P(v, 0, 0)) |dz| / |w|: the energy above level flight of changing altitude by
/// |dz| at rate w (signed), at horizontal speed v.
double climbEnergy(double dz, double w, double v, const EnergyModel& model) {
  if (dz == 0.0 || w == 0.0) return 0.0;
  return (model.power(v, 0.0, w) - model.power(v, 0.0)) * std::abs(dz) / std::abs(w);
}

}  // namespace

double verticalReachTime(double dz, double w0, const VerticalLimits& limits) {
  if (dz == 0.0) return 0.0;
  const double dt = limits.time_step;
  if (!(dt > 0.0)) return kInf;
  const double sign = dz > 0.0 ? 1.0 : -1.0;
  const double target_rate = sign * (dz > 0.0 ? limits.max_climb_rate : limits.max_descent_rate);
  const double change = limits.max_vertical_accel * dt;
  double z = 0.0, w = w0, t = 0.0;
  constexpr double kLongest = 600.0;  // s: beyond this, never
  while (t < kLongest) {
    w = std::clamp(target_rate, w - change, w + change);
    z += w * dt;
    t += dt;
    if (sign * z >= std::abs(dz)) return t;
  }
  return kInf;
}

double roundEnergy(double offset, double speed, double t_out, double time_step,
                   const EnergyModel& model) {
  if (!(offset > 0.0)) return 0.0;
  if (!(speed > 0.0) || !(time_step > 0.0)) return kInf;
  t_out = std::max(t_out, time_step);
  const double straight = model.power(speed, 0.0);
  double energy = 0.0;
  // Half a cosine out over t_out and the same back: lateral speed and acceleration at each step's
  // middle; the curvature is the lateral acceleration over the speed squared.
  const int steps = int(std::ceil(2.0 * t_out / time_step));
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 0.5) * time_step;
    const double phase = kPi * std::fmod(t, t_out) / t_out;
    const double lateral_speed = 0.5 * offset * kPi / t_out * std::sin(phase);
    const double lateral_accel = 0.5 * offset * kPi * kPi / (t_out * t_out) * std::cos(phase);
    if (std::abs(lateral_speed) >= speed) return kInf;
    const double curvature = lateral_accel / (speed * speed);
    // The power above straight flight at the turn, and the forward progress lost (flown later at
    // straight flight's power).
    const double forward = std::sqrt(speed * speed - lateral_speed * lateral_speed);
    energy += (model.power(speed, curvature) - straight) * time_step +
              straight * (speed - forward) / speed * time_step;
  }
  return energy;
}

VerticalChoice chooseVertical(const UavState& member, const std::vector<ObstacleState>& threats,
                              const VerticalLimits& limits, const EnergyModel& model,
                              double guided_heading) {
  VerticalChoice c;
  if (!(member.speed > 0.0)) return c;
  std::vector<Vec2> velocities{member.speed *
                               Vec2(std::cos(member.heading), std::sin(member.heading))};
  if (std::isfinite(guided_heading))
    velocities.push_back(member.speed * Vec2(std::cos(guided_heading), std::sin(guided_heading)));
  double over = member.altitude;  // at least where it is
  double under = over;
  bool vertical_possible = true;
  double deadline = kInf, lateral = 0.0, first_pass = kInf;
  for (const ObstacleState& o : threats) {
    for (const Vec2& velocity : velocities) {
      const Vec2 r = o.position - member.position, v = o.velocity - velocity;
      const double keep = limits.d_obs + o.radius + limits.uav_radius;
      const double vv = v.squaredNorm();
      const double t_ca = vv > 0.0 ? std::max(0.0, -r.dot(v) / vv) : 0.0;
      const double miss = (r + t_ca * v).norm();
      if (miss >= keep) continue;  // its straight pass already keeps the safeguard
      c.conflict = true;
      lateral = std::max(lateral, keep - miss + limits.margin);
      first_pass = std::min(first_pass, t_ca);
      if (!(vv > 0.0)) {
        vertical_possible = false;  // it flies with the member: a pass without end
        continue;
      }
      const double half = std::sqrt(keep * keep - miss * miss) / std::sqrt(vv);
      const double t_in = std::max(0.0, t_ca - half), t_out = t_ca + half;
      const double rise_in = o.climb_rate * t_in, rise_out = o.climb_rate * t_out;
      const double gap = limits.d_obs_vertical + 0.5 * o.height + o.radius + limits.uav_radius +
                         limits.margin;
      over = std::max(over, o.altitude + std::max(rise_in, rise_out) + gap);
      under = std::min(under, o.altitude + std::min(rise_in, rise_out) - gap);
      deadline = std::min(deadline, t_in);
    }
  }
  if (!c.conflict) return c;
  c.deadline = deadline;
  c.round_energy = roundEnergy(lateral, member.speed, first_pass, limits.time_step, model);
  c.vertical_energy = kInf;
  if (!vertical_possible) return c;
  auto consider = [&](double target, bool is_over) {
    if (target > limits.ceiling || target < limits.floor) return;
    const double dz = target - member.altitude;
    if (verticalReachTime(dz, member.climb_rate, limits) > deadline) return;
    const double up = limits.max_climb_rate, down = -limits.max_descent_rate;
    // There and back again: up then down for over, down then up for under.
    const double e = dz > 0.0 ? climbEnergy(dz, up, member.speed, model) +
                                    climbEnergy(dz, down, member.speed, model)
                              : climbEnergy(dz, down, member.speed, model) +
                                    climbEnergy(dz, up, member.speed, model);
    if (e < c.vertical_energy) {
      c.vertical_energy = e;
      c.target = target;
      c.over = is_over;
    }
  };
  consider(over, true);
  consider(under, false);
  c.vertical = c.vertical_energy < c.round_energy;
  return c;
}

}  // namespace e2coop

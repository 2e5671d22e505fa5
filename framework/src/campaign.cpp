// The randomized safety campaign's generator, avoidability criterion and judgement of a flight
// (docs/safety.md).
#include "e2coop/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "e2coop/rng.hpp"

namespace e2coop {
namespace {

constexpr double kPiC = 3.14159265358979323846;
constexpr double kMinMemberGap = 5.0;  ///< m, members start at least this far apart
constexpr double kEscapeMargin = 1.0;  ///< m, sideways clearance beyond touching bodies

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}
std::string vec(const Vec2& v) { return "[" + num(v.x()) + ", " + num(v.y()) + "]"; }

int uniformInt(Rng& rng, int lo, int hi) {
  return lo + static_cast<int>(rng.next() % static_cast<std::uint64_t>(hi - lo + 1));
}

Vec2 unit(double angle) { return Vec2(std::cos(angle), std::sin(angle)); }

/// Radius of a disc that holds a static obstacle's footprint.
double footprintRadius(const StaticObstacleSpec& s) {
  if (s.shape == StaticObstacleSpec::Shape::Box) return 0.5 * std::hypot(s.size.x(), s.size.y());
  return s.radius;
}

/// First time >= 0 at which |p + v t| <= r, or a negative number when never.
double firstWithin(const Vec2& p, const Vec2& v, double r) {
  const double c = p.squaredNorm() - r * r;
  if (c <= 0.0) return 0.0;
  const double a = v.squaredNorm();
  const double b = 2.0 * p.dot(v);
  if (a < 1e-12 || b >= 0.0) return -1.0;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return -1.0;
  return (-b - std::sqrt(disc)) / (2.0 * a);
}

}  // namespace

std::string randomScenarioYaml(std::uint64_t seed, bool degraded, bool three_d) {
  Rng rng(Rng::derive(seed, 0xCA3Bu));
  Rng rng3(Rng::derive(seed, 0x3D3Du));  // the 3-D draws, apart from the case's own
  std::ostringstream y;
  const int n = uniformInt(rng, 2, 20);
  const double speed = rng.uniform(4.0, 10.0);
  const double heading = rng.uniform(-kPiC, kPiC);
  const double length = rng.uniform(150.0, 250.0);
  const double d_a = rng.uniform(30.0, 60.0);
  const double d_obs = rng.uniform(5.0, 16.0);
  const double d_v2v = rng.uniform(0.5, 5.0);
  const double uav_radius = 0.3;
  const Vec2 destination = length * unit(heading);

  y << "# e2coop campaign case " << seed << (degraded ? " (degraded)" : "")
    << (three_d ? " (3-D)" : "") << "\n";
  y << "name: campaign-" << seed << (degraded ? "-degraded" : "") << (three_d ? "-3d" : "")
    << "\n";
  const double altitude = rng3.uniform(40.0, 80.0);
  if (three_d) {
    y << "dimensions: 3\naltitude:\n  floor: 5\n  ceiling: " << num(altitude + 60.0) << "\n";
  }
  y << "time_step: 0.2\n";
  y << "max_time: " << num(std::ceil(2.0 * length / speed + 30.0)) << "\n";
  y << "swarm:\n  count: " << n << "\n";
  std::vector<Vec2> members;
  double swarm_radius = 0.0;  // m, largest member distance from the centre
  if (rng.uniform() < 0.6) {
    const double minimum = kMinMemberGap / (2.0 * std::sin(kPiC / n));
    swarm_radius = std::max(minimum, 4.0) * rng.uniform(1.0, 1.6);
    y << "  formation: circle\n  radius: " << num(swarm_radius) << "\n  center: [0, 0]\n";
  } else {
    // Random members in a disc around the origin, at least kMinMemberGap apart.
    const double disc = kMinMemberGap * std::sqrt(double(n)) * rng.uniform(0.9, 1.5);
    while (members.size() < static_cast<std::size_t>(n)) {
      const double grow = 1.0 + 0.01 * double(members.size());  // always terminates
      const Vec2 p = disc * grow * std::sqrt(rng.uniform()) * unit(rng.uniform(0.0, 2 * kPiC));
      bool clear = true;
      for (const Vec2& q : members) clear = clear && (p - q).norm() >= kMinMemberGap;
      if (clear) members.push_back(p);
    }
    y << "  formation: members\n  members:\n";
    for (const Vec2& p : members) {
      y << "    - " << vec(p) << "\n";
      swarm_radius = std::max(swarm_radius, p.norm());
    }
  }
  if (three_d) y << "  altitude: " << num(altitude) << "\n";
  y << "  heading_deg: " << num(heading * 180.0 / kPiC) << "\n  speed: " << num(speed)
    << "\n  destination: " << vec(destination) << "\n  uav_radius: " << uav_radius
    << "\n  vehicle: quad_industrial\n";

  // Dynamic obstacles: from random bearings at 0..10 m/s, most on intercept courses.
  const Vec2 travel = speed * unit(heading);
  const int obstacles = uniformInt(rng, 1, 5);
  y << "obstacles:\n";
  for (int k = 0; k < obstacles; ++k) {
    const double radius = rng.uniform(0.3, 1.5);
    double v = rng.uniform() < 0.15 ? 0.0 : rng.uniform(0.0, 10.0);
    // Heading: moving away from a bearing relative to the swarm's course (0 = coming head-on).
    const double bearing = heading + rng.uniform(-kPiC, kPiC);
    const double motion = bearing + kPiC;
    if ((travel - v * unit(motion)).norm() < 1.0) v = 0.0;  // never a co-moving obstacle
    const double start_clear = d_a + 2.0 * swarm_radius + radius + 10.0;
    if (rng.uniform() < 0.7) {
      // Meets the centre's path when the centre gets 20..70 % of the way.
      const double meet = rng.uniform(0.2, 0.7) * length / speed;
      const double closing = (travel - v * unit(motion)).norm();
      const double distance = std::max(start_clear, closing * meet);
      y << "  - intercept_distance: " << num(distance) << "\n";
    } else {
      const double distance = rng.uniform(start_clear, start_clear + 150.0);
      const Vec2 at = 0.5 * destination + distance * unit(rng.uniform(0.0, 2 * kPiC));
      // Outside the start zone whatever the draw.
      const Vec2 p = at.norm() < start_clear ? at.normalized() * start_clear : at;
      y << "  - position: " << vec(p) << "\n";
    }
    y << "    speed: " << num(v) << "\n    heading_deg: " << num(motion * 180.0 / kPiC)
      << "\n    radius: " << num(radius) << "\n";
    const double offset = rng3.uniform(-15.0, 15.0);
    const bool column = rng3.uniform() < 0.2;
    const double height = rng3.uniform(10.0, 60.0);
    double climb = rng3.uniform() < 0.5 ? 0.0 : rng3.uniform(-1.5, 1.5);
    // Never into the ground or above the band's ceiling within the flight's time.
    const double span = std::ceil(2.0 * length / speed + 30.0);
    climb = std::clamp(climb, (5.0 - (altitude + offset)) / span, (60.0 - offset) / span);
    if (three_d) {
      y << "    altitude: " << num(altitude + offset) << "\n    climb_rate: " << num(climb) << "\n";
      if (column) y << "    shape: cylinder\n    height: " << num(height) << "\n";
    }
  }

  // 0..2 buildings beside the straight path.
  const int statics = uniformInt(rng, 0, 2);
  if (statics > 0) y << "static_obstacles:\n";
  for (int k = 0; k < statics; ++k) {
    const double along = rng.uniform(0.25, 0.75) * length;
    const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
    const int shape = uniformInt(rng, 0, 2);
    const double size = rng.uniform(4.0, 15.0);
    const double footprint = shape == 0 ? size * std::sqrt(0.5) : 0.5 * size;
    const double offset = swarm_radius + footprint + rng.uniform(10.0, 40.0);
    const Vec2 c = along * unit(heading) + side * offset * unit(heading + 0.5 * kPiC);
    if (shape == 0) {
      y << "  - type: box\n    center: " << vec(c) << "\n    size: [" << num(size) << ", "
        << num(size) << ", " << num(rng.uniform(10.0, 40.0)) << "]\n    yaw_deg: "
        << num(rng.uniform(0.0, 90.0)) << "\n";
    } else if (shape == 1) {
      y << "  - type: cylinder\n    center: " << vec(c) << "\n    radius: " << num(0.5 * size)
        << "\n    height: " << num(rng.uniform(10.0, 40.0)) << "\n";
    } else {
      y << "  - type: sphere\n    center: " << vec(c) << "\n    radius: " << num(0.5 * size)
        << "\n";
    }
  }

  y << "sensing:\n  detection_range: " << num(std::max(50.0, d_a + 20.0))
    << "\n  avoid_distance: " << num(d_a) << "\n";
  if (degraded) y << "  range_noise: " << kCampaignRangeNoise << "\n";
  if (degraded) y << "communication:\n  loss: " << kCampaignLoss << "\n";
  y << "safety:\n  d_obs: " << num(d_obs) << "\n  d_v2v: " << num(d_v2v) << "\n";
  const double vertical = rng3.uniform(0.5, 1.0);
  if (three_d) y << "  d_obs_vertical: " << num(vertical * d_obs) << "\n";
  return y.str();
}

Scenario randomScenario(std::uint64_t seed, bool degraded, bool three_d) {
  return parseScenario(randomScenarioYaml(seed, degraded, three_d),
                       "campaign-" + std::to_string(seed) + (degraded ? "-degraded" : "") +
                           (three_d ? "-3d" : ""));
}

double lateralEscapeTime(double width, double speed, double turn_rate) {
  if (width <= 0.0) return 0.0;
  const double reach = speed / turn_rate;  // turning radius
  const double c = 1.0 - width / reach;
  if (c < -1.0) return kInfinity;
  return std::acos(c) / turn_rate;
}

Avoidability assessAvoidability(const Scenario& sc) {
  const auto starts = sc.initialPositions();
  Vec2 centre = Vec2::Zero();
  for (const Vec2& p : starts) centre += p;
  centre /= double(starts.size());
  const double d_a = sc.sensing.avoid_distance;
  const double turn_rate = sc.guidance.max_turn_rate_deg * kPiC / 180.0;
  const Vec2 travel = (sc.swarm.destination - centre).normalized() * sc.swarm.speed;
  auto fail = [](std::string why) { return Avoidability{false, std::move(why)}; };

  for (std::size_t s = 0; s < sc.static_obstacles.size(); ++s) {
    const auto& b = sc.static_obstacles[s];
    const double r = footprintRadius(b);
    for (std::size_t i = 0; i < starts.size(); ++i) {
      if ((starts[i] - b.center).norm() - r < d_a)
        return fail("member " + std::to_string(i) + " starts within D_a of building " +
                    std::to_string(s));
    }
    if ((sc.swarm.destination - b.center).norm() - r <
        sc.guidance.goal_tolerance + sc.swarm.uav_radius)
      return fail("building " + std::to_string(s) + " covers the destination");
  }
  for (std::size_t j = 0; j < sc.obstacles.size(); ++j) {
    const auto& o = sc.obstacles[j];
    const Vec2 ov = o.velocity();
    const double touch = sc.swarm.uav_radius + o.radius;
    // The swarm's trigger: the first time any member (flying the nominal straight course) comes
    // within D_a of this obstacle (grown by the lead time times its speed, as the simulator does).
    const double d_a_j = d_a + sc.sensing.avoid_lead_time * ov.norm();
    double trigger = kInfinity;
    for (const Vec2& p : starts) {
      const double t = firstWithin(o.position - p, ov - travel, d_a_j + touch);
      if (t == 0.0)
        return fail("obstacle " + std::to_string(j) + " starts within D_a of a member");
      if (t > 0.0) trigger = std::min(trigger, t);
    }
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const double contact = firstWithin(o.position - starts[i], ov - travel, touch);
      if (contact < 0.0) continue;  // the nominal course misses this obstacle
      const double closing = (ov - travel).norm();
      const double available = contact - trigger;
      // The member reacts one planning step late, then turns at the nominal turn-rate limit until
      // it is sideways out of the obstacle's path; the obstacle's speed across the member's
      // course does not help it.
      const double escape =
          sc.time_step + lateralEscapeTime(touch + kEscapeMargin, sc.swarm.speed, turn_rate);
      if (!(available >= escape)) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "obstacle %zu reaches member %zu %.2f s after the swarm starts avoiding "
                      "(closing %.1f m/s), escape needs %.2f s",
                      j, i, available, closing, escape);
        return fail(buf);
      }
    }
  }
  return {};
}

CaseOutcome judgeFlight(const Flight& flight) {
  const FlightMetrics& m = flight.metrics;
  CaseOutcome c;
  c.collided = m.collisions > 0;
  c.obstacle_violation = m.obstacle_violations > 0;
  c.uav_violation = m.uav_violations > 0;
  c.reached_goal = m.reached_goal;
  c.min_obstacle_distance = m.min_obstacle_distance;
  c.min_uav_distance = m.min_uav_distance;
  auto bad = [](double v) { return !std::isfinite(v); };
  // Distances are infinite when never measured (no building); NaN is wrong everywhere.
  auto nan = [](double v) { return std::isnan(v); };
  bool nf = nan(m.min_obstacle_distance) || nan(m.min_uav_distance) ||
            nan(m.min_static_distance) || bad(m.turning_energy) || bad(m.flight_energy) ||
            bad(m.total_turning) || bad(m.path_length) || bad(m.flight_time) ||
            bad(m.plan_time_mean_us) || bad(m.plan_time_p99_us);
  for (const auto& u : m.uavs) {
    nf = nf || nan(u.min_obstacle_distance) || nan(u.min_uav_distance) ||
         nan(u.min_static_distance) || bad(u.turning_energy) || bad(u.flight_energy) ||
         bad(u.total_turning) || bad(u.path_length);
  }
  for (const auto& e : m.episodes) nf = nf || nan(e.min_distance) || bad(e.start);
  for (const auto& s : flight.trajectory) {
    nf = nf || bad(s.t) || bad(s.state.position.x()) || bad(s.state.position.y()) ||
         bad(s.state.heading) || bad(s.state.speed);
  }
  for (const auto& s : flight.obstacles)
    nf = nf || bad(s.t) || bad(s.position.x()) || bad(s.position.y());
  c.non_finite = nf;
  return c;
}

}  // namespace e2coop

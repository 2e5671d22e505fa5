#pragma once
// The randomized safety campaign (docs/safety.md): seeded random scenarios, each a valid scenario
// file, the criterion that says whether a case is physically avoidable, and what one flight of a
// case is judged by (collisions, violations of D_obs and D_v2v, goal, NaN/inf in any output).

#include <cstdint>
#include <string>

#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop {

/// The degraded variant of a case: the same geometry with this range noise and message loss.
constexpr double kCampaignRangeNoise = 0.5;  ///< m, standard deviation of a measured range
constexpr double kCampaignLoss = 0.2;        ///< probability that one message is lost

/// The scenario file of case `seed` (YAML text, parsed by parseScenario). `degraded` adds
/// sensing.range_noise and communication.loss and changes nothing else, so a seed's perfect and
/// degraded cases fly the same geometry.
/// `three_d` (`campaign --three-d`) flies the same case in 3-D: the swarm at 40-80 m, each
/// obstacle within 15 m above or below it (a fifth of them vertical cylinders 10-60 m tall, some
/// climbing or descending at up to 1.5 m/s), a vertical safeguard of 0.5-1 times D_obs, the
/// buildings on the ground; its draws come from a generator of their own, so the 2-D geometry
/// is the same. Not with `degraded` (3-D sensing is perfect for now).
std::string randomScenarioYaml(std::uint64_t seed, bool degraded, bool three_d = false);
/// The same, parsed (file name "campaign-<seed>", "-degraded" or "-3d" added).
Scenario randomScenario(std::uint64_t seed, bool degraded, bool three_d = false);

/// Whether a case can be flown without a collision at all (docs/safety.md, "Avoidability"), and
/// if not, why (the first reason found).
struct Avoidability {
  bool avoidable = true;
  std::string reason;  ///< empty when avoidable
};
Avoidability assessAvoidability(const Scenario& scenario);

/// The time a member flying at `speed` needs to move `width` sideways from a straight course when
/// it turns at `turn_rate` (rad/s) from the start: speed/turn_rate * (1 - cos(turn_rate t)) =
/// width. Infinite when turning cannot get that far (width > 2 speed / turn_rate).
double lateralEscapeTime(double width, double speed, double turn_rate);

/// What a campaign records of one flight.
struct CaseOutcome {
  bool collided = false;            ///< any body contact (obstacle, member or building)
  bool obstacle_violation = false;  ///< a member closer than D_obs to an obstacle at some step
  bool uav_violation = false;       ///< two members closer than D_v2v at some step
  bool reached_goal = false;
  bool non_finite = false;  ///< NaN or inf in a metric, a trajectory sample or an obstacle sample
  double min_obstacle_distance = kInfinity, min_uav_distance = kInfinity;
};
CaseOutcome judgeFlight(const Flight& flight);

}  // namespace e2coop

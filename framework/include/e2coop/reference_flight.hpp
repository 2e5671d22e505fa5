#pragma once
// The reference flight of a scenario: the same swarm flying the same scenario (start, formation,
// destination, vehicle, guidance, sensing and communication, seed) with no obstacles and no
// buildings. Nothing triggers avoidance there, so no local planner is ever asked to plan and the
// flight is the same whichever planner the scenario is flown with. A flight's avoidance energy is
// its flight energy above this one's (metrics.hpp): what avoiding cost the batteries.

#include <cstdint>
#include <string>
#include <vector>

#include "e2coop/scenario.hpp"

namespace e2coop {

struct ReferenceFlight {
  double flight_energy = 0.0;             ///< J, summed over the members
  std::vector<double> uav_flight_energy;  ///< J, per member
  double flight_time = 0.0;               ///< s
  bool reached_goal = false;
};

/// The scenario without its obstacles and buildings.
Scenario referenceScenario(const Scenario& scenario);

/// A text that is equal for two scenarios exactly when every schema key of theirs holds the same
/// value (numbers bit for bit); the name and the file they came from do not count.
std::string canonicalScenarioText(const Scenario& scenario);

/// The reference flight of `scenario` flown with `seed`, flown once per process and scenario
/// (cached by canonicalScenarioText of the reference scenario and the seed; thread-safe).
const ReferenceFlight& referenceFlight(const Scenario& scenario, std::uint64_t seed);

}  // namespace e2coop

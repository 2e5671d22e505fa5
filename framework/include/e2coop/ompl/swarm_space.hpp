#pragma once
// The swarm as an OMPL problem: one SE2 component per member, a SpaceInformation that carries the
// scenario's world (dynamic obstacles, sensing, safety distances) to the planners, and the goal
// "swarm centre within the goal tolerance of the destination". With these, every swarm planner
// keeps OMPL's allocator signature PlannerPtr(const SpaceInformationPtr&).

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include <memory>

#include "e2coop/scenario.hpp"
#include "e2coop/world.hpp"

namespace e2coop::omplx {

/// N SE2 components, component i is member i. Bounds cover the scenario with a margin.
class SwarmStateSpace : public ompl::base::CompoundStateSpace {
 public:
  explicit SwarmStateSpace(const Scenario& scenario);
  std::size_t members() const { return getSubspaceCount(); }

  /// Member i's pose in a state of this space.
  static UavState member(const ompl::base::State* state, std::size_t i);
  static void setMember(ompl::base::State* state, std::size_t i, const Vec2& position,
                        double heading);
};

class SwarmSpaceInformation : public ompl::base::SpaceInformation {
 public:
  explicit SwarmSpaceInformation(Scenario scenario);
  const Scenario& scenario() const { return scenario_; }
  /// Writes the scenario's initial formation into `state`.
  void initialState(ompl::base::State* state) const;
  /// Every member pair apart and no member touching a building or an obstacle body at t = 0.
  bool startValid(const ompl::base::State* state) const;

 private:
  Scenario scenario_;
  std::shared_ptr<World> world_;  ///< static geometry for the validity checker
};

/// Swarm centre within the scenario's goal tolerance of its destination.
class SwarmGoal : public ompl::base::GoalRegion {
 public:
  explicit SwarmGoal(const ompl::base::SpaceInformationPtr& si);
  double distanceGoal(const ompl::base::State* state) const override;
};

/// A SimpleSetup for a scenario: start = the initial formation, goal = SwarmGoal.
std::shared_ptr<ompl::geometric::SimpleSetup> makeSwarmSetup(const Scenario& scenario);

}  // namespace e2coop::omplx

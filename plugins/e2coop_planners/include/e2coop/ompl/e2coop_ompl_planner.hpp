#pragma once
// E2Coop's OMPL face. On a swarm scenario (an e2coop SwarmSpaceInformation) it is the framework's
// SwarmPlanner, unchanged. On an ordinary OMPL problem in a RealVectorStateSpace of 2 or 3
// dimensions, an SE2StateSpace or an SE3StateSpace it runs E2Coop's single-robot mode
// (e2coop/planners/e2coop_single.hpp); other spaces are refused by setup() (ompl::Exception):
//
//  - 3-D (a first step): the 2-D plan in a plane through the start and the start-goal line, the
//    horizontal one first, then the planes turned about the line by 30 degrees (six in all) until
//    one gives an exact solution (else the approximate path closest to the goal of all). Clearance
//    and validity are the checker's at the plane's points (3-D clearance is a safe bound of the
//    plane's), positions outside the 3-D bounds are invalid, SE3 states keep the start's rotation
//    (the target state is appended at the end when the motion to it is valid).
//
//  - Needs: a start state, a goal that is a GoalState or a GoalSampleableRegion that can sample (the
//    sampled state nearest the start is the target; the goal is reached when isSatisfied()), and a
//    StateValidityChecker. Its clearance() is used when it is meaningful: the checker declares a
//    clearance computation type, or clearance() is non-zero at some valid state among the start and a
//    5 x 5 grid over the bounds. Otherwise (OMPL's default clearance() returns 0) the field is built
//    from isValid() alone, by rays (parameter "rays"); slower, same results for the same geometry.
//    SE2: validity and clearance are queried at the start's yaw while the field is built; the path's
//    states carry the arcs' headings and every motion is checked with them.
//  - Step length L = step_fraction x the space's maximum extent.
//  - Returns og::PathGeometric from the start; every motion passes si->checkMotion. EXACT_SOLUTION
//    when the last state satisfies the goal: the robot flies onto the target position (the core's
//    tolerance is the goal's threshold) and, when that state does not satisfy the goal yet (SE2 yaw),
//    the target state itself is appended if the motion to it is valid. APPROXIMATE_SOLUTION, with
//    the path cut at the state closest to the goal, when the plan is blocked, runs over its length
//    limit, a motion fails checkMotion, or the termination condition stops it (as OMPL's planners
//    do). INVALID_START, UNRECOGNIZED_GOAL_TYPE, or ABORT (another state space) with an error
//    message otherwise.

#include <memory>
#include <optional>
#include <string>

#include "e2coop/ompl/swarm_planner.hpp"
#include "e2coop/planners/e2coop_planner.hpp"
#include "e2coop/planners/e2coop_single.hpp"

namespace e2coop::omplx {

/// Every parameter is the local planner's (E2CoopPlanner, e2coop_planner.hpp: E2Coop's, the
/// single-robot mode's and step_fraction), declared on params() by SwarmPlanner; the single-robot
/// mode reads them back from it.
class E2CoopOmplPlanner : public SwarmPlanner {
 public:
  /// E2Coop with its default parameters, named "E2Coop", as OMPL's planners are made:
  /// std::make_shared<e2coop::omplx::E2CoopOmplPlanner>(si) (link e2coop::e2coop_planner).
  explicit E2CoopOmplPlanner(const ompl::base::SpaceInformationPtr& si);
  /// `local` is the type's planner, already configured (omplx::instantiateOmpl); it must declare
  /// E2CoopPlanner's parameters.
  E2CoopOmplPlanner(const ompl::base::SpaceInformationPtr& si, const std::string& name,
                    std::unique_ptr<LocalPlanner> local);

  /// The last single-robot plan (empty before one and after clear()).
  const std::optional<SingleResult>& lastSingle() const { return single_result_; }
  /// Whether the last single-robot plan used the checker's clearance (false: validity rays).
  bool usedClearance() const { return used_clearance_; }
  void clear() override;

 protected:
  ompl::base::PlannerStatus solveOrdinary(
      const ompl::base::PlannerTerminationCondition& ptc) override;
  std::string ordinaryRefusal(const ompl::base::StateSpace& space) const override;

 private:
  std::optional<SingleResult> single_result_;
  bool used_clearance_ = false;
};

}  // namespace e2coop::omplx

#include "e2coop_ompl_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "e2coop/planners/e2coop.hpp"

namespace e2coop::plugins {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/// The values of `table`'s parameters as `local` holds them.
template <class P>
P valuesOf(const ParamTable<P>& table, const LocalPlanner& local) {
  P values = table.defaults();
  for (const ParamSpec& spec : table.specs()) table.set(values, spec.name, local.getParam(spec.name));
  return values;
}

/// The 2-D position (and SE2 yaw) of states of the two supported spaces.
struct Planar {
  const ob::RealVectorStateSpace* rv = nullptr;
  const ob::SE2StateSpace* se2 = nullptr;

  Vec2 position(const ob::State* s) const {
    if (se2) {
      const auto* t = s->as<ob::SE2StateSpace::StateType>();
      return {t->getX(), t->getY()};
    }
    const auto* t = s->as<ob::RealVectorStateSpace::StateType>();
    return {t->values[0], t->values[1]};
  }
  double yaw(const ob::State* s) const {
    return se2 ? s->as<ob::SE2StateSpace::StateType>()->getYaw() : 0.0;
  }
  void set(ob::State* s, const Vec2& p, double yaw) const {
    if (se2) {
      auto* t = s->as<ob::SE2StateSpace::StateType>();
      t->setXY(p.x(), p.y());
      t->setYaw(yaw);
    } else {
      auto* t = s->as<ob::RealVectorStateSpace::StateType>();
      t->values[0] = p.x();
      t->values[1] = p.y();
    }
  }
};

}  // namespace

E2CoopOmplPlanner::E2CoopOmplPlanner(const ob::SpaceInformationPtr& si, const std::string& name,
                                     std::unique_ptr<LocalPlanner> local)
    : omplx::SwarmPlanner(si, std::move(local), name, "e2coop/E2Coop") {}

void E2CoopOmplPlanner::clear() {
  omplx::SwarmPlanner::clear();
  single_result_.reset();
}

std::string E2CoopOmplPlanner::ordinaryRefusal(const ob::StateSpace& space) const {
  const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(&space);
  if (dynamic_cast<const ob::SE2StateSpace*>(&space) || (rv && rv->getDimension() == 2)) return {};
  return getName() + ": the single-robot mode plans in a 2-D RealVectorStateSpace or an "
                     "SE2StateSpace (got '" + space.getName() + "')";
}

ob::PlannerStatus E2CoopOmplPlanner::solveOrdinary(const ob::PlannerTerminationCondition& ptc) {
  single_result_.reset();
  Planar planar;
  const ob::StateSpace* space = si_->getStateSpace().get();
  planar.se2 = dynamic_cast<const ob::SE2StateSpace*>(space);
  planar.rv = dynamic_cast<const ob::RealVectorStateSpace*>(space);
  if (const std::string why = ordinaryRefusal(*space); !why.empty()) {
    OMPL_ERROR("%s", why.c_str());
    return ob::PlannerStatus::ABORT;
  }
  const ob::RealVectorBounds& bounds =
      planar.se2 ? planar.se2->getBounds() : planar.rv->getBounds();
  const double extent = planar.se2
                            ? planar.se2->getSubspace(0)->getMaximumExtent()
                            : planar.rv->getMaximumExtent();

  pis_.restart();  // a second solve() plans from the start again
  const ob::State* start = pis_.nextStart();
  if (start == nullptr || !si_->isValid(start) || !si_->satisfiesBounds(start)) {
    OMPL_ERROR("%s: no valid start state", getName().c_str());
    return ob::PlannerStatus::INVALID_START;
  }
  ob::Goal* goal = pdef_->getGoal().get();
  auto* sampleable = dynamic_cast<ob::GoalSampleableRegion*>(goal);
  if (sampleable == nullptr || !sampleable->canSample()) {
    OMPL_ERROR("%s: the single-robot mode needs a GoalState or a goal region that can sample a "
               "state", getName().c_str());
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  const Vec2 start_position = planar.position(start);
  ob::State* target = si_->allocState();
  ob::State* sample = si_->allocState();
  {
    double best = std::numeric_limits<double>::infinity();
    const unsigned count = std::max(1u, std::min(sampleable->maxSampleCount(), 100u));
    for (unsigned i = 0; i < count; ++i) {
      sampleable->sampleGoal(sample);
      const double d = (planar.position(sample) - start_position).norm();
      if (d < best) {
        best = d;
        si_->copyState(target, sample);
      }
    }
  }
  si_->freeState(sample);
  auto* region = dynamic_cast<ob::GoalRegion*>(goal);

  // Clearance is meaningful when the checker says so, or when it is non-zero at a valid state.
  const ob::StateValidityCheckerPtr& checker = si_->getStateValidityChecker();
  const double yaw0 = planar.yaw(start);
  ob::State* work = si_->allocState();
  bool meaningful = checker && checker->getSpecs().clearanceComputationType !=
                                   ob::StateValidityCheckerSpecs::NONE;
  if (checker && !meaningful) {
    meaningful = checker->isValid(start) && checker->clearance(start) != 0.0;
    for (int i = 0; i < 5 && !meaningful; ++i)
      for (int j = 0; j < 5 && !meaningful; ++j) {
        const Vec2 q(bounds.low[0] + (i + 0.5) / 5.0 * (bounds.high[0] - bounds.low[0]),
                     bounds.low[1] + (j + 0.5) / 5.0 * (bounds.high[1] - bounds.low[1]));
        planar.set(work, q, yaw0);
        meaningful = checker->isValid(work) && checker->clearance(work) != 0.0;
      }
  }
  used_clearance_ = meaningful;
  if (!meaningful)
    OMPL_INFORM("%s: the validity checker reports no clearance; the field is built from isValid() "
                "by rays", getName().c_str());

  SingleProblem problem;
  if (meaningful)
    problem.clearance = [&](const Vec2& q) {
      planar.set(work, q, yaw0);
      return checker->clearance(work);
    };
  problem.valid = [&](const Vec2& q) {
    planar.set(work, q, yaw0);
    return si_->isValid(work);
  };
  // Progress: the distance to the target (no energy model for an OMPL robot: the energy stays 0).
  problem.on_step = [this, &problem](const Vec2& q) { setProgress(0.0, (problem.goal - q).norm()); };
  setProgress(0.0, (planar.position(target) - start_position).norm());
  ob::State* from = si_->allocState();
  problem.motion = [&](const Vec2& a, const Vec2& b) {
    planar.set(from, a, yaw0);
    planar.set(work, b, yaw0);
    return si_->checkMotion(from, work);
  };
  problem.start = start_position;
  problem.goal = planar.position(target);
  problem.start_heading =
      planar.se2 ? yaw0
                 : std::atan2(problem.goal.y() - problem.start.y(), problem.goal.x() - problem.start.x());
  problem.goal_tolerance = region ? std::max(region->getThreshold(), 0.0) : 0.0;
  problem.step = valuesOf(E2CoopPlanner::faceParameters(), localPlanner()).step_fraction * extent;
  problem.lower = Vec2(bounds.low[0], bounds.low[1]);
  problem.upper = Vec2(bounds.high[0], bounds.high[1]);

  E2CoopSingle core;
  core.configure(valuesOf(E2Coop::parameters(), localPlanner()),
                 valuesOf(E2CoopSingle::parameters(), localPlanner()));
  SingleResult result = core.plan(problem, seed(), [&] { return ptc.eval(); });
  si_->freeState(work);
  si_->freeState(from);
  if (result.status == SingleStatus::BadProblem) {
    OMPL_ERROR("%s: %s", getName().c_str(), result.message.c_str());
    si_->freeState(target);
    return ob::PlannerStatus::ABORT;
  }

  // The path, every motion checked.
  auto path = std::make_shared<og::PathGeometric>(si_, start);
  ob::State* s = si_->allocState();
  bool motion_failed = false;
  for (std::size_t k = 1; k < result.points.size(); ++k) {
    planar.set(s, result.points[k], result.headings[k]);
    if (!si_->checkMotion(path->getStates().back(), s)) {
      motion_failed = true;
      break;
    }
    path->append(s);
  }
  si_->freeState(s);
  auto satisfied = [&](const ob::State* st, double& distance) {
    distance = std::numeric_limits<double>::infinity();
    return goal->isSatisfied(st, &distance);
  };
  double distance = 0.0;
  bool exact = false;
  if (!motion_failed && result.status == SingleStatus::Reached) {
    exact = satisfied(path->getStates().back(), distance);
    if (!exact && si_->checkMotion(path->getStates().back(), target)) {
      path->append(target);
      exact = satisfied(target, distance);
    }
  }
  si_->freeState(target);
  const std::string status_text = toString(result.status);
  single_result_ = std::move(result);
  if (exact) {
    addSolution(path, true, 0.0);
    return ob::PlannerStatus::EXACT_SOLUTION;
  }

  // Approximate: cut at the state closest to the goal.
  const std::vector<ob::State*>& states = path->getStates();
  std::size_t closest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < states.size(); ++k) {
    double d;
    satisfied(states[k], d);
    if (!std::isfinite(d)) d = (planar.position(states[k]) - problem.goal).norm();
    if (d < best) {
      best = d;
      closest = k;
    }
  }
  auto cut = std::make_shared<og::PathGeometric>(si_);
  for (std::size_t k = 0; k <= closest; ++k) cut->append(states[k]);
  addSolution(cut, false, best);
  if (motion_failed)
    OMPL_WARN("%s: a motion of the plan failed checkMotion; approximate solution", getName().c_str());
  else
    OMPL_INFORM("%s: plan ended (%s); approximate solution", getName().c_str(), status_text.c_str());
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;  // stopped by the condition or not, as OMPL's
}

}  // namespace e2coop::plugins

#include "e2coop/ompl/e2coop_ompl_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "e2coop/planners/e2coop.hpp"

namespace e2coop::omplx {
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

/// The planes a 3-D problem is planned in, turned about the start-goal line (30 degrees apart).
constexpr int kPlanes = 6;

/// The positions a plan lives on: the plane of a 2-D space (RealVector(2), SE2), or in a 3-D space
/// (RealVector(3), SE3) a plane through the start containing the start-goal line, spanned by
/// e1 (toward the goal) and e2; a 2-D point (u, v) is the position origin + u e1 + v e2. States
/// keep the start's other components (SE3: its rotation; SE2: the yaw the plan gives).
struct Planar {
  const ob::RealVectorStateSpace* rv = nullptr;
  const ob::SE2StateSpace* se2 = nullptr;
  const ob::SE3StateSpace* se3 = nullptr;
  bool three = false;  ///< a 3-D space: plane coordinates
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), e1 = Eigen::Vector3d::UnitX(),
                  e2 = Eigen::Vector3d::UnitY();
  const ob::State* base = nullptr;  ///< whose other components states keep (SE3 rotation)

  Eigen::Vector3d position3(const ob::State* s) const {
    if (se3) {
      const auto* t = s->as<ob::SE3StateSpace::StateType>();
      return {t->getX(), t->getY(), t->getZ()};
    }
    const auto* t = s->as<ob::RealVectorStateSpace::StateType>();
    return {t->values[0], t->values[1], t->values[2]};
  }
  Vec2 position(const ob::State* s) const {
    if (three) {
      const Eigen::Vector3d d = position3(s) - origin;
      return {d.dot(e1), d.dot(e2)};
    }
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
    if (three) {
      const Eigen::Vector3d q = origin + p.x() * e1 + p.y() * e2;
      if (se3) {
        auto* t = s->as<ob::SE3StateSpace::StateType>();
        t->setXYZ(q.x(), q.y(), q.z());
        const auto& r = base->as<ob::SE3StateSpace::StateType>()->rotation();
        t->rotation().x = r.x;
        t->rotation().y = r.y;
        t->rotation().z = r.z;
        t->rotation().w = r.w;
      } else {
        auto* t = s->as<ob::RealVectorStateSpace::StateType>();
        for (int i = 0; i < 3; ++i) t->values[i] = q[i];
      }
      return;
    }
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
    : SwarmPlanner(si, std::move(local), name, "e2coop/E2Coop") {}

E2CoopOmplPlanner::E2CoopOmplPlanner(const ob::SpaceInformationPtr& si)
    : E2CoopOmplPlanner(si, "E2Coop", std::make_unique<E2CoopPlanner>()) {}

void E2CoopOmplPlanner::clear() {
  SwarmPlanner::clear();
  single_result_.reset();
}

std::string E2CoopOmplPlanner::ordinaryRefusal(const ob::StateSpace& space) const {
  const auto* rv = dynamic_cast<const ob::RealVectorStateSpace*>(&space);
  if (dynamic_cast<const ob::SE2StateSpace*>(&space) || dynamic_cast<const ob::SE3StateSpace*>(&space) ||
      (rv && (rv->getDimension() == 2 || rv->getDimension() == 3)))
    return {};
  return getName() + ": the single-robot mode plans in a RealVectorStateSpace of 2 or 3 "
                     "dimensions, an SE2StateSpace or an SE3StateSpace (got '" + space.getName() + "')";
}

ob::PlannerStatus E2CoopOmplPlanner::solveOrdinary(const ob::PlannerTerminationCondition& ptc) {
  single_result_.reset();
  const ob::StateSpace* space = si_->getStateSpace().get();
  if (const std::string why = ordinaryRefusal(*space); !why.empty()) {
    OMPL_ERROR("%s", why.c_str());
    return ob::PlannerStatus::ABORT;
  }
  Planar planar;
  planar.se2 = dynamic_cast<const ob::SE2StateSpace*>(space);
  planar.se3 = dynamic_cast<const ob::SE3StateSpace*>(space);
  planar.rv = dynamic_cast<const ob::RealVectorStateSpace*>(space);
  planar.three = planar.se3 || (planar.rv && planar.rv->getDimension() == 3);
  const ob::RealVectorBounds& bounds = planar.se2   ? planar.se2->getBounds()
                                       : planar.se3 ? planar.se3->getBounds()
                                                    : planar.rv->getBounds();
  const double extent = planar.se2   ? planar.se2->getSubspace(0)->getMaximumExtent()
                        : planar.se3 ? planar.se3->getSubspace(0)->getMaximumExtent()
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
  planar.base = start;
  // Distances between positions (in 3-D before any plane is chosen).
  auto apart = [&](const ob::State* a, const ob::State* b) {
    return planar.three ? (planar.position3(a) - planar.position3(b)).norm()
                        : (planar.position(a) - planar.position(b)).norm();
  };
  ob::State* target = si_->allocState();
  ob::State* sample = si_->allocState();
  {
    double best = std::numeric_limits<double>::infinity();
    const unsigned count = std::max(1u, std::min(sampleable->maxSampleCount(), 100u));
    for (unsigned i = 0; i < count; ++i) {
      sampleable->sampleGoal(sample);
      const double d = apart(sample, start);
      if (d < best) {
        best = d;
        si_->copyState(target, sample);
      }
    }
  }
  si_->freeState(sample);
  auto* region = dynamic_cast<ob::GoalRegion*>(goal);

  // The planes: the space's own in 2-D; in 3-D planes through the start and the start-goal line,
  // the horizontal one first (the one of least climb), then turned about the line by 30 degrees
  // at a time, so that an obstacle that blocks one plane is gone round in another.
  std::vector<Planar> planes;
  if (!planar.three) {
    planes.push_back(planar);
  } else {
    planar.origin = planar.position3(start);
    Eigen::Vector3d along = planar.position3(target) - planar.origin;
    along = along.norm() > 0.0 ? Eigen::Vector3d(along.normalized()) : Eigen::Vector3d::UnitX();
    Eigen::Vector3d side = along.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = along.cross(Eigen::Vector3d::UnitX());
    side.normalize();
    const Eigen::Vector3d up = along.cross(side);
    for (int k = 0; k < kPlanes; ++k) {
      const double angle = M_PI * k / kPlanes;
      Planar plane = planar;
      plane.e1 = along;
      plane.e2 = std::cos(angle) * side + std::sin(angle) * up;
      planes.push_back(plane);
    }
  }

  // Clearance is meaningful when the checker says so, or when it is non-zero at a valid state
  // (the start, and a 5 x 5 grid over the bounds in the first plane).
  const ob::StateValidityCheckerPtr& checker = si_->getStateValidityChecker();
  const double yaw0 = planar.yaw(start);
  ob::State* work = si_->allocState();
  ob::State* from = si_->allocState();
  // The plane's coordinates of the bounds: the space's own, or the box round the corners of the
  // 3-D bounds projected on the plane (its positions outside the 3-D bounds are invalid).
  auto planeBounds = [&](const Planar& plane, Vec2& lower, Vec2& upper) {
    if (!plane.three) {
      lower = Vec2(bounds.low[0], bounds.low[1]);
      upper = Vec2(bounds.high[0], bounds.high[1]);
      return;
    }
    lower = Vec2::Constant(std::numeric_limits<double>::infinity());
    upper = -lower;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner(c & 1 ? bounds.high[0] : bounds.low[0],
                                   c & 2 ? bounds.high[1] : bounds.low[1],
                                   c & 4 ? bounds.high[2] : bounds.low[2]);
      const Eigen::Vector3d d = corner - plane.origin;
      const Vec2 q(d.dot(plane.e1), d.dot(plane.e2));
      lower = lower.cwiseMin(q);
      upper = upper.cwiseMax(q);
    }
  };
  bool meaningful = checker && checker->getSpecs().clearanceComputationType !=
                                   ob::StateValidityCheckerSpecs::NONE;
  if (checker && !meaningful) {
    meaningful = checker->isValid(start) && checker->clearance(start) != 0.0;
    Vec2 lower, upper;
    planeBounds(planes.front(), lower, upper);
    for (int i = 0; i < 5 && !meaningful; ++i)
      for (int j = 0; j < 5 && !meaningful; ++j) {
        const Vec2 q(lower.x() + (i + 0.5) / 5.0 * (upper.x() - lower.x()),
                     lower.y() + (j + 0.5) / 5.0 * (upper.y() - lower.y()));
        planes.front().set(work, q, yaw0);
        meaningful = si_->satisfiesBounds(work) && checker->isValid(work) && checker->clearance(work) != 0.0;
      }
  }
  used_clearance_ = meaningful;
  if (!meaningful)
    OMPL_INFORM("%s: the validity checker reports no clearance; the field is built from isValid() "
                "by rays", getName().c_str());

  E2CoopSingle core;
  core.configure(valuesOf(E2Coop::parameters(), localPlanner()),
                 valuesOf(E2CoopSingle::parameters(), localPlanner()));
  const double step = valuesOf(E2CoopPlanner::faceParameters(), localPlanner()).step_fraction * extent;
  auto satisfied = [&](const ob::State* st, double& distance) {
    distance = std::numeric_limits<double>::infinity();
    return goal->isSatisfied(st, &distance);
  };

  // Each plane in turn until one gives an exact solution; else the approximate path closest to
  // the goal of all planes.
  std::shared_ptr<og::PathGeometric> best_path;
  double best_distance = std::numeric_limits<double>::infinity();
  std::optional<SingleResult> best_result;
  bool best_motion_failed = false, exact = false, bad = false;
  std::string bad_message;
  for (const Planar& plane : planes) {
    SingleProblem problem;
    if (meaningful)
      problem.clearance = [&](const Vec2& q) {
        plane.set(work, q, yaw0);
        return checker->clearance(work);
      };
    problem.valid = [&](const Vec2& q) {
      plane.set(work, q, yaw0);
      return (!plane.three || si_->satisfiesBounds(work)) && si_->isValid(work);
    };
    problem.motion = [&](const Vec2& a, const Vec2& b) {
      plane.set(from, a, yaw0);
      plane.set(work, b, yaw0);
      return (!plane.three || si_->satisfiesBounds(work)) && si_->checkMotion(from, work);
    };
    problem.start = plane.position(start);
    problem.goal = plane.position(target);
    // Progress: the distance to the target (no energy model for an OMPL robot: the energy stays 0).
    problem.on_step = [this, &problem](const Vec2& q) { setProgress(0.0, (problem.goal - q).norm()); };
    setProgress(0.0, (problem.goal - problem.start).norm());
    problem.start_heading = plane.se2 ? yaw0
                                      : std::atan2(problem.goal.y() - problem.start.y(),
                                                   problem.goal.x() - problem.start.x());
    problem.goal_tolerance = region ? std::max(region->getThreshold(), 0.0) : 0.0;
    problem.step = step;
    planeBounds(plane, problem.lower, problem.upper);

    SingleResult result = core.plan(problem, seed(), [&] { return ptc.eval(); });
    if (result.status == SingleStatus::BadProblem) {
      bad = true;
      bad_message = result.message;
      break;
    }
    // The path, every motion checked.
    auto path = std::make_shared<og::PathGeometric>(si_, start);
    ob::State* s = si_->allocState();
    bool motion_failed = false;
    for (std::size_t k = 1; k < result.points.size(); ++k) {
      plane.set(s, result.points[k], result.headings[k]);
      if (!si_->checkMotion(path->getStates().back(), s)) {
        motion_failed = true;
        break;
      }
      path->append(s);
    }
    si_->freeState(s);
    double distance = 0.0;
    if (!motion_failed && result.status == SingleStatus::Reached) {
      exact = satisfied(path->getStates().back(), distance);
      if (!exact && si_->checkMotion(path->getStates().back(), target)) {
        path->append(target);
        exact = satisfied(target, distance);
      }
    }
    if (exact) {
      best_path = path;
      best_result = std::move(result);
      break;
    }
    // Approximate: cut at the state closest to the goal.
    const std::vector<ob::State*>& states = path->getStates();
    std::size_t closest = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < states.size(); ++k) {
      double d;
      satisfied(states[k], d);
      if (!std::isfinite(d)) d = apart(states[k], target);
      if (d < nearest) {
        nearest = d;
        closest = k;
      }
    }
    if (nearest < best_distance || !best_path) {
      auto cut = std::make_shared<og::PathGeometric>(si_);
      for (std::size_t k = 0; k <= closest; ++k) cut->append(states[k]);
      best_path = cut;
      best_distance = nearest;
      best_motion_failed = motion_failed;
      best_result = std::move(result);
    }
    if (ptc) break;  // stopped: no other plane
  }
  si_->freeState(work);
  si_->freeState(from);
  si_->freeState(target);
  if (bad) {
    OMPL_ERROR("%s: %s", getName().c_str(), bad_message.c_str());
    return ob::PlannerStatus::ABORT;
  }
  const std::string status_text = best_result ? toString(best_result->status) : "no plan";
  single_result_ = std::move(best_result);
  if (exact) {
    addSolution(best_path, true, 0.0);
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  addSolution(best_path, false, best_distance);
  if (best_motion_failed)
    OMPL_WARN("%s: a motion of the plan failed checkMotion; approximate solution", getName().c_str());
  else
    OMPL_INFORM("%s: plan ended (%s); approximate solution", getName().c_str(), status_text.c_str());
  return ob::PlannerStatus::APPROXIMATE_SOLUTION;  // stopped by the condition or not, as OMPL's
}

}  // namespace e2coop::omplx

#include "e2coop/planners/energy_objective.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

namespace e2coop {
namespace ob = ompl::base;

namespace {

double wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a;
}

double planarDistance(const ob::State* a, const ob::State* b) {
  const auto* sa = a->as<ob::SE2StateSpace::StateType>();
  const auto* sb = b->as<ob::SE2StateSpace::StateType>();
  return std::hypot(sb->getX() - sa->getX(), sb->getY() - sa->getY());
}

}  // namespace

// ----- PlanarGoal ---------------------------------------------------------------------------------

PlanarGoal::PlanarGoal(const ob::SpaceInformationPtr& si, double cx, double cy, double tolerance,
                       double preferred_heading, double heading_spread, std::uint_fast32_t seed)
    : ob::GoalSampleableRegion(si),
      cx_(cx),
      cy_(cy),
      preferred_heading_(preferred_heading),
      heading_spread_(heading_spread),
      rng_(seed) {
  setThreshold(tolerance);
}

double PlanarGoal::distanceGoal(const ob::State* state) const {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return std::hypot(s->getX() - cx_, s->getY() - cy_);
}

void PlanarGoal::sampleGoal(ob::State* state) const {
  // Uniform in the disc of radius `threshold_` (square-root radius), heading within the spread.
  const double r = threshold_ * std::sqrt(rng_.uniform01());
  const double a = rng_.uniformReal(-M_PI, M_PI);
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(cx_ + r * std::cos(a), cy_ + r * std::sin(a));
  s->setYaw(wrap(preferred_heading_ + rng_.uniformReal(-heading_spread_, heading_spread_)));
  si_->enforceBounds(state);
}

// ----- EnergyObjective ----------------------------------------------------------------------------

EnergyObjective::EnergyObjective(const ob::SpaceInformationPtr& si, const VehicleParams& vehicle,
                                 double speed, double length_weight)
    : ob::OptimizationObjective(si), speed_(speed) {
  description_ = "Turning energy + length weight * length";
  const ob::StateSpacePtr& space = si->getStateSpace();
  dubins_ = dynamic_cast<const ob::DubinsStateSpace*>(space.get());
  if (dubins_ == nullptr && dynamic_cast<const ob::SE2StateSpace*>(space.get()) == nullptr) {
    throw std::invalid_argument("EnergyObjective: the state space must be SE2 or Dubins, not '" +
                                space->getName() + "'");
  }
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw std::invalid_argument("EnergyObjective: speed must be finite and > 0 (m/s)");
  }
  if (!std::isfinite(length_weight)) {
    throw std::invalid_argument("EnergyObjective: length_weight must be finite (J/m)");
  }
  const EnergyModel model(vehicle);
  weight_ = length_weight >= 0.0 ? length_weight : model.power(speed, 0.0) / speed;
  jump_per_rad_ = model.step(speed, 0.0, 0.0, 1.0).turning;
  if (dubins_ != nullptr) {
    // Dubins distances scale with the turning radius: d(a, b; rho) = rho * d(a / rho, b / rho; 1).
    // Turning round on the spot, (0, 0, 0) -> (0, 0, pi), is scale-free, so its length over the
    // same length for rho = 1 is rho.
    auto unit = std::make_shared<ob::DubinsStateSpace>(1.0);
    ob::ScopedState<ob::SE2StateSpace> a(space), b(space), ua(unit), ub(unit);
    a->setXY(0, 0);
    a->setYaw(0);
    b->setXY(0, 0);
    b->setYaw(M_PI);
    ua->setXY(0, 0);
    ua->setYaw(0);
    ub->setXY(0, 0);
    ub->setYaw(M_PI);
    rho_ = dubins_->distance(a.get(), b.get()) / unit->distance(ua.get(), ub.get());
    // A segment of length l on curvature 1/rho turns by l/rho: energy per radian is the energy of
    // an arc of length rho.
    arc_per_rad_ = model.step(speed, 1.0 / rho_, rho_, 0.0).turning;
  }
  setCostToGoHeuristic([this](const ob::State* s, const ob::Goal* goal) {
    double d = 0.0;
    if (const auto* pg = dynamic_cast<const PlanarGoal*>(goal)) {
      d = pg->distanceGoal(s) - pg->getThreshold();
    } else if (const auto* gs = dynamic_cast<const ob::GoalState*>(goal)) {
      d = planarDistance(s, gs->getState()) - gs->getThreshold();
    }
    return ob::Cost(weight_ * std::max(0.0, d));
  });
}

ob::Cost EnergyObjective::stateCost(const ob::State*) const { return identityCost(); }

EnergyObjective::Breakdown EnergyObjective::breakdown(const ob::State* s1,
                                                      const ob::State* s2) const {
  Breakdown b;
  if (dubins_ != nullptr) {
    const auto path = dubins_->dubins(s1, s2);
    double turned = 0.0;  // rad: curved segments' lengths are in units of rho
    for (int k = 0; k < 3; ++k) {
      if (path.type_[k] != ob::DubinsStateSpace::DUBINS_STRAIGHT) turned += path.length_[k];
    }
    b.length = rho_ * path.length();
    b.turning_energy = arc_per_rad_ * turned;
    return b;
  }
  const auto* a = s1->as<ob::SE2StateSpace::StateType>();
  const auto* c = s2->as<ob::SE2StateSpace::StateType>();
  const double dx = c->getX() - a->getX(), dy = c->getY() - a->getY();
  b.length = std::hypot(dx, dy);
  double turned;
  if (b.length > 1e-9) {
    const double chord = std::atan2(dy, dx);
    turned = std::fabs(wrap(chord - a->getYaw())) + std::fabs(wrap(c->getYaw() - chord));
  } else {
    turned = std::fabs(wrap(c->getYaw() - a->getYaw()));
  }
  b.turning_energy = jump_per_rad_ * turned;
  return b;
}

ob::Cost EnergyObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  const Breakdown b = breakdown(s1, s2);
  return ob::Cost(b.turning_energy + weight_ * b.length);
}

ob::Cost EnergyObjective::motionCostHeuristic(const ob::State* s1, const ob::State* s2) const {
  return ob::Cost(weight_ * planarDistance(s1, s2));
}

}  // namespace e2coop

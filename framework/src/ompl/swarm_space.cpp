#include "e2coop/ompl/swarm_space.hpp"

#include <ompl/base/StateValidityChecker.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace e2coop::omplx {
namespace ob = ompl::base;

namespace {

/// Bounds wide enough for any flight of the scenario: every point it names, grown by the farthest
/// a member can fly before max_time.
ob::RealVectorBounds boundsFor(const Scenario& s) {
  std::vector<Vec2> points = s.initialPositions();
  points.push_back(s.swarm.destination);
  for (const auto& o : s.obstacles) points.push_back(o.position);
  Vec2 lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double reach = s.swarm.speed * (1.0 + s.guidance.max_speed_ratio) * s.max_time;
  ob::RealVectorBounds b(2);
  b.setLow(0, lo.x() - reach);
  b.setLow(1, lo.y() - reach);
  b.setHigh(0, hi.x() + reach);
  b.setHigh(1, hi.y() + reach);
  return b;
}

/// A swarm state is valid when no two members' bodies overlap and none touches a building.
class SwarmValidity : public ob::StateValidityChecker {
 public:
  SwarmValidity(ob::SpaceInformation* si, const Scenario& s, std::shared_ptr<World> world)
      : ob::StateValidityChecker(si), radius_(s.swarm.uav_radius), world_(std::move(world)) {}

  bool isValid(const ob::State* state) const override { return clearance(state) > 0.0; }

  double clearance(const ob::State* state) const override {
    const auto n = si_->getStateSpace()->as<SwarmStateSpace>()->members();
    double c = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 p = SwarmStateSpace::member(state, i).position;
      if (world_->hasStaticObstacles()) c = std::min(c, world_->staticClearance(p, radius_));
      for (std::size_t j = i + 1; j < n; ++j)
        c = std::min(c, (p - SwarmStateSpace::member(state, j).position).norm() - 2 * radius_);
    }
    return c;
  }

 private:
  double radius_;
  std::shared_ptr<World> world_;
};

}  // namespace

SwarmStateSpace::SwarmStateSpace(const Scenario& scenario) {
  setName("Swarm" + std::to_string(scenario.initialPositions().size()) + "SE2");
  const auto bounds = boundsFor(scenario);
  for (std::size_t i = 0; i < scenario.initialPositions().size(); ++i) {
    auto se2 = std::make_shared<ob::SE2StateSpace>();
    se2->setBounds(bounds);
    addSubspace(se2, 1.0);
  }
  lock();
}

UavState SwarmStateSpace::member(const ob::State* state, std::size_t i) {
  const auto* se2 = state->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(
      static_cast<unsigned int>(i));
  UavState u;
  u.id = int(i);
  u.position = {se2->getX(), se2->getY()};
  u.heading = se2->getYaw();
  return u;
}

void SwarmStateSpace::setMember(ob::State* state, std::size_t i, const Vec2& position,
                                double heading) {
  auto* se2 = state->as<ob::CompoundState>()->as<ob::SE2StateSpace::StateType>(
      static_cast<unsigned int>(i));
  se2->setXY(position.x(), position.y());
  se2->setYaw(heading);
}

SwarmSpaceInformation::SwarmSpaceInformation(Scenario scenario)
    : ob::SpaceInformation(std::make_shared<SwarmStateSpace>(scenario)),
      scenario_(std::move(scenario)),
      world_(std::make_shared<World>(scenario_)) {
  setStateValidityChecker(std::make_shared<SwarmValidity>(this, scenario_, world_));
  setup();
}

void SwarmSpaceInformation::initialState(ob::State* state) const {
  const auto positions = scenario_.initialPositions();
  for (std::size_t i = 0; i < positions.size(); ++i)
    SwarmStateSpace::setMember(state, i, positions[i], scenario_.swarm.heading);
}

bool SwarmSpaceInformation::startValid(const ob::State* state) const {
  if (!isValid(state)) return false;
  const auto n = getStateSpace()->as<SwarmStateSpace>()->members();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = SwarmStateSpace::member(state, i).position;
    for (const auto& o : scenario_.obstacles)
      if ((p - o.position).norm() < o.radius + scenario_.swarm.uav_radius) return false;
  }
  return true;
}

SwarmGoal::SwarmGoal(const ob::SpaceInformationPtr& si) : ob::GoalRegion(si) {
  const auto* swarm = dynamic_cast<const SwarmSpaceInformation*>(si.get());
  setThreshold(swarm ? swarm->scenario().guidance.goal_tolerance : 0.0);
}

double SwarmGoal::distanceGoal(const ob::State* state) const {
  const auto* swarm = dynamic_cast<const SwarmSpaceInformation*>(si_.get());
  if (!swarm) return std::numeric_limits<double>::infinity();
  const auto n = si_->getStateSpace()->as<SwarmStateSpace>()->members();
  Vec2 centre = Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) centre += SwarmStateSpace::member(state, i).position;
  centre /= double(n);
  return (centre - swarm->scenario().swarm.destination).norm();
}

std::shared_ptr<ompl::geometric::SimpleSetup> makeSwarmSetup(const Scenario& scenario) {
  auto si = std::make_shared<SwarmSpaceInformation>(scenario);
  auto setup = std::make_shared<ompl::geometric::SimpleSetup>(si);
  ob::ScopedState<> start(si);
  si->initialState(start.get());
  setup->setStartState(start);
  setup->setGoal(std::make_shared<SwarmGoal>(si));
  return setup;
}

}  // namespace e2coop::omplx

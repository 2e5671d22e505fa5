// A minimal planner module: "example/Evade" turns each avoiding member away from the nearest
// obstacle the swarm avoids, at a bounded turn rate, and otherwise keeps the shared guidance.
// It shows the three pieces of a module: a core with its parameters declared once, the
// registration, and the entry point.
#include <cmath>

#include "e2coop/arc.hpp"
#include "e2coop/local_planner.hpp"
#include "e2coop/plugin.hpp"

namespace example {

using namespace e2coop;

struct EvadeParams {
  double turn_rate_deg;
};

class Evade {
 public:
  using Params = EvadeParams;
  static const ParamTable<Params>& parameters() {
    static const ParamTable<Params> table = ParamTable<Params>().add(
        "turn_rate_deg", &Params::turn_rate_deg, 30.0, 0.0, 180.0,
        "deg/s: how fast a member turns away from the obstacle");
    return table;
  }
  void configure(const Params& p) { params_ = p; }
  void reset(const PlanningContext& context, std::uint64_t) { dt_ = context.time_step; }
  void plan(const SwarmView& view, std::vector<Arc>& arcs) {
    for (std::size_t i = 0; i < view.members.size(); ++i) {
      if (view.modes[i] != Mode::Avoiding || view.threats.empty()) continue;
      const UavState& m = view.members[i];
      const ObstacleState* nearest = nullptr;
      for (int j : view.threats) {
        const ObstacleState& o = view.obstacles[std::size_t(j)];
        if (!nearest || (o.position - m.position).norm() < (nearest->position - m.position).norm())
          nearest = &o;
      }
      const Vec2 rel = nearest->position - m.position;
      const double bearing = wrapAngle(std::atan2(rel.y(), rel.x()) - m.heading);
      const double turn = (bearing >= 0 ? -1.0 : 1.0) * params_.turn_rate_deg * M_PI / 180.0 * dt_;
      const double length = m.speed * dt_;
      arcs[i] = {m.position, m.heading, length > 0 ? turn / length : 0.0, length};
    }
  }

 private:
  Params params_{};
  double dt_ = 0.2;
};

void registerPlanners(PlannerRegistry& registry) {
  registry.add<CorePlanner<Evade>>("example/Evade", "turn away from the nearest obstacle",
                                   "example_planners");
}

}  // namespace example

E2COOP_PLUGIN("example_planners", example::registerPlanners)

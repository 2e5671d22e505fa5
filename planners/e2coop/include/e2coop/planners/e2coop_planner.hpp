#pragma once
// E2Coop as a LocalPlanner: the one declaration of every parameter the planner type "e2coop/E2Coop"
// accepts, whichever face flies it.
//
//  - E2Coop's own (E2Coop::parameters(), e2coop.hpp): the swarm closed loop and, scaled, the
//    single-robot mode.
//  - The single-robot mode's (E2CoopSingle::parameters(), e2coop_single.hpp: avoid_steps, rays, ...)
//    and its OMPL face's (faceParameters(): step_fraction). They configure the single-robot mode
//    that E2Coop's OMPL face (plugins/e2coop_planners/include/e2coop/ompl/e2coop_ompl_planner.hpp) runs on ordinary OMPL
//    problems. A swarm flight (`run`, `campaign`, or `bench` through the OMPL face on a swarm
//    scenario) has no single-robot problem: they are accepted, kept and reported there, and change
//    nothing of the flight. So a configuration file may set any of them for any command.
//
// The field it plans in is fieldAt() (E2Coop::fieldFor), what `e2coop run --field-at` writes.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "e2coop/local_planner.hpp"
#include "e2coop/params.hpp"
#include "e2coop/planners/e2coop.hpp"
#include "e2coop/planners/e2coop_single.hpp"

namespace e2coop {

/// Parameters of the OMPL face of the single-robot mode.
struct E2CoopOmplParams {
  double step_fraction;  ///< L as a fraction of the state space's maximum extent
};

class E2CoopPlanner final : public LocalPlanner {
 public:
  static const ParamTable<E2CoopOmplParams>& faceParameters();

  E2CoopPlanner();

  const std::vector<ParamSpec>& paramSpecs() const override;
  void setParam(const std::string& name, double value) override;
  double getParam(const std::string& name) const override;
  void reset(const PlanningContext& context, std::uint64_t seed) override;
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override { core_.plan(view, arcs); }
  void claim(const SwarmView& view, std::vector<bool>& claimed) override {
    core_.claim(view, claimed);
  }
  std::optional<EnvironmentField> fieldAt(const SwarmView& view) const override {
    return core_.fieldFor(view);
  }

  const E2CoopParams& params() const { return params_; }
  const E2CoopSingleParams& singleParams() const { return single_; }
  const E2CoopOmplParams& faceParams() const { return face_; }
  E2Coop& core() { return core_; }
  const E2Coop& core() const { return core_; }

 private:
  E2CoopParams params_;
  E2CoopSingleParams single_;
  E2CoopOmplParams face_;
  E2Coop core_;
};

}  // namespace e2coop

#pragma once
// The interface every local planner implements (E2Coop, the baselines, OMPL's planners replanning),
// and the adapter that turns a pure algorithm core into one. Part of the core library (e2coop::core):
// plain types only.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "e2coop/field.hpp"
#include "e2coop/params.hpp"
#include "e2coop/swarm_view.hpp"

namespace e2coop {

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;

  /// Every parameter the planner declares (name, default, range, meaning).
  virtual const std::vector<ParamSpec>& paramSpecs() const = 0;
  /// Throws std::invalid_argument (unknown name) or std::out_of_range (bad value).
  virtual void setParam(const std::string& name, double value) = 0;
  virtual double getParam(const std::string& name) const = 0;

  /// Starts a flight: the planner forgets everything of the previous one and reseeds.
  virtual void reset(const PlanningContext& context, std::uint64_t seed) = 0;
  /// Plans the next arc of every member whose mode is Avoiding, writing arcs[i] (arcs has one entry
  /// per member, pre-filled with the nominal arcs). Arcs start at the member's position and have
  /// length speed * time_step. Throws PlannerFailure when it cannot plan.
  virtual void plan(const SwarmView& view, std::vector<Arc>& arcs) = 0;
  /// Before plan(), at every step with a member in Nominal mode and a perceived obstacle: the
  /// planner may take over members the guidance would fly where it judges them unsafe, by setting
  /// claimed[i] (one entry per member, all false on entry; entries of members that are not Nominal
  /// are ignored). A claimed member is Avoiding for the step: plan() plans it, and it is checked,
  /// timed and recorded as an avoiding member. The default claims none.
  virtual void claim(const SwarmView& view, std::vector<bool>& claimed) {
    (void)view;
    (void)claimed;
  }
  /// How many members one plan() call planned (the timing metric divides by this).
  virtual int plannedMembers(const SwarmView& view) const {
    return int(std::count(view.modes.begin(), view.modes.end(), Mode::Avoiding));
  }
  /// The environment field the planner would plan in for `view` (after reset()), built by the same
  /// code and parameters as its plan(); for figures (`e2coop run --field-at`). Planners that plan in
  /// no such field return nullopt (the default).
  virtual std::optional<EnvironmentField> fieldAt(const SwarmView& view) const {
    (void)view;
    return std::nullopt;
  }
};

/// Wraps a core with `using Params`, `static const ParamTable<Params>& parameters()`,
/// `void configure(const Params&)`, `void reset(const PlanningContext&, std::uint64_t)` and
/// `void plan(const SwarmView&, std::vector<Arc>&)`.
template <class Core>
class CorePlanner final : public LocalPlanner {
 public:
  using Params = typename Core::Params;
  CorePlanner() : params_(Core::parameters().defaults()) {}

  const std::vector<ParamSpec>& paramSpecs() const override { return Core::parameters().specs(); }
  void setParam(const std::string& name, double value) override {
    Core::parameters().set(params_, name, value);
  }
  double getParam(const std::string& name) const override {
    return Core::parameters().get(params_, name);
  }
  void reset(const PlanningContext& context, std::uint64_t seed) override {
    core_.configure(params_);
    core_.reset(context, seed);
  }
  void plan(const SwarmView& view, std::vector<Arc>& arcs) override { core_.plan(view, arcs); }

  Core& core() { return core_; }

 private:
  Params params_;
  Core core_;
};

}  // namespace e2coop

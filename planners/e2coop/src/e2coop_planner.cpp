#include "e2coop/planners/e2coop_planner.hpp"

#include <stdexcept>

namespace e2coop {

const ParamTable<E2CoopOmplParams>& E2CoopPlanner::faceParameters() {
  using P = E2CoopOmplParams;
  static const ParamTable<P> table = ParamTable<P>().add(
      "step_fraction", &P::step_fraction, 0.015, 1e-5, 1.0,
      "single-robot mode: step length L as a fraction of the extent of the space's positions");
  return table;
}

E2CoopPlanner::E2CoopPlanner()
    : params_(E2Coop::parameters().defaults()),
      single_(E2CoopSingle::parameters().defaults()),
      face_(faceParameters().defaults()) {}

const std::vector<ParamSpec>& E2CoopPlanner::paramSpecs() const {
  static const std::vector<ParamSpec> specs = [] {
    std::vector<ParamSpec> all = E2Coop::parameters().specs();
    for (const auto* table : {&E2CoopSingle::parameters().specs(), &faceParameters().specs()})
      for (const ParamSpec& spec : *table) {
        for (const ParamSpec& seen : all)
          if (seen.name == spec.name)
            throw std::logic_error("E2CoopPlanner: parameter '" + spec.name + "' declared twice");
        all.push_back(spec);
      }
    return all;
  }();
  return specs;
}

void E2CoopPlanner::setParam(const std::string& name, double value) {
  if (E2CoopSingle::parameters().has(name)) return E2CoopSingle::parameters().set(single_, name, value);
  if (faceParameters().has(name)) return faceParameters().set(face_, name, value);
  E2Coop::parameters().set(params_, name, value);  // throws for an unknown name
}

double E2CoopPlanner::getParam(const std::string& name) const {
  if (E2CoopSingle::parameters().has(name)) return E2CoopSingle::parameters().get(single_, name);
  if (faceParameters().has(name)) return faceParameters().get(face_, name);
  return E2Coop::parameters().get(params_, name);
}

void E2CoopPlanner::reset(const PlanningContext& context, std::uint64_t seed) {
  core_.configure(params_);
  core_.reset(context, seed);
}

}  // namespace e2coop

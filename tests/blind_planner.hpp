#pragma once
// A planner for closed-loop tests that leaves every arc as the shared guidance planned it (the
// members it is asked to plan hold their guidance arcs, or the simulator's hold-course arcs).

#include <cstdint>
#include <string>
#include <vector>

#include "e2coop/local_planner.hpp"

namespace e2coop::testing {

class Blind : public LocalPlanner {
 public:
  const std::vector<ParamSpec>& paramSpecs() const override { return specs_; }
  void setParam(const std::string&, double) override {}
  double getParam(const std::string&) const override { return 0; }
  void reset(const PlanningContext&, std::uint64_t) override {}
  void plan(const SwarmView&, std::vector<Arc>&) override {}

 private:
  std::vector<ParamSpec> specs_;
};

}  // namespace e2coop::testing

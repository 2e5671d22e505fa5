#include "e2coop/registry.hpp"

#include <stdexcept>

namespace e2coop {

void PlannerRegistry::add(PlannerType type) {
  if (types_.count(type.name) != 0) {
    throw std::invalid_argument("planner type '" + type.name + "' is already registered by module '" +
                                types_.at(type.name).module + "'");
  }
  const std::string name = type.name;
  types_.emplace(name, std::move(type));
}

const PlannerType& PlannerRegistry::get(const std::string& name) const {
  const auto it = types_.find(name);
  if (it != types_.end()) return it->second;
  const std::string hint = nearestName(name, names());
  std::string known;
  for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown planner type '" + name + "'" +
                              (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                              "; registered: " + (known.empty() ? "none" : known));
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, type] : types_) out.push_back(name);
  return out;
}

std::vector<ParamSpec> plannerParameters(const PlannerType& type) {
  return type.create()->paramSpecs();
}

PlannerRegistry& PlannerRegistry::global() {
  static PlannerRegistry registry;
  return registry;
}

}  // namespace e2coop

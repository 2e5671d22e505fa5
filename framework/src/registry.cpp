#include "e2coop/registry.hpp"

#include <mutex>
#include <stdexcept>

namespace e2coop {

/// A declared type: opened once, by whichever of get() and create() comes first (any thread).
struct PlannerRegistry::Pending {
  std::function<const PlannerType&()> open;
  std::mutex mutex;
  const PlannerType* type = nullptr;
  const PlannerType& get() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!type) type = &open();
    return *type;
  }
  bool opened() {
    std::lock_guard<std::mutex> lock(mutex);
    return type != nullptr;
  }
};

void PlannerRegistry::declare(PlannerType declared, std::function<const PlannerType&()> open) {
  auto pending = std::make_shared<Pending>();
  pending->open = std::move(open);
  declared.create = [pending] { return pending->get().create(); };
  const std::string name = declared.name;
  add(std::move(declared));
  pending_.emplace(name, std::move(pending));
}

bool PlannerRegistry::isPending(const std::string& name) const {
  const auto it = pending_.find(name);
  return it != pending_.end() && !it->second->opened();
}

void PlannerRegistry::add(PlannerType type) {
  if (types_.count(type.name) != 0) {
    throw std::invalid_argument("planner type '" + type.name + "' is already registered by module '" +
                                types_.at(type.name).module + "'");
  }
  const std::string name = type.name;
  types_.emplace(name, std::move(type));
}

const PlannerType& PlannerRegistry::get(const std::string& name) const {
  const auto p = pending_.find(name);
  if (p != pending_.end()) return p->second->get();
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

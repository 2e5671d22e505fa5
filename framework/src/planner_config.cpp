#include "e2coop/planner_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "e2coop/errors.hpp"

namespace e2coop {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string withHint(const std::string& what, const std::string& name,
                     const std::vector<std::string>& valid) {
  const std::string hint = nearestName(name, valid);
  return what + (hint.empty() ? "" : " (did you mean '" + hint + "'?)");
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

double numberAt(const YAML::Node& node, const std::string& file, const std::string& key) {
  if (!node.IsScalar()) throw InputError(file, key, "expected a number");
  const std::string text = node.Scalar();
  if (text == "true") return 1.0;
  if (text == "false") return 0.0;
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    throw InputError(file, key, "expected a finite number, got '" + quoteInput(text) + "'");
  }
}


/// A map key as text. yaml-cpp's conversion to std::string throws its own BadConversion for a list
/// or map used as a key ("[a]: 1", "? {a: 1}"), which must be an InputError like any bad input.
std::string keyText(const YAML::Node& key, const std::string& file, const std::string& where) {
  if (key.IsNull()) return "null";  // "~: ..." read as "null" before; kept
  if (!key.IsScalar()) {
    throw InputError(file, where, "expected text keys, got a list or map as a key");
  }
  return key.Scalar();
}

}  // namespace

const PlannerConfigEntry& PlannerConfig::find(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& p : planners) {
    if (p.name == name) return p;
    names.push_back(p.name);
  }
  throw InputError(file, "planner_configs",
                   withHint("unknown planner '" + quoteInput(name) + "'", name, names) +
                       "; configured: " + joined(names));
}

PlannerConfig parsePlannerConfig(const std::string& yaml, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "(yaml)",
                     "valid YAML (line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg + ")");
  }
  if (!root.IsMap()) throw InputError(file, "(root)", "expected a mapping with planner_configs");
  PlannerConfig config;
  config.file = file;
  static const std::vector<std::string> top_keys = {"plugins", "planner_configs"};
  for (const auto& kv : root) {
    const std::string key = keyText(kv.first, file, "(root)");
    if (key != "plugins" && key != "planner_configs")
      throw InputError(file, key, withHint("unknown key", key, top_keys));
  }
  if (const YAML::Node plugins = root["plugins"]) {
    if (!plugins.IsSequence()) throw InputError(file, "plugins", "expected a list of module names");
    for (std::size_t i = 0; i < plugins.size(); ++i) {
      const std::string key = "plugins[" + std::to_string(i) + "]";
      if (!plugins[i].IsScalar() || plugins[i].Scalar().empty())
        throw InputError(file, key, "expected a module name");
      config.plugins.push_back(plugins[i].Scalar());
    }
  }
  const YAML::Node configs = root["planner_configs"];
  if (!configs || !configs.IsMap())
    throw InputError(file, "planner_configs", "expected a mapping of configuration names");
  for (const auto& kv : configs) {
    PlannerConfigEntry entry;
    entry.name = keyText(kv.first, file, "planner_configs");
    const std::string base = "planner_configs." + entry.name;
    if (!kv.second.IsMap()) throw InputError(file, base, "expected a mapping with 'type'");
    for (const auto& p : kv.second) {
      const std::string key = keyText(p.first, file, base);
      if (key == "type") {
        if (!p.second.IsScalar() || p.second.Scalar().empty())
          throw InputError(file, base + ".type", "expected a planner type such as e2coop/E2Coop");
        entry.type = canonicalPlannerType(p.second.Scalar());
      } else {
        entry.params.emplace_back(key, numberAt(p.second, file, base + "." + key));
      }
    }
    if (entry.type.empty()) throw InputError(file, base + ".type", "missing planner type");
    config.planners.push_back(std::move(entry));
  }
  return config;
}

PlannerConfig loadPlannerConfig(const std::string& path) {
  return parsePlannerConfig(readInputFile(path), path);
}

const PlannerType& PlannerConfig::typeOf(const std::string& name,
                                         const PlannerRegistry& registry) const {
  const PlannerConfigEntry& entry = find(name);
  try {
    return registry.get(entry.type);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, "planner_configs." + name + ".type", e.what());
  }
}

std::unique_ptr<LocalPlanner> instantiate(
    const PlannerConfig& config, const std::string& name, const PlannerRegistry& registry,
    const std::vector<std::pair<std::string, double>>& overrides, bool for_swarm) {
  const PlannerConfigEntry& entry = config.find(name);
  const PlannerType& type = config.typeOf(name, registry);
  if (for_swarm && !type.swarm)
    throw InputError(config.file, "planner_configs." + name + ".type",
                     "a planner that flies swarm scenarios; " + type.name +
                         " plans ordinary OMPL problems only");
  auto planner = type.create();
  const std::vector<ParamSpec>& specs = planner->paramSpecs();
  auto apply = [&](const std::string& file, const std::string& key, const std::string& param,
                   double value) {
    const auto spec = std::find_if(specs.begin(), specs.end(),
                                   [&](const ParamSpec& s) { return s.name == param; });
    if (spec == specs.end()) {
      std::vector<std::string> names;
      for (const ParamSpec& s : specs) names.push_back(s.name);
      throw InputError(file, key, withHint("unknown parameter", param, names));
    }
    try {
      checkParamValue(*spec, value);
      planner->setParam(param, value);
    } catch (const std::exception&) {
      throw InputError(file, key,
                       "value " + number(value) + " rejected (range [" +
                           spec->format(spec->min) + ", " + spec->format(spec->max) + "]" +
                           (spec->integer ? ", an integer" : "") + ")");
    }
  };
  for (const auto& [key, value] : entry.params)
    apply(config.file, "planner_configs." + name + "." + key, key, value);
  for (const auto& [key, value] : overrides) apply("--set", "planner." + key, key, value);
  return planner;
}

std::string canonicalPlannerType(const std::string& type) {
  for (const char* prefix : {"ompl::geometric::", "geometric::"}) {
    const std::string p(prefix);
    if (type.size() > p.size() && type.compare(0, p.size(), p) == 0) return "ompl/" + type.substr(p.size());
  }
  return type;
}

SetArguments splitSetArguments(const std::string& command,
                               const std::vector<std::string>& assignments) {
  SetArguments out;
  for (const std::string& kv : assignments) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(command, "--set", "expected KEY=VALUE, got '" + quoteInput(kv) + "'");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    if (key.rfind("planner.", 0) != 0) {
      out.scenario.push_back(kv);
      continue;
    }
    double d = 0.0;
    std::size_t used = 0;
    if (value == "true" || value == "false") {  // flags, as in a configuration file
      out.planner.emplace_back(key.substr(8), value == "true" ? 1.0 : 0.0);
      continue;
    }
    try {
      d = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.empty() || used != value.size() || !std::isfinite(d) ||
        std::isspace(static_cast<unsigned char>(value[0])))
      throw InputError("--set", quoteInput(key), "a finite number, got '" + quoteInput(value) + "'");
    out.planner.emplace_back(key.substr(8), d);
  }
  return out;
}

}  // namespace e2coop

#include "yaml_paths.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/params.hpp"

namespace e2coop::detail {

namespace {

const char* const kPathForm = "expected a key path like swarm.count or obstacles[0].speed";

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

std::string joinPath(const std::vector<PathStep>& path) {
  std::string joined;
  for (const PathStep& step : path) {
    joined = step.isIndex() ? childPath(joined, step.index) : childPath(joined, step.key);
  }
  return joined;
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

}  // namespace

std::vector<PathStep> parsePath(const std::string& path, const std::string& file) {
  std::vector<PathStep> steps;
  std::size_t pos = 0;
  // After a key or an index, the next step is introduced by '.' (a key) or '[' (an index).
  bool expectKey = true;
  while (pos < path.size()) {
    if (path[pos] == '[') {
      const std::size_t close = path.find(']', pos);
      const std::string digits =
          close == std::string::npos ? "" : path.substr(pos + 1, close - pos - 1);
      if (steps.empty() || digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(),
                       [](unsigned char c) { return std::isdigit(c) != 0; })) {
        throw InputError(file, path, kPathForm);
      }
      PathStep step;
      step.index = std::stoul(digits);
      steps.push_back(step);
      pos = close + 1;
      expectKey = false;
      continue;
    }
    if (!expectKey) {
      if (path[pos] != '.') throw InputError(file, path, kPathForm);
      ++pos;
    }
    const std::size_t end = path.find_first_of(".[]", pos);
    const std::string key =
        path.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (key.empty()) throw InputError(file, path, kPathForm);
    PathStep step;
    step.key = key;
    steps.push_back(step);
    pos = end == std::string::npos ? path.size() : end;
    expectKey = false;
  }
  if (steps.empty() || path.back() == '.') throw InputError(file, path, kPathForm);
  return steps;
}

std::string childPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string childPath(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

bool isUnder(const std::string& path, const std::string& prefix) {
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

Assignment parseAssignment(const std::string& assignment, const std::string& file) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw InputError(file, trim(assignment), "expected KEY=VALUE (e.g. swarm.count=8)");
  }
  Assignment a;
  a.path = parsePath(trim(assignment.substr(0, eq)), file);
  a.key = joinPath(a.path);
  const std::string text = assignment.substr(eq + 1);
  try {
    a.value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        file, a.key,
        "expected a YAML value such as 3 or [1, 2], got '" + quoteInput(text) + "' (" + e.msg + ")");
  }
  return a;
}

void applyOverride(YAML::Node& root, const Assignment& a, const std::string& file,
                   const Schema* schema) {
  YAML::Node cur;
  cur.reset(root);    // Node assignment would copy into root; reset rebinds the handle
  std::string path;   // the path walked so far, for messages
  std::string level;  // the same with list indices as "[]", to look the schema up
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    const PathStep& step = a.path[i];
    const bool last = i + 1 == a.path.size();
    YAML::Node next;
    if (step.isIndex()) {
      const std::size_t size = cur.IsSequence() ? cur.size() : 0;
      if (step.index >= size) {
        throw InputError(file, a.key,
                         cur.IsSequence() || !cur.IsDefined() || cur.IsNull()
                             ? "no such entry (" + path + " has " + std::to_string(size) + ")"
                             : "no such entry (" + path + " is not a list)");
      }
      if (last) {
        cur[step.index] = a.value;
        return;
      }
      next.reset(cur[step.index]);
      path = childPath(path, step.index);
      level += "[]";
    } else {
      if (schema != nullptr) {
        const auto keys = schema->find(level);
        if (keys == schema->end()) {
          throw InputError(file, a.key, "unknown key (" + path + " is a value, not a map)");
        }
        if (!contains(keys->second, step.key)) {
          throw InputError(file, a.key, unknownKeyMessage(step.key, keys->second));
        }
      }
      if (cur.IsDefined() && !cur.IsMap() && !cur.IsNull()) {
        throw InputError(file, a.key,
                         "cannot set a key in " + (path.empty() ? "the document" : path) +
                             ", which is " + describe(cur) + ", not a map");
      }
      if (last) {
        cur[step.key] = a.value;
        return;
      }
      // Missing intermediate maps are created, but only when the next step is a key: a missing
      // list has no entries to index.
      const YAML::Node& constCur = cur;
      if (!constCur[step.key].IsDefined() && !a.path[i + 1].isIndex()) {
        cur[step.key] = YAML::Node(YAML::NodeType::Map);
      }
      next.reset(cur[step.key]);
      path = childPath(path, step.key);
      level = childPath(level, step.key);
    }
    cur.reset(next);
  }
}

void applyOverride(YAML::Node& root, const std::string& assignment, const std::string& file,
                   const Schema* schema) {
  applyOverride(root, parseAssignment(assignment, file), file, schema);
}

std::string nearestKey(const std::string& key, const std::vector<std::string>& valid) {
  return nearestName(key, valid);  // params.cpp (the core library)
}

std::string unknownKeyMessage(const std::string& key, const std::vector<std::string>& valid) {
  const std::string nearest = nearestKey(key, valid);
  if (!nearest.empty()) return "unknown key (did you mean '" + nearest + "'?)";
  return "unknown key (valid keys: " + joinList(valid) + ")";
}

void checkKeys(const YAML::Node& map, const std::vector<std::string>& valid,
               const std::string& file, const std::string& path) {
  if (!map.IsDefined() || map.IsNull()) return;
  if (!map.IsMap()) throw InputError(file, path, "expected a map of keys, got " + describe(map));
  std::set<std::string> seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) {
      throw InputError(file, path,
                       "expected text keys, got " + describe(entry.first) + " as a key");
    }
    const std::string key = entry.first.Scalar();
    const std::string where = childPath(path, key);
    if (!contains(valid, key)) throw InputError(file, where, unknownKeyMessage(key, valid));
    // yaml-cpp keeps both entries of a repeated key and lookups see only the first: refuse it.
    if (!seen.insert(key).second) throw InputError(file, where, "duplicate key");
  }
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";  // also an invalid node, whose Type() would throw
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + quoteInput(node.Scalar()) + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string joinList(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

}  // namespace e2coop::detail

#pragma once
// Generic helpers for the user-edited YAML documents (the scenario file, the planner
// configuration): key paths written the way `--set` and the error messages write them
// ("obstacles[0].speed"), overrides applied by such a path, and key checking with a "did you mean"
// suggestion. Nothing here knows a particular document; callers pass their tables of valid keys.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace e2coop::detail {

/// One step of a key path: a map key, or (when key is empty) a list index.
struct PathStep {
  std::string key;
  std::size_t index = 0;
  bool isIndex() const { return key.empty(); }
};

/// "obstacles[0].speed" -> {obstacles}, {[0]}, {speed}. Throws InputError(file, path, ...) when the
/// path is not of that form.
std::vector<PathStep> parsePath(const std::string& path, const std::string& file);

/// The path of a map child / a list element, in the same syntax ("" is the document's top level).
std::string childPath(const std::string& path, const std::string& key);
std::string childPath(const std::string& path, std::size_t index);

/// True when `path` is `prefix` or lies below it ("obstacles[0].speed" is under "obstacles[0]" and
/// under "obstacles", not under "obstacle").
bool isUnder(const std::string& path, const std::string& prefix);

/// The valid keys of each map level of a document, by the level's path with every list index
/// written "[]": "" is the top level, "swarm", "obstacles[]". A level not listed is a value.
using Schema = std::map<std::string, std::vector<std::string>>;

/// One parsed "KEY=VALUE": `key` is the path re-joined in canonical form (so it compares equal to
/// the key paths of error messages), `value` the YAML node VALUE parses to (a scalar, or a flow
/// sequence or map such as "[1, 2]").
struct Assignment {
  std::string key;
  std::vector<PathStep> path;
  YAML::Node value;
};

/// Splits and parses "KEY=VALUE". Throws InputError(file, ...) for a missing '=', a malformed path
/// or a VALUE that is not YAML.
Assignment parseAssignment(const std::string& assignment, const std::string& file);

/// Sets the value at `a.path` in `root`, creating missing maps on the way (every key of a document
/// is optional, so overriding an absent section must work) but never list entries: an index past
/// the end of a list is an error. With a schema, a key the schema does not list is an error too,
/// reported against `file` (the caller passes "--set") rather than later against the document.
void applyOverride(YAML::Node& root, const Assignment& a, const std::string& file,
                   const Schema* schema = nullptr);

/// Same from the text "KEY=VALUE".
void applyOverride(YAML::Node& root, const std::string& assignment, const std::string& file,
                   const Schema* schema = nullptr);

/// The entry of `valid` closest to `key` (case-insensitive edit distance, a transposition counting
/// one edit), or "" when none is close enough to be a plausible misspelling.
std::string nearestKey(const std::string& key, const std::vector<std::string>& valid);

/// "unknown key (did you mean 'count'?)", or with the valid keys listed when none is close.
std::string unknownKeyMessage(const std::string& key, const std::vector<std::string>& valid);

/// Requires `map` to be a map (or null, an empty section) whose keys are all in `valid`, each once.
/// `path` is the map's own path, used to name the offending key.
void checkKeys(const YAML::Node& map, const std::vector<std::string>& valid,
               const std::string& file, const std::string& path);

/// A node as an error message quotes it: "'abc'" for a scalar, "a list", "a map", "nothing".
std::string describe(const YAML::Node& node);

/// A number as messages and docs write it ("0.3", "20", "1e+07": ostream's default format).
std::string formatNumber(double value);

/// "a, b, c" (with `separator` ", ").
std::string joinList(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace e2coop::detail

#include "e2coop/bench.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/params.hpp"

namespace e2coop {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kKeys = {"name",   "scenario", "config", "planners", "runs",
                                        "seed",   "time_limit", "set",  "sweep"};

std::string scalar(const YAML::Node& n, const std::string& file, const std::string& key,
                   const std::string& expected) {
  if (!n.IsScalar() || n.Scalar().empty()) throw InputError(file, key, "expected " + expected);
  return n.Scalar();
}

long long integer(const YAML::Node& n, const std::string& file, const std::string& key,
                  long long min, long long max) {
  const std::string text = scalar(n, file, key, "an integer");
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used == text.size() && v >= min && v <= max) return v;
  } catch (const std::exception&) {
  }
  throw InputError(file, key,
                   "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                       "], got '" + quoteInput(text) + "'");
}

// The matrix is built in memory, each point holding its own copy of its keys and values, so what a
// benchmark file may ask for is bounded: at most kMaxMatrixPoints experiments (the product of the
// sweep's list lengths), kMaxMatrixCells values in all (experiments times keys) and
// kMaxMatrixText bytes of their keys and values. More is an InputError, not an allocation that
// grows with the product.
constexpr std::size_t kMaxMatrixPoints = 10000;
constexpr std::size_t kMaxMatrixCells = 100000;
constexpr std::size_t kMaxMatrixText = std::size_t(16) << 20;

// The longest list a benchmark file may give (planners, the values of one sweep key), and the
// longest time limit of one run (a day).
constexpr std::size_t kMaxListLength = 10000;
constexpr double kMaxTimeLimit = 86400.0;

// A planner parameter's value as the file writes it: a finite number and nothing else.
bool isNumber(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    return used == text.size() && std::isfinite(v);
  } catch (const std::exception&) {
    return false;
  }
}

void checkMatrixSize(const std::vector<BenchSweep>& sweep, const std::string& file) {
  double points = 1;  // doubles: the product of many lists overflows any integer
  for (const auto& s : sweep) points *= double(s.values.size());
  if (points > double(kMaxMatrixPoints)) {
    char got[32];
    std::snprintf(got, sizeof got, points < 1e15 ? "%.0f" : "%.3g", points);
    throw InputError(file, "sweep",
                     "expected at most " + std::to_string(kMaxMatrixPoints) +
                         " experiments (the product of the lists' lengths), got " + got);
  }
  const double cells = points * double(sweep.size());
  if (cells > double(kMaxMatrixCells)) {
    throw InputError(file, "sweep",
                     "expected at most " + std::to_string(kMaxMatrixCells) +
                         " values in the matrix (experiments times keys), got " +
                         std::to_string(std::size_t(cells)));
  }
  // Per key: the key once per point and each of its values points / (its list's length) times.
  double text = 0;
  for (const auto& s : sweep) {
    double values = 0;
    for (const auto& v : s.values) values += double(v.size());
    if (s.values.empty()) continue;
    text += points * (double(s.key.size()) + values / double(s.values.size()));
  }
  if (text > double(kMaxMatrixText)) {
    char got[32];
    std::snprintf(got, sizeof got, "%.1f", text / double(1 << 20));
    throw InputError(file, "sweep",
                     "expected at most " + std::to_string(kMaxMatrixText >> 20) +
                         " MiB of keys and values in the matrix (experiments times the text of "
                         "one), got " + got + " MiB");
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

/// A node as one line of flow YAML ("3", "[1, 2]"), as --set takes it.
std::string flow(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);  // at every depth: a list of maps stays on one line
  out.SetMapFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

std::string resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

std::vector<std::string> BenchPoint::scenarioOverrides() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values)
    if (k.rfind("planner.", 0) != 0) out.push_back(k + "=" + v);
  return out;
}

std::vector<std::pair<std::string, double>> BenchPoint::plannerOverrides() const {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [k, v] : values)
    if (k.rfind("planner.", 0) == 0) out.emplace_back(k.substr(8), std::stod(v));
  return out;
}

std::string BenchPoint::label() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04zu", index);
  return buf;
}

BenchSpec parseBenchSpec(const std::string& yaml, const std::string& file,
                         const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "(yaml)",
                     "valid YAML (line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg + ")");
  }
  if (!root.IsMap()) throw InputError(file, "(root)", "expected a mapping");
  for (const auto& kv : root) {
    const std::string key = keyText(kv.first, file, "(root)");
    bool known = false;
    for (const auto& k : kKeys) known = known || k == key;
    if (!known) {
      const std::string hint = nearestName(key, kKeys);
      throw InputError(file, key, "unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
  }
  BenchSpec spec;
  spec.file = file;
  spec.name = root["name"] ? scalar(root["name"], file, "name", "a name")
                           : fs::path(file).stem().string();
  if (!root["scenario"]) throw InputError(file, "scenario", "expected a scenario file");
  spec.scenario = resolve(base_dir, scalar(root["scenario"], file, "scenario", "a scenario file"));
  if (root["config"]) spec.config = resolve(base_dir, scalar(root["config"], file, "config", "a planner configuration file"));
  const YAML::Node planners = root["planners"];
  if (!planners || !planners.IsSequence() || planners.size() == 0)
    throw InputError(file, "planners", "expected a non-empty list of configured planner names");
  if (planners.size() > kMaxListLength) {
    throw InputError(file, "planners",
                     "expected at most " + std::to_string(kMaxListLength) + " planners, got " +
                         std::to_string(planners.size()));
  }
  for (std::size_t i = 0; i < planners.size(); ++i)
    spec.planners.push_back(scalar(planners[i], file, "planners[" + std::to_string(i) + "]", "a planner name"));
  if (root["runs"]) spec.runs = int(integer(root["runs"], file, "runs", 1, 100000));
  if (root["seed"]) spec.seed = std::uint64_t(integer(root["seed"], file, "seed", 0, (1LL << 62)));
  if (root["time_limit"]) {
    const std::string t = scalar(root["time_limit"], file, "time_limit", "a number of seconds");
    try {
      spec.time_limit = std::stod(t);
    } catch (const std::exception&) {
      spec.time_limit = -1;
    }
    // A run longer than a day is no benchmark; 1e300 seconds would overflow the clock's deadline
    // and time every run out at once.
    if (!(spec.time_limit > 0) || !(spec.time_limit <= kMaxTimeLimit))
      throw InputError(file, "time_limit",
                       "expected a number of seconds in (0, " + std::to_string(int(kMaxTimeLimit)) +
                           "], got '" + quoteInput(t) + "'");
  }
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) throw InputError(file, "set", "expected a mapping KEY: VALUE");
    for (const auto& kv : set) {
      const std::string key = keyText(kv.first, file, "set");
      const std::string value = flow(kv.second);
      // planner.* values go to the planner as numbers (BenchPoint::plannerOverrides): checked
      // here, so that a text is this file's error and not a failure of every point.
      if (key.rfind("planner.", 0) == 0 && !isNumber(value)) {
        throw InputError(file, "set." + key,
                         "expected a number for a planner parameter, got '" + quoteInput(value) +
                             "'");
      }
      spec.set.push_back(key + "=" + value);
    }
  }
  spec.set_from_file = spec.set.size();
  if (const YAML::Node sweep = root["sweep"]) {
    if (!sweep.IsMap()) throw InputError(file, "sweep", "expected a mapping KEY: [values]");
    for (const auto& kv : sweep) {
      BenchSweep s;
      s.key = keyText(kv.first, file, "sweep");
      const std::string where = "sweep." + s.key;
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        throw InputError(file, where, "expected a non-empty list of values");
      if (kv.second.size() > kMaxListLength) {
        throw InputError(file, where,
                         "expected at most " + std::to_string(kMaxListLength) + " values, got " +
                             std::to_string(kv.second.size()));
      }
      for (std::size_t i = 0; i < kv.second.size(); ++i) {
        s.values.push_back(flow(kv.second[i]));
      }
      if (s.key.rfind("planner.", 0) == 0) {
        for (const auto& v : s.values) {
          if (!isNumber(v)) {
            throw InputError(file, where,
                             "expected numbers for a planner parameter, got '" + quoteInput(v) + "'");
          }
        }
      }
      spec.sweep.push_back(std::move(s));
    }
    checkMatrixSize(spec.sweep, file);
  }
  return spec;
}

BenchSpec loadBenchSpec(const std::string& path) {
  return parseBenchSpec(readInputFile(path), path, fs::path(path).parent_path().string());
}

std::vector<BenchPoint> expandMatrix(const BenchSpec& spec) {
  checkMatrixSize(spec.sweep, spec.file);  // also for a spec not read by parseBenchSpec
  // Point i's value of each key is a digit of i in mixed radix (the last key varies fastest):
  // each point is built once, with its values reserved (building the product key by key copied
  // every partial point once per key, about 4.5 times the matrix's cells for 10 keys, which took
  // the fuzzer's 5 s at the size limits on a loaded machine).
  std::size_t count = 1;
  for (const auto& s : spec.sweep) count *= s.values.size();
  std::vector<BenchPoint> points(count);
  for (std::size_t i = 0; i < count; ++i) {
    BenchPoint& p = points[i];
    p.index = i;
    p.values.resize(spec.sweep.size());
    std::size_t rest = i;
    for (std::size_t k = spec.sweep.size(); k-- > 0;) {
      const auto& s = spec.sweep[k];
      p.values[k] = {s.key, s.values[rest % s.values.size()]};
      rest /= s.values.size();
    }
  }
  return points;
}

std::vector<std::string> pointScenarioOverrides(const BenchSpec& spec, const BenchPoint& point) {
  std::vector<std::string> overrides;
  for (const auto& kv : spec.set)
    if (kv.rfind("planner.", 0) != 0) overrides.push_back(kv);
  for (auto& o : point.scenarioOverrides()) overrides.push_back(std::move(o));
  return overrides;
}

std::vector<std::pair<std::string, double>> pointPlannerValues(const BenchSpec& spec,
                                                               const BenchPoint& point) {
  std::vector<std::pair<std::string, double>> values;
  for (const auto& kv : spec.set) {
    if (kv.rfind("planner.", 0) != 0) continue;
    const auto eq = kv.find('=');
    values.emplace_back(kv.substr(8, eq - 8), std::stod(kv.substr(eq + 1)));
  }
  for (const auto& v : point.plannerOverrides()) values.push_back(v);
  return values;
}

std::vector<BenchPoint> shard(const std::vector<BenchPoint>& points, int k, int n) {
  std::vector<BenchPoint> out;
  out.reserve(points.size() / std::size_t(std::max(n, 1)) + 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (int(i % std::size_t(n)) == k - 1) out.push_back(points[i]);
  return out;
}

}  // namespace e2coop

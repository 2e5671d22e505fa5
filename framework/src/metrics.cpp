#include "e2coop/metrics.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace e2coop {
namespace {

std::string real(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// Writes `"key": value` pairs separated by commas.
class ObjectWriter {
 public:
  explicit ObjectWriter(std::ostringstream& os) : os_(os) { os_ << "{"; }
  ObjectWriter& raw(const char* key, const std::string& value) {
    os_ << (first_ ? "" : ", ") << '"' << key << "\": " << value;
    first_ = false;
    return *this;
  }
  ObjectWriter& num(const char* key, double v) { return raw(key, real(v)); }
  ObjectWriter& integer(const char* key, long long v) { return raw(key, std::to_string(v)); }
  ObjectWriter& boolean(const char* key, bool v) { return raw(key, v ? "true" : "false"); }
  ObjectWriter& str(const char* key, const std::string& v) { return raw(key, quoted(v)); }
  void close() { os_ << "}"; }

 private:
  std::ostringstream& os_;
  bool first_ = true;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Episode kinds
// ---------------------------------------------------------------------------------------------

const std::vector<EpisodeKindDecl>& episodeKindDecls() {
  static const std::vector<EpisodeKindDecl> kinds = {
      {EpisodeKind::CollisionObstacle, "collision_obstacle",
       "the member's body touched a dynamic obstacle's body at some moment of the step "
       "(`other`: the obstacle)"},
      {EpisodeKind::CollisionStatic, "collision_static",
       "the member's body touched a building at some moment of the step (`other`: the "
       "building, `static_obstacles[other]`)"},
      {EpisodeKind::CollisionUav, "collision_uav",
       "the member's body touched another member's body at some moment of the step (`other`: "
       "that member)"},
      {EpisodeKind::ObstacleViolation, "obstacle",
       "the member's body came closer than `safety.d_obs` to an obstacle's body, surface to "
       "surface, at some moment of the step (`other`: the obstacle)"},
      {EpisodeKind::UavViolation, "uav",
       "two members' bodies came closer than `safety.d_v2v`, surface to surface, at some moment "
       "of the step (`uav` < `other`)"},
  };
  return kinds;
}

const char* episodeKindName(EpisodeKind kind) {
  for (const auto& k : episodeKindDecls())
    if (k.kind == kind) return k.name;
  return "?";
}

std::optional<EpisodeKind> episodeKindFromName(std::string_view name) {
  for (const auto& k : episodeKindDecls())
    if (name == k.name) return k.kind;
  return std::nullopt;
}

bool isCollision(EpisodeKind kind) {
  return kind == EpisodeKind::CollisionObstacle || kind == EpisodeKind::CollisionStatic ||
         kind == EpisodeKind::CollisionUav;
}

std::ostream& operator<<(std::ostream& os, EpisodeKind kind) {
  return os << episodeKindName(kind);
}

int FlightMetrics::longestEpisode(EpisodeKind kind) const {
  int longest = 0;
  for (const auto& e : episodes)
    if (e.kind == kind && e.steps > longest) longest = e.steps;
  return longest;
}

// ---------------------------------------------------------------------------------------------
// The declaration
// ---------------------------------------------------------------------------------------------

const char* omplTypeName(MetricType type) {
  switch (type) {
    case MetricType::Boolean:
      return "BOOLEAN";
    case MetricType::Integer:
      return "INTEGER";
    case MetricType::Real:
      return "REAL";
    case MetricType::String:
      return "STRING";
  }
  return "?";
}

const std::vector<MetricDecl>& flightMetricDecls() {
  using M = FlightMetrics;
  constexpr unsigned logged = kMetricOmplLog, timing = kMetricTiming;
  static const std::vector<MetricDecl> decls = {
      {"scenario", "", "the scenario's `name`", &M::scenario},
      {"planner", "", "the configured planner's name", &M::planner},
      {"planner_type", "", "the planner's type, `module/Type`", &M::planner_type},
      {"seed", "", "the flight's random seed", &M::seed},
      {"reached_goal", "",
       "the swarm centre came within `guidance.goal_tolerance` of the destination before "
       "`max_time`",
       &M::reached_goal, logged},
      {"collisions", "count",
       "(member, body) pairs whose bodies touched at some moment of a step (checked between the "
       "samples and at t = 0), summed over steps",
       &M::collisions, logged},
      {"obstacle_violations", "count",
       "(member, obstacle) pairs closer than `safety.d_obs` surface to surface at some moment "
       "of a step, summed over steps",
       &M::obstacle_violations, logged},
      {"feasible_obstacle_violations", "count",
       "of those, the pairs whose encounter could have held `safety.d_obs` when it started "
       "(feasibility.hpp): the violations a planner is to blame for",
       &M::feasible_obstacle_violations, logged},
      {"jointly_feasible_obstacle_violations", "count",
       "of those, the pairs whose encounter could have held `safety.d_obs` from its obstacle and, "
       "with the same manoeuvre, from every other obstacle the swarm had detected (the joint "
       "criterion, feasibility.hpp; judged when the encounter started and whenever another "
       "obstacle was first detected)",
       &M::jointly_feasible_obstacle_violations, logged},
      {"infeasible_shortfall", "m",
       "over the encounters that could not hold `safety.d_obs` when they started: the most a "
       "member came closer (surface to surface) than the best manoeuvre of the criterion's family "
       "would have kept (feasibility.hpp, bestSafeguardDistance); 0: never closer",
       &M::infeasible_shortfall, logged},
      {"uav_violations", "count",
       "member pairs closer than `safety.d_v2v` surface to surface at some moment of a step, "
       "summed over steps",
       &M::uav_violations, logged},
      {"min_obstacle_distance", "m",
       "closest approach of a member to an obstacle over the whole flight, surface to surface "
       "(centre distance minus both radii; < 0: the bodies overlapped)",
       &M::min_obstacle_distance,
       logged},
      {"min_uav_distance", "m",
       "closest approach of two members over the whole flight, surface to surface (< 0: overlap)",
       &M::min_uav_distance, logged},
      {"min_static_distance", "m",
       "closest approach of a member's body to a building's surface over the whole flight (the "
       "centre's distance minus the member's radius, found to 1 cm or 1 %; < 0: inside)",
       &M::min_static_distance},
      {"turning_energy", "J",
       "the paper's turning energy E_n (centripetal force, eq. 15-1), summed over the members",
       &M::turning_energy, logged},
      {"flight_energy", "J",
       "electrical energy of the flight (momentum-theory rotor model, plus the kinetic energy of "
       "every speed-up), summed over the members",
       &M::flight_energy, logged},
      {"reference_flight_energy", "J",
       "flight energy of the same swarm on the same scenario with no obstacles and no buildings "
       "(the reference flight, reference_flight.hpp), summed over the members",
       &M::reference_flight_energy, logged},
      {"avoidance_energy", "J",
       "what avoiding cost physically: flight_energy - reference_flight_energy (negative when the "
       "flight ended before the reference flight did)",
       &M::avoidance_energy, logged},
      {"total_turning", "rad",
       "\\|heading jumps\\| + \\|curvature\\| * length, summed over the members", &M::total_turning,
       logged},
      {"path_length", "m", "distance flown, summed over the members", &M::path_length, logged},
      {"flight_time", "s", "simulated time at the end of the flight", &M::flight_time, logged},
      {"steps", "steps", "planning steps flown", &M::steps, logged},
      {"rejected_arcs", "count",
       "planner arcs the simulator refused (the member held its course), summed over the members",
       &M::rejected_arcs, logged},
      {"longest_obstacle_violation_steps", "steps", "the longest `obstacle` episode (0: none)",
       +[](const M& m) { return m.longestEpisode(EpisodeKind::ObstacleViolation); }},
      {"longest_uav_violation_steps", "steps", "the longest `uav` episode (0: none)",
       +[](const M& m) { return m.longestEpisode(EpisodeKind::UavViolation); }},
      {"plan_time_mean_us", "us",
       "mean wall-clock time of the local planner per avoiding member and step",
       &M::plan_time_mean_us, logged | timing},
      {"plan_time_p99_us", "us", "99th percentile of the same", &M::plan_time_p99_us,
       logged | timing},
      {"wall_time_s", "s", "wall-clock time of the whole flight", &M::wall_time_s, logged | timing},
  };
  return decls;
}

const std::vector<UavMetricDecl>& uavMetricDecls() {
  using U = UavMetrics;
  static const std::vector<UavMetricDecl> decls = {
      {"id", "", "the member's index", &U::id},
      {"collisions", "steps",
       "steps in which this member's body touched another body (at any moment of the step)",
       &U::collisions},
      {"obstacle_violations", "steps",
       "steps in which it came closer than `safety.d_obs` to an obstacle, surface to surface",
       &U::obstacle_violations},
      {"feasible_obstacle_violations", "steps",
       "of those, steps with an obstacle whose encounter could have held `safety.d_obs`",
       &U::feasible_obstacle_violations},
      {"jointly_feasible_obstacle_violations", "steps",
       "of those, steps with an obstacle whose encounter could have held `safety.d_obs` by the "
       "joint criterion",
       &U::jointly_feasible_obstacle_violations},
      {"uav_violations", "steps",
       "steps in which it came closer than `safety.d_v2v` to another member, surface to surface",
       &U::uav_violations},
      {"min_obstacle_distance", "m", "closest approach to an obstacle, surface to surface",
       &U::min_obstacle_distance},
      {"min_uav_distance", "m", "closest approach to another member, surface to surface",
       &U::min_uav_distance},
      {"min_static_distance", "m", "closest approach of its body to a building's surface",
       &U::min_static_distance},
      {"turning_energy", "J", "the paper's turning energy E_n", &U::turning_energy},
      {"flight_energy", "J", "electrical energy of its flight", &U::flight_energy},
      {"reference_flight_energy", "J", "its flight energy in the reference flight",
       &U::reference_flight_energy},
      {"avoidance_energy", "J", "flight_energy - reference_flight_energy", &U::avoidance_energy},
      {"total_turning", "rad", "\\|heading jumps\\| + \\|curvature\\| * length", &U::total_turning},
      {"path_length", "m", "distance flown", &U::path_length},
      {"avoiding_steps", "steps", "steps in which the local planner decided its arc",
       &U::avoiding_steps},
      {"rejected_arcs", "count", "planner arcs the simulator refused (it held its course)",
       &U::rejected_arcs},
  };
  return decls;
}

const std::vector<EpisodeFieldDecl>& episodeFieldDecls() {
  using E = SafetyEpisode;
  static const std::vector<EpisodeFieldDecl> decls = {
      {"kind", "", "what happened (the kinds below)", &E::kind},
      {"uav", "", "the member", &E::uav},
      {"other", "", "the obstacle's, the building's or the other member's index", &E::other},
      {"start", "s",
       "the first moment the distance was below the threshold (to 1 mm of flight for buildings)",
       &E::start},
      {"steps", "steps", "duration in planning steps", &E::steps},
      {"min_distance", "m",
       "closest approach within the episode, surface to surface (<= 0 for a collision: the "
       "overlap)",
       &E::min_distance},
  };
  return decls;
}

namespace {

template <class Record>
using DerivedOf = typename MetricDeclOf<Record>::Derived;

/// Calls `fn` with the declared value of `r`: its field, or the derived figure.
template <class Record, class Fn>
auto withValue(const MetricDeclOf<Record>& d, const Record& r, Fn fn) {
  return std::visit(
      [&](auto p) {
        if constexpr (std::is_same_v<decltype(p), DerivedOf<Record>>)
          return fn(p(r));
        else
          return fn(r.*p);
      },
      d.field);
}

/// Calls `fn` with the declared field of `r` to change it; nothing for a derived figure.
template <class Record, class Fn>
void withField(const MetricDeclOf<Record>& d, Record& r, Fn fn) {
  std::visit(
      [&](auto p) {
        if constexpr (!std::is_same_v<decltype(p), DerivedOf<Record>>) fn(r.*p);
      },
      d.field);
}

// A value as toJson writes it (the seed as a signed 64-bit number, as it always was).
std::string jsonText(bool v) {
  return v ? "true" : "false";
}
std::string jsonText(int v) {
  return std::to_string(v);
}
std::string jsonText(std::uint64_t v) {
  return std::to_string(static_cast<long long>(v));
}
std::string jsonText(double v) {
  return real(v);
}
std::string jsonText(const std::string& v) {
  return quoted(v);
}
std::string jsonText(EpisodeKind v) {
  return quoted(episodeKindName(v));
}

// A value as an OMPL log property: a flag 1/0, an absent distance empty (OMPL's log reader stores
// it as SQL NULL; a made-up large number would be averaged into the statistics).
std::string logText(bool v) {
  return v ? "1" : "0";
}
std::string logText(int v) {
  return std::to_string(v);
}
std::string logText(std::uint64_t v) {
  return std::to_string(v);
}
std::string logText(double v) {
  return std::isfinite(v) ? real(v) : "";
}
std::string logText(const std::string& v) {
  return v;
}
std::string logText(EpisodeKind v) {
  return episodeKindName(v);
}

/// One JSON object of the declared fields (without the timings unless `include_timing`).
template <class Record>
void writeObject(ObjectWriter& w, const std::vector<MetricDeclOf<Record>>& decls, const Record& r,
                 bool include_timing = true) {
  for (const auto& d : decls)
    if (include_timing || !d.timing())
      w.raw(d.name, withValue(d, r, [](const auto& v) { return jsonText(v); }));
}

/// A JSON array of objects of the declared fields.
template <class Record>
std::string jsonArray(const std::vector<MetricDeclOf<Record>>& decls,
                      const std::vector<Record>& records) {
  std::ostringstream os;
  os << "[";
  for (std::size_t i = 0; i < records.size(); ++i) {
    os << (i ? ", " : "");
    ObjectWriter w(os);
    writeObject(w, decls, records[i]);
    w.close();
  }
  os << "]";
  return os.str();
}

}  // namespace

std::string toJson(const FlightMetrics& m, bool include_timing) {
  std::ostringstream os;
  ObjectWriter w(os);
  writeObject(w, flightMetricDecls(), m, include_timing);
  w.raw("uavs", jsonArray(uavMetricDecls(), m.uavs));
  w.raw("episodes", jsonArray(episodeFieldDecls(), m.episodes));
  w.close();
  return os.str();
}

const std::vector<MetricField>& scalarMetricFields() {
  static const std::vector<MetricField> fields = [] {
    std::vector<MetricField> out;
    for (const auto& d : flightMetricDecls())
      if (d.omplLog()) out.push_back({d.name, omplTypeName(d.type())});
    return out;
  }();
  return fields;
}

std::vector<std::string> scalarMetricValues(const FlightMetrics& m) {
  std::vector<std::string> out;
  for (const auto& d : flightMetricDecls())
    if (d.omplLog()) out.push_back(withValue(d, m, [](const auto& v) { return logText(v); }));
  return out;
}

namespace {

template <class Record>
void markdownTable(std::ostringstream& os, const std::vector<MetricDeclOf<Record>>& decls) {
  os << "| name | unit | type | notes | meaning |\n|---|---|---|---|---|\n";
  for (const auto& d : decls) {
    std::string notes;
    auto note = [&notes](const char* n) { notes += (notes.empty() ? "" : ", ") + std::string(n); };
    if (d.omplLog()) note("OMPL log");
    if (d.timing()) note("timing");
    if (d.derived()) note("derived");
    auto cell = [&os](const std::string& text) { os << (text.empty() ? " |" : " " + text + " |"); };
    os << "|";
    cell("`" + std::string(d.name) + "`");
    cell(d.unit);
    cell(omplTypeName(d.type()));
    cell(notes);
    cell(d.meaning);
    os << "\n";
  }
}

}  // namespace

std::string metricsMarkdown() {
  std::ostringstream os;
  os << "# Flight metrics\n\n"
        "<!-- Generated from the one declaration of the metrics (flightMetricDecls(), "
        "uavMetricDecls(),\n"
        "     episodeFieldDecls(), episodeKindDecls() in framework/src/metrics.cpp) by "
        "metricsMarkdown(); do not\n"
        "     edit. tests/test_metrics.cpp fails when it differs; regenerate with\n"
        "     E2COOP_WRITE_METRICS_DOC=1 build/bin/test_metrics --gtest_filter='MetricsDoc.*' "
        "-->\n\n"
        "What every flight reports. `e2coop run --json` prints it and `e2coop run --out DIR` "
        "writes it to\n"
        "`DIR/metrics.json`: one JSON object with the figures of the flight below, in this order, "
        "then\n"
        "`uavs` (one object per member) and `episodes` (one object per safety episode, by start, "
        "kind,\n"
        "member and other). A distance never measured (no obstacle, no building, a single member) "
        "is\n"
        "`null`. Notes: *OMPL log*, a property of every run in an `e2coop bench` log (`name TYPE`; "
        "a\n"
        "distance never measured is empty there, NULL in `results.db`); *timing*, a wall-clock "
        "measurement\n"
        "that differs between equal flights and is left out when flights are compared; *derived*, "
        "computed\n"
        "from the episodes.\n\n"
        "## The flight\n\n";
  markdownTable(os, flightMetricDecls());
  os << "\n## Each member (`uavs[i]`)\n\n";
  markdownTable(os, uavMetricDecls());
  os << "\n## Each safety episode (`episodes[i]`)\n\n"
        "A stretch of consecutive planning steps in which a safeguard distance was entered or a "
        "body\n"
        "touched, per member and obstacle, building or other member.\n\n";
  markdownTable(os, episodeFieldDecls());
  os << "\n### Kinds\n\n| kind | meaning |\n|---|---|\n";
  for (const auto& k : episodeKindDecls()) os << "| `" << k.name << "` | " << k.meaning << " |\n";
  return os.str();
}

namespace {

/// Space-separated tokens: numbers in hexadecimal floating point (exact), strings with '%', space
/// and control characters percent-escaped.
class TokenWriter {
 public:
  TokenWriter& num(double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%a", v);
    return token(buf);
  }
  TokenWriter& integer(long long v) { return token(std::to_string(v)); }
  TokenWriter& str(const std::string& s) {
    std::string out = "s";  // never empty
    for (unsigned char c : s) {
      if (c == '%' || c <= 0x20 || c == 0x7f) {
        char buf[4];
        std::snprintf(buf, sizeof buf, "%%%02x", c);
        out += buf;
      } else {
        out += char(c);
      }
    }
    return token(out);
  }
  const std::string& text() const { return text_; }

 private:
  TokenWriter& token(const std::string& t) {
    if (!text_.empty()) text_ += ' ';
    text_ += t;
    return *this;
  }
  std::string text_;
};

class TokenReader {
 public:
  explicit TokenReader(const std::string& line) : in_(line) {}
  double num() {
    const std::string t = next();
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size()) fail("a number", t);
    return v;
  }
  long long integer() {
    const std::string t = next();
    try {
      std::size_t used = 0;
      const long long v = std::stoll(t, &used);
      if (used == t.size()) return v;
    } catch (const std::exception&) {
    }
    fail("an integer", t);
  }
  std::string str() {
    const std::string t = next();
    if (t.empty() || t[0] != 's') fail("a string", t);
    std::string out;
    for (std::size_t i = 1; i < t.size(); ++i) {
      if (t[i] != '%') {
        out += t[i];
        continue;
      }
      if (i + 2 >= t.size() || !std::isxdigit(static_cast<unsigned char>(t[i + 1])) ||
          !std::isxdigit(static_cast<unsigned char>(t[i + 2])))
        fail("a %XX escape", t);
      out += char(std::stoi(t.substr(i + 1, 2), nullptr, 16));
      i += 2;
    }
    return out;
  }
  void end() {
    std::string extra;
    if (in_ >> extra) fail("the end of the line", extra);
  }

 private:
  std::string next() {
    std::string t;
    if (!(in_ >> t)) fail("more fields", "the end of the line");
    return t;
  }
  [[noreturn]] static void fail(const std::string& expected, const std::string& got) {
    throw std::invalid_argument("flight metrics: expected " + expected + ", got '" + got + "'");
  }
  std::istringstream in_;
};

}  // namespace

namespace {

// A value as a token and back.
void put(TokenWriter& w, bool v) {
  w.integer(v ? 1 : 0);
}
void put(TokenWriter& w, int v) {
  w.integer(v);
}
void put(TokenWriter& w, std::uint64_t v) {
  w.integer(static_cast<long long>(v));
}
void put(TokenWriter& w, double v) {
  w.num(v);
}
void put(TokenWriter& w, const std::string& v) {
  w.str(v);
}
void put(TokenWriter& w, EpisodeKind v) {
  w.str(episodeKindName(v));
}
void get(TokenReader& in, bool& v) {
  v = in.integer() != 0;
}
void get(TokenReader& in, int& v) {
  v = int(in.integer());
}
void get(TokenReader& in, std::uint64_t& v) {
  v = static_cast<std::uint64_t>(in.integer());
}
void get(TokenReader& in, double& v) {
  v = in.num();
}
void get(TokenReader& in, std::string& v) {
  v = in.str();
}
void get(TokenReader& in, EpisodeKind& v) {
  const std::string name = in.str();
  const auto kind = episodeKindFromName(name);
  if (!kind)
    throw std::invalid_argument("flight metrics: expected an episode kind, got '" + name + "'");
  v = *kind;
}

/// The declared fields, in order, as tokens (the derived ones are not written).
template <class Record>
void encodeFields(TokenWriter& w, const std::vector<MetricDeclOf<Record>>& decls, const Record& r) {
  for (const auto& d : decls)
    if (!d.derived()) withValue(d, r, [&w](const auto& v) { put(w, v); });
}

template <class Record>
void decodeFields(TokenReader& in, const std::vector<MetricDeclOf<Record>>& decls, Record& r) {
  for (const auto& d : decls) withField(d, r, [&in](auto& v) { get(in, v); });
}

}  // namespace

std::string encodeMetrics(const FlightMetrics& m) {
  TokenWriter w;
  encodeFields(w, flightMetricDecls(), m);
  w.integer(static_cast<long long>(m.uavs.size()));
  for (const UavMetrics& u : m.uavs) encodeFields(w, uavMetricDecls(), u);
  w.integer(static_cast<long long>(m.episodes.size()));
  for (const SafetyEpisode& e : m.episodes) encodeFields(w, episodeFieldDecls(), e);
  return w.text();
}

FlightMetrics decodeMetrics(const std::string& line) {
  TokenReader r(line);
  FlightMetrics m;
  auto count = [&r] {
    const long long n = r.integer();
    if (n < 0 || n > 1000000) throw std::invalid_argument("flight metrics: a bad count");
    return static_cast<std::size_t>(n);
  };
  decodeFields(r, flightMetricDecls(), m);
  m.uavs.resize(count());
  for (UavMetrics& u : m.uavs) decodeFields(r, uavMetricDecls(), u);
  m.episodes.resize(count());
  for (SafetyEpisode& e : m.episodes) decodeFields(r, episodeFieldDecls(), e);
  r.end();
  return m;
}

}  // namespace e2coop

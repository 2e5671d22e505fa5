#include "e2coop/metrics.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <sstream>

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

int FlightMetrics::longestEpisode(const std::string& kind) const {
  int longest = 0;
  for (const auto& e : episodes)
    if (e.kind == kind && e.steps > longest) longest = e.steps;
  return longest;
}

std::string toJson(const FlightMetrics& m, bool include_timing) {
  std::ostringstream os;
  ObjectWriter w(os);
  w.str("scenario", m.scenario).str("planner", m.planner).str("planner_type", m.planner_type);
  w.integer("seed", static_cast<long long>(m.seed));
  w.boolean("reached_goal", m.reached_goal);
  w.integer("collisions", m.collisions);
  w.integer("obstacle_violations", m.obstacle_violations);
  w.integer("uav_violations", m.uav_violations);
  w.num("min_obstacle_distance", m.min_obstacle_distance);
  w.num("min_uav_distance", m.min_uav_distance);
  w.num("min_static_distance", m.min_static_distance);
  w.num("turning_energy", m.turning_energy);
  w.num("flight_energy", m.flight_energy);
  w.num("total_turning", m.total_turning);
  w.num("path_length", m.path_length);
  w.num("flight_time", m.flight_time);
  w.integer("steps", m.steps);
  w.integer("rejected_arcs", m.rejected_arcs);
  w.integer("longest_obstacle_violation_steps", m.longestEpisode("obstacle"));
  w.integer("longest_uav_violation_steps", m.longestEpisode("uav"));
  if (include_timing) {
    w.num("plan_time_mean_us", m.plan_time_mean_us);
    w.num("plan_time_p99_us", m.plan_time_p99_us);
    w.num("wall_time_s", m.wall_time_s);
  }
  std::ostringstream uavs;
  uavs << "[";
  for (std::size_t i = 0; i < m.uavs.size(); ++i) {
    const UavMetrics& u = m.uavs[i];
    uavs << (i ? ", " : "");
    ObjectWriter uw(uavs);
    uw.integer("id", u.id)
        .integer("collisions", u.collisions)
        .integer("obstacle_violations", u.obstacle_violations)
        .integer("uav_violations", u.uav_violations)
        .num("min_obstacle_distance", u.min_obstacle_distance)
        .num("min_uav_distance", u.min_uav_distance)
        .num("min_static_distance", u.min_static_distance)
        .num("turning_energy", u.turning_energy)
        .num("flight_energy", u.flight_energy)
        .num("total_turning", u.total_turning)
        .num("path_length", u.path_length)
        .integer("avoiding_steps", u.avoiding_steps)
        .integer("rejected_arcs", u.rejected_arcs);
    uw.close();
  }
  uavs << "]";
  w.raw("uavs", uavs.str());
  std::ostringstream episodes;
  episodes << "[";
  for (std::size_t i = 0; i < m.episodes.size(); ++i) {
    const SafetyEpisode& e = m.episodes[i];
    episodes << (i ? ", " : "");
    ObjectWriter ew(episodes);
    ew.str("kind", e.kind)
        .integer("uav", e.uav)
        .integer("other", e.other)
        .num("start", e.start)
        .integer("steps", e.steps)
        .num("min_distance", e.min_distance);
    ew.close();
  }
  episodes << "]";
  w.raw("episodes", episodes.str());
  w.close();
  return os.str();
}

const std::vector<MetricField>& scalarMetricFields() {
  static const std::vector<MetricField> fields = {
      {"reached_goal", "BOOLEAN"},         {"collisions", "INTEGER"},
      {"obstacle_violations", "INTEGER"},  {"uav_violations", "INTEGER"},
      {"min_obstacle_distance", "REAL"},   {"min_uav_distance", "REAL"},
      {"turning_energy", "REAL"},          {"flight_energy", "REAL"},
      {"total_turning", "REAL"},           {"path_length", "REAL"},
      {"flight_time", "REAL"},             {"steps", "INTEGER"},
      {"rejected_arcs", "INTEGER"},        {"plan_time_mean_us", "REAL"},
      {"plan_time_p99_us", "REAL"},        {"wall_time_s", "REAL"},
  };
  return fields;
}

std::vector<std::string> scalarMetricValues(const FlightMetrics& m) {
  // An absent distance (a flight without obstacles) is left empty, which OMPL's log reader stores
  // as SQL NULL; a made-up large number would be averaged into the statistics.
  auto r = [](double v) { return std::isfinite(v) ? real(v) : std::string(); };
  return {m.reached_goal ? "1" : "0",       std::to_string(m.collisions),
          std::to_string(m.obstacle_violations), std::to_string(m.uav_violations),
          r(m.min_obstacle_distance),       r(m.min_uav_distance),
          r(m.turning_energy),              r(m.flight_energy),
          r(m.total_turning),               r(m.path_length),
          r(m.flight_time),                 std::to_string(m.steps),
          std::to_string(m.rejected_arcs),  r(m.plan_time_mean_us),
          r(m.plan_time_p99_us),            r(m.wall_time_s)};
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

std::string encodeMetrics(const FlightMetrics& m) {
  TokenWriter w;
  w.str(m.scenario).str(m.planner).str(m.planner_type).integer(static_cast<long long>(m.seed));
  w.integer(m.reached_goal).integer(m.collisions).integer(m.obstacle_violations).integer(m.uav_violations);
  w.num(m.min_obstacle_distance).num(m.min_uav_distance).num(m.min_static_distance);
  w.num(m.turning_energy).num(m.flight_energy).num(m.total_turning).num(m.path_length);
  w.num(m.flight_time).integer(m.steps).integer(m.rejected_arcs);
  w.num(m.plan_time_mean_us).num(m.plan_time_p99_us).num(m.wall_time_s);
  w.integer(static_cast<long long>(m.uavs.size()));
  for (const UavMetrics& u : m.uavs) {
    w.integer(u.id).integer(u.collisions).integer(u.obstacle_violations).integer(u.uav_violations);
    w.num(u.min_obstacle_distance).num(u.min_uav_distance).num(u.min_static_distance);
    w.num(u.turning_energy).num(u.flight_energy).num(u.total_turning).num(u.path_length);
    w.integer(u.avoiding_steps).integer(u.rejected_arcs);
  }
  w.integer(static_cast<long long>(m.episodes.size()));
  for (const SafetyEpisode& e : m.episodes)
    w.str(e.kind).integer(e.uav).integer(e.other).num(e.start).integer(e.steps).num(e.min_distance);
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
  m.scenario = r.str();
  m.planner = r.str();
  m.planner_type = r.str();
  m.seed = static_cast<std::uint64_t>(r.integer());
  m.reached_goal = r.integer() != 0;
  m.collisions = int(r.integer());
  m.obstacle_violations = int(r.integer());
  m.uav_violations = int(r.integer());
  m.min_obstacle_distance = r.num();
  m.min_uav_distance = r.num();
  m.min_static_distance = r.num();
  m.turning_energy = r.num();
  m.flight_energy = r.num();
  m.total_turning = r.num();
  m.path_length = r.num();
  m.flight_time = r.num();
  m.steps = int(r.integer());
  m.rejected_arcs = int(r.integer());
  m.plan_time_mean_us = r.num();
  m.plan_time_p99_us = r.num();
  m.wall_time_s = r.num();
  m.uavs.resize(count());
  for (UavMetrics& u : m.uavs) {
    u.id = int(r.integer());
    u.collisions = int(r.integer());
    u.obstacle_violations = int(r.integer());
    u.uav_violations = int(r.integer());
    u.min_obstacle_distance = r.num();
    u.min_uav_distance = r.num();
    u.min_static_distance = r.num();
    u.turning_energy = r.num();
    u.flight_energy = r.num();
    u.total_turning = r.num();
    u.path_length = r.num();
    u.avoiding_steps = int(r.integer());
    u.rejected_arcs = int(r.integer());
  }
  m.episodes.resize(count());
  for (SafetyEpisode& e : m.episodes) {
    e.kind = r.str();
    e.uav = int(r.integer());
    e.other = int(r.integer());
    e.start = r.num();
    e.steps = int(r.integer());
    e.min_distance = r.num();
  }
  r.end();
  return m;
}

}  // namespace e2coop

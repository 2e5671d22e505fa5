#include "viewer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "e2coop/errors.hpp"
#include "e2coop/files.hpp"
#include "viewer_page.hpp"

namespace e2coop::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A number for the file: 4 decimals at most, no exponent for ordinary magnitudes; null when not
/// finite.
std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

/// A JSON string (the names of a scenario, a planner, a parameter).
std::string str(const std::string& text) {
  std::string out = "\"";
  for (const unsigned char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20 || c == '<' || c == '>' || c == '&') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

template <class T, class F>
void list(std::ostringstream& os, const std::vector<T>& items, F&& each) {
  os << '[';
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) os << ',';
    each(items[i]);
  }
  os << ']';
}

/// Segments of the level set {value = level} of a grid (marching squares, linear interpolation).
std::vector<float> levelSegments(const std::vector<double>& v, int nx, int ny, const Vec2& lo,
                                 double cell, double level) {
  std::vector<float> out;
  auto at = [&](int i, int j) { return v[std::size_t(j) * std::size_t(nx + 1) + std::size_t(i)]; };
  auto point = [&](int i0, int j0, int i1, int j1) {
    const double a = at(i0, j0), b = at(i1, j1);
    const double s = (b != a) ? std::clamp((level - a) / (b - a), 0.0, 1.0) : 0.5;
    return Vec2(lo.x() + cell * (i0 + s * (i1 - i0)), lo.y() + cell * (j0 + s * (j1 - j0)));
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double c[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      bool finite = true;
      for (double x : c) finite = finite && std::isfinite(x);
      if (!finite) continue;
      // Edges: 0 bottom (i,j)-(i+1,j), 1 right, 2 top (i,j+1)-(i+1,j+1), 3 left.
      std::vector<Vec2> cross;
      if ((c[0] < level) != (c[1] < level)) cross.push_back(point(i, j, i + 1, j));
      if ((c[1] < level) != (c[2] < level)) cross.push_back(point(i + 1, j, i + 1, j + 1));
      if ((c[3] < level) != (c[2] < level)) cross.push_back(point(i, j + 1, i + 1, j + 1));
      if ((c[0] < level) != (c[3] < level)) cross.push_back(point(i, j, i, j + 1));
      for (std::size_t k = 0; k + 1 < cross.size(); k += 2)
        for (const Vec2& q : {cross[k], cross[k + 1]}) {
          out.push_back(float(q.x()));
          out.push_back(float(q.y()));
        }
    }
  return out;
}

std::string readFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "(file)", "cannot be read: expected " + what + ", as e2coop run --out writes");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

ViewerRecorder::ViewerRecorder(const Scenario& scenario, const std::string& planner_name,
                               const std::string& planner_type, const LocalPlanner& planner)
    : scenario_(scenario), planner_name_(planner_name), planner_type_(planner_type), planner_(planner) {
  contour_period_ = std::max(1.0, scenario.max_time / double(kMaxContours));
  const std::size_t n = std::size_t(std::max(0, scenario.swarm.count));
  inside_obstacle_.assign(n * scenario.obstacles.size(), 0);
  inside_member_.assign(n * n, 0);
}

void ViewerRecorder::record(const Simulator& sim) {
  const auto& members = sim.members();
  const auto& obstacles = sim.obstacles();
  const double r_uav = scenario_.swarm.uav_radius;
  const double d_obs = scenario_.safety.d_obs, d_v2v = scenario_.safety.d_v2v;
  const double t = sim.time();
  // Closest distances (surfaces, at this step) and the start of each violation or collision.
  double closest_obstacle = kInf, closest_member = kInf;
  auto event = [&](const Vec2& at, const char* kind, const std::string& who) {
    if (events_.size() < 500) events_.push_back({t, at, kind, who});
  };
  for (std::size_t i = 0; i < members.size(); ++i) {
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      // (3-D: centre to centre in 3-D; in 2-D every altitude is 0)
      const double dz = members[i].altitude - obstacles[j].altitude;
      const double d = std::sqrt((members[i].position - obstacles[j].position).squaredNorm() +
                                 dz * dz) -
                       obstacles[j].radius - r_uav;
      closest_obstacle = std::min(closest_obstacle, d);
      const std::size_t k = i * obstacles.size() + j;
      if (k >= inside_obstacle_.size()) continue;
      const char state = d < 0.0 ? 2 : d < d_obs ? 1 : 0;
      if (state > inside_obstacle_[k])
        event(members[i].position, state == 2 ? "collision" : "violation",
              "UAV " + std::to_string(i) + ", obstacle " + std::to_string(j));
      inside_obstacle_[k] = state;
    }
    for (std::size_t j = i + 1; j < members.size(); ++j) {
      const double dz = members[i].altitude - members[j].altitude;
      const double d =
          std::sqrt((members[i].position - members[j].position).squaredNorm() + dz * dz) -
          2.0 * r_uav;
      closest_member = std::min(closest_member, d);
      const std::size_t k = i * members.size() + j;
      if (k >= inside_member_.size()) continue;
      const char state = d < 0.0 ? 2 : d < d_v2v ? 1 : 0;
      if (state > inside_member_[k])
        event(0.5 * (members[i].position + members[j].position),
              state == 2 ? "member collision" : "member violation",
              "UAVs " + std::to_string(i) + " and " + std::to_string(j));
      inside_member_[k] = state;
    }
  }
  if (t + 1e-9 >= next_contour_ && contours_.size() < kMaxContours + 1) {
    contours(sim);
    next_contour_ = t + contour_period_;
  }
  const bool keep = steps_ % stride_ == 0;
  ++steps_;
  Frame f;
  f.t = t;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const auto& m = members[i];
    const Mode mode = i < sim.modes().size() ? sim.modes()[i] : Mode::Nominal;
    f.members.insert(f.members.end(), {m.position.x(), m.position.y(), m.heading, m.speed,
                                       mode == Mode::Nominal ? 0.0 : 1.0});
    const auto [turning, flight] = sim.memberEnergy(i);
    f.turning.push_back(turning);
    f.flight.push_back(flight);
  }
  for (const auto& o : obstacles) f.obstacles.insert(f.obstacles.end(), {o.position.x(), o.position.y()});
  if (scenario_.threeD()) {
    for (const auto& m : members) f.altitudes.push_back(m.altitude);
    for (const auto& o : obstacles) f.obstacle_altitudes.push_back(o.altitude);
  }
  f.closest_obstacle = closest_obstacle;
  f.closest_member = closest_member;
  last_ = f;
  if (!keep) return;
  frames_.push_back(std::move(f));
  if (frames_.size() >= 2 * kMaxFrames) {  // every other frame, and half as many from now on
    std::vector<Frame> half;
    for (std::size_t k = 0; k < frames_.size(); k += 2) half.push_back(std::move(frames_[k]));
    frames_ = std::move(half);
    stride_ *= 2;
  }
}

void ViewerRecorder::contours(const Simulator& sim) {
  SwarmView view = sim.lastView();
  view.time = sim.time();
  view.members = sim.members();
  view.modes = sim.modes();
  const std::optional<EnvironmentField> field = planner_.fieldAt(view);
  if (!field) return;  // a planner that plans in no field: the view without one
  Vec2 lo = field->leader(), hi = field->leader();
  for (const auto& m : view.members) {
    lo = lo.cwiseMin(m.position);
    hi = hi.cwiseMax(m.position);
  }
  for (const auto& o : view.obstacles) {
    if ((o.position - field->leader()).norm() > scenario_.sensing.detection_range * 2.0) continue;
    lo = lo.cwiseMin(o.position);
    hi = hi.cwiseMax(o.position);
  }
  const double margin = std::max(60.0, 0.5 * (hi - lo).maxCoeff());
  lo -= Vec2(margin, margin);
  hi += Vec2(margin, margin);
  constexpr int kCells = 48;
  const double cell = (hi - lo).maxCoeff() / kCells;
  const int nx = std::max(1, int(std::ceil((hi.x() - lo.x()) / cell)));
  const int ny = std::max(1, int(std::ceil((hi.y() - lo.y()) / cell)));
  std::vector<double> values;
  values.reserve(std::size_t(nx + 1) * std::size_t(ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) values.push_back(field->value(lo + cell * Vec2(i, j)));
  std::vector<double> finite;
  for (double v : values)
    if (std::isfinite(v)) finite.push_back(v);
  Contours c;
  c.t = sim.time();
  leaders_.push_back(field->leader());
  if (finite.size() > 4) {
    std::sort(finite.begin(), finite.end());
    constexpr int kLevels = 6;
    for (int k = 1; k <= kLevels; ++k) {
      const double q = 0.1 + 0.8 * (k - 1) / (kLevels - 1);  // the 10th to the 90th percentile
      const double level = finite[std::size_t(q * double(finite.size() - 1))];
      if (!c.levels.empty() && level == c.levels.back().first) continue;
      c.levels.emplace_back(level, levelSegments(values, nx, ny, lo, cell, level));
    }
  }
  contours_.push_back(std::move(c));
}

std::string ViewerRecorder::json() const {
  std::vector<const Frame*> frames;
  for (const auto& f : frames_) frames.push_back(&f);
  if (last_ && (frames.empty() || last_->t > frames.back()->t)) frames.push_back(&*last_);
  std::ostringstream os;
  const Scenario& s = scenario_;
  os << "{\"format\":1,\"scene\":{\"name\":" << str(s.name) << ",\"planner\":" << str(planner_name_)
     << ",\"planner_type\":" << str(planner_type_) << ",\"time_step\":" << num(s.time_step)
     << ",\"max_time\":" << num(s.max_time) << ",\"destination\":[" << num(s.swarm.destination.x())
     << ',' << num(s.swarm.destination.y()) << "],\"uav_radius\":" << num(s.swarm.uav_radius)
     << ",\"d_obs\":" << num(s.safety.d_obs) << ",\"d_v2v\":" << num(s.safety.d_v2v)
     << ",\"members\":" << s.swarm.count << ",\"cruise_speed\":" << num(s.swarm.speed);
  if (s.threeD()) {
    os << ",\"three_d\":true,\"floor\":" << num(s.altitude.floor) << ",\"ceiling\":"
       << (std::isfinite(s.altitude.ceiling) ? num(s.altitude.ceiling) : std::string("null"))
       << ",\"destination_altitude\":" << num(s.swarm.destination_altitude);
  }
  os << ",\"obstacles\":";
  list(os, s.obstacles, [&](const ObstacleSpec& o) { os << "{\"radius\":" << num(o.radius) << '}'; });
  os << ",\"static\":";
  list(os, s.static_obstacles, [&](const StaticObstacleSpec& b) {
    const char* shape = b.shape == StaticObstacleSpec::Shape::Box        ? "box"
                        : b.shape == StaticObstacleSpec::Shape::Cylinder ? "cylinder"
                                                                         : "sphere";
    os << "{\"shape\":\"" << shape << "\",\"center\":[" << num(b.center.x()) << ','
       << num(b.center.y()) << "],\"size\":[" << num(b.size.x()) << ',' << num(b.size.y())
       << "],\"yaw\":" << num(b.yaw, 5) << ",\"radius\":" << num(b.radius) << '}';
  });
  os << ",\"params\":{";
  bool first = true;
  for (const ParamSpec& spec : planner_.paramSpecs()) {
    os << (first ? "" : ",") << str(spec.name) << ':' << num(planner_.getParam(spec.name), 6);
    first = false;
  }
  os << "}},\"t\":";
  list(os, frames, [&](const Frame* f) { os << num(f->t); });
  auto series = [&](const char* name, auto get, int decimals) {
    os << ",\"" << name << "\":";
    list(os, frames, [&](const Frame* f) {
      const std::vector<double>& v = get(*f);
      os << '[';
      for (std::size_t k = 0; k < v.size(); ++k) os << (k ? "," : "") << num(v[k], decimals);
      os << ']';
    });
  };
  series("members", [](const Frame& f) -> const std::vector<double>& { return f.members; }, 2);
  series("obstacles", [](const Frame& f) -> const std::vector<double>& { return f.obstacles; }, 2);
  series("turning", [](const Frame& f) -> const std::vector<double>& { return f.turning; }, 1);
  series("flight", [](const Frame& f) -> const std::vector<double>& { return f.flight; }, 0);
  if (s.threeD()) {
    series("altitudes", [](const Frame& f) -> const std::vector<double>& { return f.altitudes; }, 2);
    series("obstacle_altitudes",
           [](const Frame& f) -> const std::vector<double>& { return f.obstacle_altitudes; }, 2);
  }
  os << ",\"closest_obstacle\":";
  list(os, frames, [&](const Frame* f) { os << num(f->closest_obstacle, 2); });
  os << ",\"closest_member\":";
  list(os, frames, [&](const Frame* f) { os << num(f->closest_member, 2); });
  os << ",\"events\":";
  list(os, events_, [&](const Event& e) {
    os << "{\"t\":" << num(e.t) << ",\"x\":" << num(e.at.x(), 2) << ",\"y\":" << num(e.at.y(), 2)
       << ",\"kind\":" << str(e.kind) << ",\"who\":" << str(e.who) << '}';
  });
  os << ",\"contours\":";
  std::vector<std::size_t> order(contours_.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  list(os, order, [&](std::size_t k) {
    const Contours& c = contours_[k];
    os << "{\"t\":" << num(c.t) << ",\"leader\":[" << num(leaders_[k].x(), 2) << ','
       << num(leaders_[k].y(), 2) << "],\"levels\":";
    list(os, c.levels, [&](const std::pair<double, std::vector<float>>& level) {
      os << "{\"level\":" << num(level.first, 4) << ",\"segments\":[";
      for (std::size_t i = 0; i < level.second.size(); ++i)
        os << (i ? "," : "") << num(double(level.second[i]), 1);
      os << "]}";
    });
    os << '}';
  });
  os << "}\n";
  return os.str();
}

std::string flightHtml(const std::string& dir) {
  const std::string viewer_path = dir + "/viewer.json", metrics_path = dir + "/metrics.json";
  std::string viewer = readFile(viewer_path, "the flight's viewer data");
  std::string metrics = readFile(metrics_path, "the flight's metrics");
  if (viewer.rfind("{\"format\":1,", 0) != 0)
    throw InputError(viewer_path, "format", "viewer data of format 1, as e2coop run --out writes");
  if (metrics.empty() || metrics[0] != '{')
    throw InputError(metrics_path, "(root)", "the JSON object e2coop run --out writes");
  return flightHtmlFrom(viewer, metrics);
}

std::string flightHtmlFrom(const std::string& viewer, const std::string& metrics) {
  // Inline in a script element: no "</script>" can end it early ('<' appears in no number and
  // the names are written with it escaped; metrics.json's names are escaped here).
  auto inline_json = [](std::string text) {
    std::string out;
    for (char c : text) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
    return out;
  };
  std::string page = kViewerPage;
  auto put = [&](const std::string& marker, const std::string& text) {
    const auto at = page.find(marker);
    if (at != std::string::npos) page.replace(at, marker.size(), text);
  };
  put("@VIEWER_JSON@", inline_json(viewer));
  put("@METRICS_JSON@", inline_json(metrics));
  return page;
}

std::string benchReportHtml(const std::string& title, const std::string& summary_csv,
                            const std::vector<std::string>& flights) {
  std::string csv;  // inline in a script element: no '<' can end it early
  for (char c : summary_csv) csv += c == '<' ? std::string("&lt;") : std::string(1, c);
  std::string escaped_title;
  for (char c : title) {
    if (c == '<') escaped_title += "&lt;";
    else if (c == '&') escaped_title += "&amp;";
    else escaped_title += c;
  }
  std::string page = kReportPage;
  auto put = [&](const std::string& marker, const std::string& text) {
    const auto at = page.find(marker);
    if (at != std::string::npos) page.replace(at, marker.size(), text);
  };
  put("@TITLE@", escaped_title);
  put("@SUMMARY_CSV@", csv);
  std::ostringstream views;
  list(views, flights, [&](const std::string& f) { views << str(f); });
  put("@FLIGHTS_JSON@", views.str());
  return page;
}

int viewCommand(const std::vector<std::string>& args) {
  if (args.size() != 1 || args[0].empty() || args[0][0] == '-') {
    std::cerr << "e2coop: view: usage: e2coop view DIR (a directory written by e2coop run --out)\n";
    return 2;
  }
  const std::string dir = args[0];
  const std::string html = flightHtml(dir);  // InputError: the caller reports it
  writeFileAtomically(dir + "/flight.html", html);
  std::cout << dir << "/flight.html\n";
  return 0;
}

}  // namespace e2coop::cli

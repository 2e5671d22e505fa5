#include "e2coop/ompl/benchmark_log.hpp"

#include <sstream>
#include <stdexcept>

namespace e2coop::omplx {
namespace {

class Lines {
 public:
  Lines(const std::string& text, std::string file) : in_(text), file_(std::move(file)) {}
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    return true;
  }
  std::string expect() {
    std::string line;
    if (!next(line)) fail("unexpected end of file");
    return line;
  }
  /// "<count> <words>" -> count.
  long count(const std::string& line, const std::string& words) {
    const auto space = line.find(' ');
    if (space == std::string::npos || line.substr(space + 1).rfind(words, 0) != 0)
      fail("expected '<n> " + words + "', got '" + line + "'");
    return std::stol(line.substr(0, space));
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file_ + ": line " + std::to_string(number_) + ": " + what);
  }

 private:
  std::istringstream in_;
  std::string file_;
  int number_ = 0;
};

std::vector<std::string> splitRun(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto end = line.find("; ", start);
    if (end == std::string::npos) break;
    out.push_back(line.substr(start, end - start));
    start = end + 2;
  }
  return out;
}

}  // namespace

std::vector<double> LoggedPlanner::values(const std::string& property) const {
  std::vector<double> out;
  for (std::size_t k = 0; k < properties.size(); ++k) {
    if (properties[k] != property) continue;
    for (const auto& run : runs) {
      if (k >= run.size() || run[k].empty()) continue;
      try {
        out.push_back(std::stod(run[k]));
      } catch (const std::exception&) {
      }
    }
  }
  return out;
}

LoggedExperiment parseBenchmarkLog(const std::string& text, const std::string& file) {
  Lines lines(text, file);
  LoggedExperiment e;
  std::string line;
  // Header lines until the planners count; the experiment name and parameters are among them.
  while (true) {
    line = lines.expect();
    if (line.rfind("Experiment ", 0) == 0) e.name = line.substr(11);
    if (line == "<<<|") {
      while (lines.expect() != "|>>>") {
      }
      continue;
    }
    if (line.size() > 22 && line.find(" experiment properties") != std::string::npos) {
      const long n = lines.count(line, "experiment properties");
      for (long i = 0; i < n; ++i) {
        const std::string p = lines.expect();
        const auto eq = p.find(" = ");
        if (eq == std::string::npos) lines.fail("expected 'name TYPE = value'");
        e.parameters[p.substr(0, eq)] = p.substr(eq + 3);
      }
      continue;
    }
    if (line.find(" planners") != std::string::npos && line.find("planners") == line.size() - 8) break;
  }
  const long planners = lines.count(line, "planners");
  for (long p = 0; p < planners; ++p) {
    LoggedPlanner planner;
    planner.name = lines.expect();
    const long common = lines.count(lines.expect(), "common properties");
    for (long i = 0; i < common; ++i) lines.expect();
    const long properties = lines.count(lines.expect(), "properties for each run");
    for (long i = 0; i < properties; ++i) planner.properties.push_back(lines.expect());
    const long runs = lines.count(lines.expect(), "runs");
    for (long r = 0; r < runs; ++r) planner.runs.push_back(splitRun(lines.expect()));
    // Optional progress data, then the planner's closing '.'.
    while ((line = lines.expect()) != ".") {
    }
    e.planners.push_back(std::move(planner));
  }
  return e;
}

std::string plannerName(const std::string& logged) {
  for (const char* prefix : {"geometric_", "control_"}) {
    const std::string p(prefix);
    if (logged.rfind(p, 0) == 0) return logged.substr(p.size());
  }
  return logged;
}

}  // namespace e2coop::omplx

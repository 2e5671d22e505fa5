#pragma once
// Reads back the OMPL benchmark logs e2coop writes (the format of
// ompl::tools::Benchmark::saveResultsToStream), for summary.csv and the printed tables.

#include <map>
#include <string>
#include <vector>

namespace e2coop::omplx {

struct LoggedPlanner {
  std::string name;  ///< as OMPL writes it ("geometric_E2Coop")
  std::vector<std::string> properties;  ///< "turning_energy REAL", ...
  std::vector<std::vector<std::string>> runs;  ///< one value per property ("" when absent)

  /// The numeric values of `property` over the runs (empty values skipped).
  std::vector<double> values(const std::string& property) const;
};

struct LoggedExperiment {
  std::string name;
  std::map<std::string, std::string> parameters;  ///< experiment parameters, "name TYPE" -> value
  std::vector<LoggedPlanner> planners;
};

/// Throws std::runtime_error naming the file and line when the text is not such a log.
LoggedExperiment parseBenchmarkLog(const std::string& text, const std::string& file);

/// The planner's configured name ("E2Coop" for "geometric_E2Coop").
std::string plannerName(const std::string& logged);

}  // namespace e2coop::omplx

#pragma once
// Output files of a flight, each written to a temporary name and renamed, so that an interrupted
// run never leaves a half-written file.

#include <string>

#include "e2coop/simulator.hpp"

namespace e2coop::cli {

/// Writes `content` to `path` atomically (temporary file in the same directory, then rename).
void writeFileAtomically(const std::string& path, const std::string& content);

/// DIR/metrics.json, DIR/trajectory.csv, DIR/obstacles.csv (DIR is created if missing).
void writeFlight(const std::string& dir, const Flight& flight);

std::string trajectoryCsv(const Flight& flight);
std::string obstaclesCsv(const Flight& flight);
/// The short human summary printed by `e2coop run`.
std::string summary(const Flight& flight, const Scenario& scenario);

}  // namespace e2coop::cli

#pragma once
// Output files of a flight, each written to a temporary name and renamed, so that an interrupted
// run never leaves a half-written file.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "e2coop/field.hpp"
#include "e2coop/files.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop::cli {

using e2coop::writeFileAtomically;

/// trajectory.csv and obstacles.csv; a 3-D flight's (`three_d`) add z (and climb_rate) columns.
std::string trajectoryCsv(const Flight& flight, bool three_d = false);
std::string obstaclesCsv(const Flight& flight, bool three_d = false);
/// The environment field around the swarm at one moment of a flight, for figures.
struct FieldSnapshot {
  double t = 0.0;
  EnvironmentField field;
  std::vector<UavState> members;
  std::vector<ObstacleState> obstacles;
  double d_obs = 0.0;
};

/// The field of the swarm's current state as the planner itself builds it (LocalPlanner::fieldAt:
/// for E2Coop the field of its next step, every field parameter included). A planner that plans in
/// no field gets the field of the default FieldParams, for comparison. Obstacles are those in the
/// swarm's view.
FieldSnapshot fieldSnapshot(const Simulator& simulator, const Scenario& scenario,
                            const LocalPlanner& planner);
/// DIR/field_<t>.csv (x,y,phi on a grid around the swarm) and DIR/field_<t>.json (the moment:
/// t, virtual leader, members, obstacles, d_obs).
void writeFieldSnapshot(const std::string& dir, const FieldSnapshot& snapshot);
/// The (path, content) of those two files.
std::vector<std::pair<std::string, std::string>> fieldSnapshotFiles(const std::string& dir,
                                                                    const FieldSnapshot& snapshot);

/// A flight's files in DIR (an existing directory), the samples streamed into trajectory.csv and
/// obstacles.csv as the simulator makes them (Simulator::streamSamplesTo), so that a long flight
/// needs no memory for them: nothing appears in DIR until commit(), and then metrics.json,
/// trajectory.csv, obstacles.csv and the field files of `snapshots` all together or none
/// (commitTogether). Destroyed uncommitted, it leaves nothing behind. Errors throw OutputError.
class FlightFiles : public SampleSink {
 public:
  /// `three_d`: a 3-D flight's files (trajectoryCsv).
  explicit FlightFiles(const std::string& dir, bool three_d = false);
  ~FlightFiles() override;
  void trajectory(const TrajectorySample& sample) override;
  void obstacle(const ObstacleSample& sample) override;
  /// Adds the samples still kept in `flight` (if it was not streamed) and commits every file,
  /// with `extra` (file names in DIR and their content) among them.
  void commit(const Flight& flight, const std::vector<FieldSnapshot>& snapshots = {},
              const std::vector<std::pair<std::string, std::string>>& extra = {});

 private:
  std::string dir_, row_;
  bool three_d_ = false;
  std::unique_ptr<StagedFile> trajectory_, obstacles_;
};

/// DIR/metrics.json, DIR/trajectory.csv, DIR/obstacles.csv and the field files of `snapshots`
/// (DIR is created if missing), all together or none: FlightFiles of a flight kept in memory.
void writeFlight(const std::string& dir, const Flight& flight,
                 const std::vector<FieldSnapshot>& snapshots = {}, bool three_d = false);

/// The short human summary printed by `e2coop run`.
std::string summary(const Flight& flight, const Scenario& scenario);

}  // namespace e2coop::cli

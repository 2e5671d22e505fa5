#pragma once
// The flight viewer (issue 17): `run --out DIR` records, step by step, what a look at the flight
// needs (ViewerRecorder -> DIR/viewer.json, bounded in size however long the flight) and writes
// DIR/flight.html, one self-contained file (no network address; data, script and style inline)
// that `e2coop view DIR` rebuilds from viewer.json and metrics.json.
//
// viewer.json: {"format": 1, "scene": {...}, "t": [...], "members": [[x, y, heading, speed, mode]
// per member per frame], "obstacles": [[x, y] ...], "leader": [[x, y] or null per frame],
// "turning": [[J per member] per frame], "flight": [...], "closest_obstacle": [m per frame],
// "closest_member": [...], "events": [{"t", "x", "y", "kind", "who"}], a 3-D flight's "altitudes"
// and "obstacle_altitudes" ([m per member or obstacle] per frame; the scene then says "three_d",
// "floor" and "ceiling", null for none), "contours": [{"t", "levels":
// [{"level", "segments": [x0, y0, x1, y1, ...]}]}]}. Frames are every k-th step, k doubling as the
// flight goes on so that at most 2 x kMaxFrames are kept; contours are the planner's own field
// (LocalPlanner::fieldAt) on a grid round the swarm every contour period, for planners that plan
// in a field (E2Coop), and absent for the others.

#include <optional>
#include <string>
#include <vector>

#include "e2coop/field.hpp"
#include "e2coop/local_planner.hpp"
#include "e2coop/scenario.hpp"
#include "e2coop/simulator.hpp"

namespace e2coop::cli {

class ViewerRecorder {
 public:
  /// Frames kept at most (the series are decimated to between this and twice this many).
  static constexpr std::size_t kMaxFrames = 600;
  /// Field snapshots kept at most; the period is the flight's max_time over this (>= 1 s).
  static constexpr std::size_t kMaxContours = 60;

  ViewerRecorder(const Scenario& scenario, const std::string& planner_name,
                 const std::string& planner_type, const LocalPlanner& planner);
  /// The state after a step (and once before the first).
  void record(const Simulator& simulator);
  /// viewer.json.
  std::string json() const;

 private:
  struct Frame {
    double t = 0.0;
    std::vector<double> members;    ///< x, y, heading, speed, mode per member
    std::vector<double> obstacles;  ///< x, y per obstacle
    std::vector<double> turning, flight;
    double closest_obstacle = 0.0, closest_member = 0.0;
    /// 3-D scenarios: each member's and each obstacle's altitude (empty in 2-D).
    std::vector<double> altitudes, obstacle_altitudes;
  };
  struct Event {
    double t;
    Vec2 at;
    std::string kind, who;
  };
  struct Contours {
    double t;
    std::vector<std::pair<double, std::vector<float>>> levels;  ///< level, segments
  };
  void contours(const Simulator& simulator);

  const Scenario& scenario_;
  std::string planner_name_, planner_type_;
  const LocalPlanner& planner_;
  std::vector<Frame> frames_;
  std::size_t stride_ = 1, steps_ = 0;
  std::vector<Event> events_;
  std::vector<char> inside_obstacle_, inside_member_;  ///< per pair: in a violation now
  std::vector<Contours> contours_;
  std::vector<Vec2> leaders_;   ///< the field's virtual leader at each contour snapshot
  std::optional<Frame> last_;   ///< the latest state, kept or not
  double contour_period_ = 1.0, next_contour_ = 0.0;
};

/// DIR/flight.html's content from DIR/viewer.json and DIR/metrics.json. Throws InputError naming
/// the file when one is missing or not what `run --out` writes.
std::string flightHtml(const std::string& dir);
/// The same from the two files' content (`run --out` writes all of them together).
std::string flightHtmlFrom(const std::string& viewer_json, const std::string& metrics_json);

/// A bench's report.html from its summary.csv (named `title`): the plots and the savings table
/// (viewer_page.hpp, kReportPage), self-contained like flight.html.
/// `flights`: the "POINT_PLANNER" views in flights/ the report links to, one per point and planner.
std::string benchReportHtml(const std::string& title, const std::string& summary_csv,
                            const std::vector<std::string>& flights = {});

/// `e2coop view DIR`: (re)writes DIR/flight.html. Returns the exit status.
int viewCommand(const std::vector<std::string>& args);

}  // namespace e2coop::cli

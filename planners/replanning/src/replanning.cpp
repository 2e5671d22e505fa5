#include "e2coop/planners/replanning.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include <ompl/base/GenericParam.h>
#include <ompl/util/Console.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/cforest/CForest.h>
#include <ompl/geometric/planners/rrt/pRRT.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/LazyLBTRRT.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>

#include "e2coop/arc.hpp"
#include "e2coop/energy.hpp"
#include "e2coop/planners/energy_objective.hpp"

namespace e2coop {
namespace ob = ompl::base;
namespace og = ompl::geometric;

// =================================================================================================
// The planners
// =================================================================================================
namespace {

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

template <class P>
Factory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

/// The planners that work in the closed loop, in the order they are listed. Tried and left out
/// (obstacle_in_front, v_obs = 5, Dubins window, 5 ms budget):
///  - FMT, BFMT: one-batch planners for metric spaces; the Dubins distance is asymmetric. FMT found
///    no path in any solve (every member flew the nominal arc into the obstacle), BFMT raised
///    errors from BFMT.cpp and, before the Dubins guard, OMPL's Dubins assertion.
///  - LBTRRT: aborted on an assertion of its DynamicSSSP (Debian keeps OMPL's asserts on).
///  - AITstar: its reverse search assumes symmetric motions; in the Dubins space 5 solves failed
///    and 31 needed relaxing, 2 m from the obstacle (worse than every planner listed).
///  - BiTRRT: its transition test rejected almost every motion under the energy cost (76 of 82
///    solves failed, one collision).
///  - LazyPRM: 64 of 84 solves failed within the budget (a lazy roadmap without a goal bias).
///  - SPARS, SPARStwo: roadmap spanners that never returned a path within the budget (43 ms per
///    plan, one collision): they are multi-query planners and receding horizon has no queries to
///    share.
const std::vector<std::pair<std::string, Factory>>& factories() {
  static const std::vector<std::pair<std::string, Factory>> list = {
      {"RRTConnect", make<og::RRTConnect>()},
      {"RRT", make<og::RRT>()},
      {"RRTstar", make<og::RRTstar>()},
      {"InformedRRTstar", make<og::InformedRRTstar>()},
      {"BITstar", make<og::BITstar>()},
      {"PRM", make<og::PRM>()},
      {"PRMstar", make<og::PRMstar>()},
      {"LazyPRMstar", make<og::LazyPRMstar>()},
      {"SORRTstar", make<og::SORRTstar>()},
      {"RRTsharp", make<og::RRTsharp>()},
      {"RRTXstatic", make<og::RRTXstatic>()},
      {"TRRT", make<og::TRRT>()},
      {"LazyRRT", make<og::LazyRRT>()},
      {"SST", make<og::SST>()},
      {"ABITstar", make<og::ABITstar>()},
      {"KPIECE1", make<og::KPIECE1>()},
      {"BKPIECE1", make<og::BKPIECE1>()},
      {"LBKPIECE1", make<og::LBKPIECE1>()},
      {"EST", make<og::EST>()},
      {"BiEST", make<og::BiEST>()},
      {"ProjEST", make<og::ProjEST>()},
      {"SBL", make<og::SBL>()},
      {"STRIDE", make<og::STRIDE>()},
      {"PDST", make<og::PDST>()},
  };
  return list;
}

/// OMPL's other geometric planners that need nothing but the space information (but pSBL): left out of the
/// closed loop (above, for those tried), they plan ordinary OMPL problems (the "ompl/<Name>" types
/// with Replanning::flies() false).
const std::vector<std::pair<std::string, Factory>>& ordinaryOnlyFactories() {
  static const std::vector<std::pair<std::string, Factory>> list = {
      {"FMT", make<og::FMT>()},           {"BFMT", make<og::BFMT>()},
      {"AITstar", make<og::AITstar>()},   {"LBTRRT", make<og::LBTRRT>()},
      {"LazyLBTRRT", make<og::LazyLBTRRT>()}, {"BiTRRT", make<og::BiTRRT>()},
      {"LazyPRM", make<og::LazyPRM>()},   {"SPARS", make<og::SPARS>()},
      {"SPARStwo", make<og::SPARStwo>()}, {"RLRT", make<og::RLRT>()},
      {"BiRLRT", make<og::BiRLRT>()},     {"pRRT", make<og::pRRT>()},
      {"CForest", make<og::CForest>()},
      // Not pSBL: on OMPL's disc problem it aborts on an Eigen assertion (projection resize) in
      // OMPL 1.5.2 as Debian builds it (asserts on).
  };
  return list;
}

const std::vector<std::string> kOptimising = {"RRTstar",   "InformedRRTstar", "BITstar",
                                              "ABITstar",  "PRMstar",         "LazyPRMstar",
                                              "SORRTstar", "RRTsharp",        "RRTXstatic",
                                              "SST"};

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

ob::PlannerPtr makeOmplPlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  for (const auto& [n, f] : factories())
    if (n == name) return f(si);
  for (const auto& [n, f] : ordinaryOnlyFactories())
    if (n == name) return f(si);
  throw std::invalid_argument("unsupported OMPL planner '" + name + "'; supported: " +
                              joinNames(Replanning::supportedPlanners()));
}

const std::vector<std::string>& Replanning::supportedPlanners() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : factories()) v.push_back(f.first);
    return v;
  }();
  return names;
}

const std::vector<std::string>& Replanning::ordinaryOnlyPlanners() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : ordinaryOnlyFactories()) v.push_back(f.first);
    return v;
  }();
  return names;
}

bool Replanning::isOptimising(const std::string& name) {
  return std::find(kOptimising.begin(), kOptimising.end(), name) != kOptimising.end();
}

// =================================================================================================
// Parameters
// =================================================================================================
const ParamTable<ReplanningParams>& Replanning::parameters() {
  using P = ReplanningParams;
  static const ParamTable<P> table =
      ParamTable<P>()
          .add("time_budget_ms", &P::time_budget_ms, 5.0, 0.1, 10000.0,
               "ms: wall-clock budget of one OMPL solve (one member, one step)")
          .add("iteration_budget", &P::iteration_budget, 0, 0, 1000000000,
               "stop a solve after this many termination checks as well (0: time only)")
          .add("replan_every", &P::replan_every, 1, 1, 1000,
               "k: replan every k steps, following the last plan in between (earlier if invalid)")
          .add("horizon", &P::horizon, 40.0, 5.0, 1000.0,
               "m: distance from the member to its local goal")
          .add("window_factor", &P::window_factor, 1.5, 1.05, 10.0,
               "the planning window is a square of half-side window_factor * horizon")
          .add("goal_tolerance", &P::goal_tolerance, 4.0, 0.1, 100.0,
               "m: radius of the goal region (any heading)")
          .add("state_space", &P::state_space, 1, 0, 1,
               "1: Dubins curves of radius 1/max_curvature; 0: SE2 with straight segments")
          .add("max_curvature", &P::max_curvature, 0.1, 0.0, 10.0,
               "1/m: curvature bound of the flown arcs and the Dubins radius' inverse "
               "(0: the vehicle's, g tan(max bank) / v_s^2)")
          .add("max_heading_jump_deg", &P::max_heading_jump_deg, 15.0, 0.0, 90.0,
               "deg: largest heading jump at the start of a flown arc")
          .add("lookahead_steps", &P::lookahead_steps, 1.0, 0.5, 50.0,
               "the followed point is this many step lengths along the plan ahead of the member")
          .add("obstacle_model", &P::obstacle_model, 2, 0, 2,
               "obstacle motion over prediction_time: 0 inflated disc, 1 swept capsule, "
               "2 time-indexed disc (t = distance / speed)")
          .add("prediction_time", &P::prediction_time, 2.0, 0.0, 60.0,
               "s: t_h, how far ahead obstacle motion is accounted for (models 0 and 1)")
          .add("time_stretch", &P::time_stretch, 1.25, 1.0, 10.0,
               "model 2: the obstacle's disc is swept from t(q) to time_stretch * t(q) (paths "
               "are longer than the chord the arrival time t(q) = |q - p0| / v assumes)")
          .add("relax_levels", &P::relax_levels, 3, 0, 3,
               "after a failed solve, retry with the obstacles' d_obs scaled by 0.6, 0.3, 0 "
               "(bodies + collision_margin only): this many retries")
          .add("collision_margin", &P::collision_margin, 1.0, 0.0, 100.0,
               "m: kept beyond the bodies' radii at the last relaxation level")
          .add("obstacle_margin", &P::obstacle_margin, 0.0, 0.0, 1000.0,
               "m: added to d_obs for the obstacles' discs")
          .add("member_margin", &P::member_margin, 0.5, 0.0, 1000.0,
               "m: added to d_v2v for the other members' discs")
          .add("static_margin", &P::static_margin, 1.0, 0.0, 1000.0,
               "m: clearance kept from static obstacles (beyond the UAV's radius)")
          .add("check_resolution", &P::check_resolution, 0.5, 0.01, 100.0,
               "m: spacing of the validity checks along a motion")
          .add("objective", &P::objective, 1, 0, 1,
               "optimising planners minimise 1: the EnergyObjective, 0: path length")
          .add("length_weight", &P::length_weight, -1.0, -1.0, 1.0e6,
               "J/m: the EnergyObjective's length term (negative: straight-flight energy per m)")
          .add("vehicle_preset", &P::vehicle_preset, 1, 0,
               int(vehiclePresets().size()) - 1,
               "energy-model preset of the objective, index into vehiclePresets() (1: "
               "quad_industrial; the planning context does not carry the scenario's vehicle)")
          .add("simplify", &P::simplify, 1, 0, 2,
               "simplify solutions: 0 never, 1 of non-optimising planners, 2 always")
          .add("accept_approximate", &P::accept_approximate, 1, 0, 1,
               "1: follow approximate solutions (valid, ending short of the goal) too");
  return table;
}

// =================================================================================================
// Validity against a snapshot
// =================================================================================================
namespace {

double segmentDistance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (q - (a + t * ab)).norm();
}

/// A forbidden region: a capsule a-b of radius r (a disc when a == b), or, when `timed`, the
/// capsule of radius r from a + v t to a + v stretch t, with t = |q - origin| / speed.
struct Region {
  Vec2 a{0, 0}, b{0, 0}, v{0, 0};
  double r = 0.0;
  bool timed = false;
  double stretch = 1.0;
};

class SnapshotValidityChecker final : public ob::StateValidityChecker {
 public:
  explicit SnapshotValidityChecker(const ob::SpaceInformationPtr& si)
      : ob::StateValidityChecker(si) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }

  // The snapshot, in world coordinates; states are in the frame translated to `origin`.
  Vec2 origin{0, 0};
  double speed = 10.0;
  std::vector<Region> regions;
  const StaticWorldQuery* world = nullptr;
  double static_radius = 0.3, static_margin = 1.0;

  double worldClearance(const Vec2& q) const {
    double c = std::numeric_limits<double>::infinity();
    for (const Region& g : regions) c = std::min(c, distance(g, q) - g.r);
    if (world != nullptr && world->hasStaticObstacles())
      c = std::min(c, world->staticClearance(q, static_radius) - static_margin);
    return c;
  }
  double distance(const Region& g, const Vec2& q) const {
    if (g.timed) {
      const double t = (q - origin).norm() / std::max(speed, 1e-6);
      return segmentDistance(q, g.a + g.v * t, g.a + g.v * (g.stretch * t));
    }
    return segmentDistance(q, g.a, g.b);
  }
  Vec2 toWorld(const ob::State* s) const {
    const auto* st = s->as<ob::SE2StateSpace::StateType>();
    return origin + Vec2(st->getX(), st->getY());
  }

  bool isValid(const ob::State* s) const override { return worldClearance(toWorld(s)) > 0.0; }
  double clearance(const ob::State* s) const override { return worldClearance(toWorld(s)); }
};

/// State sampler of the window with its own seeded RNG (OMPL's default samplers take their seeds
/// from the process-wide sequence).
class WindowSampler final : public ob::StateSampler {
 public:
  WindowSampler(const ob::StateSpace* space, double half, std::uint_fast32_t seed)
      : ob::StateSampler(space), half_(half) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    set(s, rng_.uniformReal(-half_, half_), rng_.uniformReal(-half_, half_),
        rng_.uniformReal(-M_PI, M_PI));
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double d) override {
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    set(s, n->getX() + rng_.uniformReal(-d, d), n->getY() + rng_.uniformReal(-d, d),
        n->getYaw() + rng_.uniformReal(-d, d));
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double sd) override {
    const auto* n = mean->as<ob::SE2StateSpace::StateType>();
    set(s, rng_.gaussian(n->getX(), sd), rng_.gaussian(n->getY(), sd),
        rng_.gaussian(n->getYaw(), sd));
  }

 private:
  void set(ob::State* s, double x, double y, double yaw) {
    auto* st = s->as<ob::SE2StateSpace::StateType>();
    st->setXY(std::clamp(x, -half_, half_), std::clamp(y, -half_, half_));
    st->setYaw(wrapAngle(yaw));
  }
  double half_;
};

std::uint_fast32_t seed32(std::uint64_t v) {
  return static_cast<std::uint_fast32_t>(v & 0xffffffffu);
}

}  // namespace

// =================================================================================================
// The core
// =================================================================================================
struct Replanning::Member {
  ob::StateSpacePtr space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<SnapshotValidityChecker> checker;
  ob::OptimizationObjectivePtr objective;
  Rng rng;
  std::shared_ptr<std::atomic<std::uint64_t>> sampler_seed;  ///< next sampler's seed
  // The plan being followed, world coordinates, with cumulative arc length.
  std::vector<Vec2> plan;
  std::vector<double> s;
  std::size_t progress = 0;
  int since_plan = 0;
  int level = 0;  ///< relaxation level the plan was found at
  bool have_plan = false;
};

namespace {

/// Parses OMPL range suggestions "min:max", "min:step:max" and "0,1" (bool).
bool parseRange(const std::string& text, double& lo, double& hi) {
  if (text == "0,1") {
    lo = 0;
    hi = 1;
    return true;
  }
  std::vector<double> parts;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(':', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    char* stop = nullptr;
    const double v = std::strtod(item.c_str(), &stop);
    if (item.empty() || stop == nullptr || *stop != '\0' || !std::isfinite(v)) return false;
    parts.push_back(v);
    begin = end + 1;
  }
  if (parts.size() != 2 && parts.size() != 3) return false;
  lo = parts.front();
  hi = parts.back();
  return lo <= hi;
}

bool parseNumber(const std::string& text, double& v) {
  if (text == "true") v = 1;
  else if (text == "false") v = 0;
  else {
    char* stop = nullptr;
    v = std::strtod(text.c_str(), &stop);
    if (text.empty() || stop == nullptr || *stop != '\0' || !std::isfinite(v)) return false;
  }
  return true;
}

template <class T>
bool isType(const ob::GenericParam& p) {
  return dynamic_cast<const ob::SpecificParam<T>*>(&p) != nullptr;
}

bool isIntegerParam(const ob::GenericParam& p) {
  return isType<bool>(p) || isType<int>(p) || isType<unsigned int>(p) || isType<long>(p) ||
         isType<unsigned long>(p) || isType<long long>(p) || isType<unsigned long long>(p) ||
         isType<short>(p) || isType<unsigned short>(p) || isType<char>(p);
}

bool isNumericParam(const ob::GenericParam& p) {
  return isIntegerParam(p) || isType<double>(p) || isType<float>(p) || isType<long double>(p);
}

std::string formatOmpl(const ParamSpec& spec, double value) {
  if (spec.integer) return std::to_string(std::llround(value));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

ob::StateSpacePtr makeSpace(int state_space, double radius, double half) {
  ob::StateSpacePtr space;
  if (state_space == 1) space = std::make_shared<SafeDubinsStateSpace>(radius);
  else space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(-half);
  bounds.setHigh(half);
  space->as<ob::SE2StateSpace>()->setBounds(bounds);
  return space;
}

double curvatureBound(const ReplanningParams& p, double cruise) {
  if (p.max_curvature > 0.0) return p.max_curvature;
  const auto& vehicle = vehiclePresets()[std::size_t(p.vehicle_preset)];
  return EnergyModel::kGravity * std::tan(vehicle.max_bank_deg * M_PI / 180.0) /
         (cruise * cruise);
}

}  // namespace

Replanning::Replanning(std::string ompl_planner)
    : name_(std::move(ompl_planner)), params_(parameters().defaults()) {
  const auto& names = supportedPlanners();
  const auto& ordinary = ordinaryOnlyPlanners();
  flies_ = std::find(names.begin(), names.end(), name_) != names.end();
  if (!flies_ && std::find(ordinary.begin(), ordinary.end(), name_) == ordinary.end()) {
    throw std::invalid_argument("unsupported OMPL planner '" + name_ + "'; supported: " +
                                joinNames(names) + "; on ordinary OMPL problems also " +
                                joinNames(ordinary));
  }
  // Enumerate the planner's ParamSet on a probe space. Reading a value calls the planner's getter,
  // and OMPL 1.5's BITstar warns from the getters of its two options that no longer do anything:
  // the probe's own reads say nothing (the level is put back after them).
  auto si = std::make_shared<ob::SpaceInformation>(makeSpace(1, 10.0, 60.0));
  const ob::PlannerPtr probe = makeOmplPlanner(name_, si);
  std::vector<std::pair<std::string, std::string>> read;
  {
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    for (const auto& [pname, param] : probe->params().getParams())
      read.emplace_back(pname, isNumericParam(*param) ? param->getValue() : std::string());
    ompl::msg::setLogLevel(level);
  }
  for (const auto& [pname, text] : read) {
    const ob::GenericParamPtr& param = probe->params().getParams().at(pname);
    double value = 0.0;
    if (text.empty() || !parseNumber(text, value)) continue;
    ParamSpec spec;
    spec.name = pname;
    spec.integer = isIntegerParam(*param);
    spec.default_value = value;
    double lo = 0, hi = 0;
    if (parseRange(param->getRangeSuggestion(), lo, hi)) {
      spec.min = std::min(lo, value);
      spec.max = std::max(hi, value);
    } else {
      spec.min = -1e9;
      spec.max = 1e9;
    }
    spec.meaning = "OMPL " + name_ + " parameter (suggested range '" +
                   param->getRangeSuggestion() + "')";
    if (parameters().has(pname)) {
      throw std::logic_error("OMPL parameter '" + pname + "' of " + name_ +
                             " clashes with a replanning parameter");
    }
    ompl_specs_.push_back(spec);
  }
  ompl_values_.resize(ompl_specs_.size());
  ompl_set_.assign(ompl_specs_.size(), false);
  for (std::size_t k = 0; k < ompl_specs_.size(); ++k)
    ompl_values_[k] = ompl_specs_[k].default_value;
}

Replanning::~Replanning() = default;
Replanning::Replanning(Replanning&&) noexcept = default;
Replanning& Replanning::operator=(Replanning&&) noexcept = default;

void Replanning::configure(const Params& params) { params_ = params; }

bool Replanning::hasOmplParam(const std::string& name) const {
  for (const auto& s : ompl_specs_)
    if (s.name == name) return true;
  return false;
}

void Replanning::setOmplParam(const std::string& name, double value) {
  for (std::size_t k = 0; k < ompl_specs_.size(); ++k) {
    if (ompl_specs_[k].name != name) continue;
    checkParamValue(ompl_specs_[k], value);
    ompl_values_[k] = value;
    ompl_set_[k] = true;
    return;
  }
  throw std::invalid_argument("unknown OMPL parameter '" + name + "' of " + name_);
}

void Replanning::applyOmplParams(ob::Planner& planner) const {
  for (std::size_t k = 0; k < ompl_specs_.size(); ++k)
    if (ompl_set_[k])
      planner.params().setParam(ompl_specs_[k].name, formatOmpl(ompl_specs_[k], ompl_values_[k]));
}

double Replanning::getOmplParam(const std::string& name) const {
  for (std::size_t k = 0; k < ompl_specs_.size(); ++k)
    if (ompl_specs_[k].name == name) return ompl_values_[k];
  throw std::invalid_argument("unknown OMPL parameter '" + name + "' of " + name_);
}

const std::vector<Vec2>& Replanning::lastPlan(std::size_t i) const {
  static const std::vector<Vec2> none;
  return i < members_.size() && members_[i]->have_plan ? members_[i]->plan : none;
}

void Replanning::reset(const PlanningContext& context, std::uint64_t seed) {
  if (!flies_)
    throw std::logic_error("OMPL's " + name_ + " is not flown in the swarm's closed loop (left out: "
                           "see replanning.cpp); it plans ordinary OMPL problems");
  context_ = context;
  seed_ = seed;
  stats_ = {};
  members_.clear();
  const double kappa = curvatureBound(params_, context.cruise_speed);
  const double half = params_.window_factor * params_.horizon;
  const auto& vehicle = vehiclePresets()[std::size_t(params_.vehicle_preset)];
  for (std::size_t i = 0; i < context.formation_offsets.size(); ++i) {
    auto m = std::make_unique<Member>();
    m->rng.reseed(Rng::derive(seed, i));
    m->sampler_seed = std::make_shared<std::atomic<std::uint64_t>>(0);
    m->space = makeSpace(params_.state_space, 1.0 / kappa, half);
    auto counter = m->sampler_seed;
    m->space->setStateSamplerAllocator([half, counter](const ob::StateSpace* space) {
      return std::make_shared<WindowSampler>(space, half, seed32(counter->fetch_add(1)));
    });
    m->si = std::make_shared<ob::SpaceInformation>(m->space);
    m->checker = std::make_shared<SnapshotValidityChecker>(m->si);
    m->si->setStateValidityChecker(m->checker);
    if (params_.state_space == 1)
      m->si->setMotionValidator(std::make_shared<ob::DubinsMotionValidator>(m->si));
    m->si->setStateValidityCheckingResolution(
        std::min(0.5, params_.check_resolution / m->space->getMaximumExtent()));
    m->si->setup();
    if (params_.objective == 1) {
      m->objective = std::make_shared<EnergyObjective>(m->si, vehicle, context.cruise_speed,
                                                       params_.length_weight);
    } else {
      m->objective = std::make_shared<ob::PathLengthOptimizationObjective>(m->si);
    }
    members_.push_back(std::move(m));
  }
}

namespace {

/// d_obs scale of the relaxation levels (0: bodies + collision_margin only).
constexpr double kRelaxScale[4] = {1.0, 0.6, 0.3, 0.0};

/// The snapshot member i plans against (world coordinates), with the shrink rule for regions that
/// already contain the member. Returns whether some region had to be shrunk.
bool buildSnapshot(SnapshotValidityChecker& c, std::size_t i, const SwarmView& view,
                   const PlanningContext& ctx, const ReplanningParams& p, int level) {
  const UavState& me = view.members[i];
  c.origin = me.position;
  c.speed = me.speed > 0.0 ? me.speed : ctx.cruise_speed;
  c.world = ctx.world;
  c.static_radius = ctx.uav_radius;
  c.static_margin = p.static_margin;
  c.regions.clear();
  const double th = p.prediction_time;
  for (const ObstacleState& o : view.obstacles) {
    Region g;
    g.r = std::max(kRelaxScale[level] * (ctx.d_obs + p.obstacle_margin),
                   o.radius + ctx.uav_radius + p.collision_margin);
    g.a = g.b = o.position;
    switch (p.obstacle_model) {
      case 0: g.r += o.velocity.norm() * th; break;
      case 1: g.b = o.position + o.velocity * th; break;
      default: g.timed = true; g.v = o.velocity; g.stretch = p.time_stretch; break;
    }
    c.regions.push_back(g);
  }
  for (std::size_t j = 0; j < view.members.size(); ++j) {
    if (j == i) continue;
    Region g;
    g.a = g.b = view.members[j].position;
    g.r = ctx.d_v2v + p.member_margin;
    c.regions.push_back(g);
  }
  bool shrunk = false;
  for (Region& g : c.regions) {
    const double d0 = g.timed ? (me.position - g.a).norm() : segmentDistance(me.position, g.a, g.b);
    if (d0 - 0.05 < g.r) {
      g.r = std::max(0.0, d0 - 0.05);
      shrunk = true;
    }
  }
  if (c.world != nullptr && c.world->hasStaticObstacles()) {
    const double s0 = c.world->staticClearance(me.position, c.static_radius);
    if (s0 - 0.05 < c.static_margin) {
      c.static_margin = std::min(c.static_margin, s0 - 0.05);
      shrunk = true;
    }
  }
  return shrunk;
}

Vec2 unitOr(const Vec2& v, const Vec2& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Vec2(v / n) : fallback;
}

Vec2 rotate(const Vec2& v, double a) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()};
}

}  // namespace

bool Replanning::solve(std::size_t i, const SwarmView& view) {
  ++stats_.plans;
  for (int level = 0; level <= params_.relax_levels; ++level) {
    const bool shrunk = buildSnapshot(*members_[i]->checker, i, view, context_, params_, level);
    if (level == 0 && shrunk) ++stats_.start_inside;
    if (attempt(i, view)) {
      members_[i]->level = level;
      if (level > 0) ++stats_.relaxed;
      return true;
    }
  }
  ++stats_.failures;
  return false;
}

bool Replanning::attempt(std::size_t i, const SwarmView& view) {
  Member& m = *members_[i];
  SnapshotValidityChecker& c = *m.checker;
  const UavState& me = view.members[i];
  const Vec2 p = me.position;
  const double step = std::max(me.speed, 1e-3) * context_.time_step;

  // The local goal.
  Vec2 centre = Vec2::Zero();
  for (const auto& u : view.members) centre += u.position;
  centre /= double(view.members.size());
  const Vec2 heading_dir(std::cos(me.heading), std::sin(me.heading));
  const Vec2 travel = unitOr(context_.destination - centre, heading_dir);
  const Vec2 offset = i < context_.formation_offsets.size() ? context_.formation_offsets[i]
                                                            : Vec2(Vec2::Zero());
  const Vec2 target = centre + offset + travel * params_.horizon;
  const Vec2 e = arcEnd(view.nominal[i]);
  Vec2 goal = e + unitOr(target - e, travel) * std::max(0.0, params_.horizon - (e - p).norm());
  const Vec2 final_slot = context_.destination + offset;
  if ((final_slot - p).norm() < params_.horizon) goal = final_slot;
  if (!(c.worldClearance(goal) > 0.0)) {
    bool found = false;
    for (int k = 1; k <= 12 && !found; ++k) {
      for (double sign : {1.0, -1.0}) {
        const Vec2 g = p + rotate(goal - p, sign * k * 10.0 * M_PI / 180.0);
        if (c.worldClearance(g) > 0.0) {
          goal = g;
          found = true;
          break;
        }
      }
    }
    if (found) ++stats_.goal_moved;
  }
  const Vec2 gl = goal - p;  // local frame

  auto pdef = std::make_shared<ob::ProblemDefinition>(m.si);
  ob::ScopedState<ob::SE2StateSpace> start(m.space);
  start->setXY(0.0, 0.0);
  start->setYaw(wrapAngle(me.heading));
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<PlanarGoal>(m.si, gl.x(), gl.y(), params_.goal_tolerance,
                                             std::atan2(gl.y(), gl.x()), M_PI / 4,
                                             seed32(m.rng.next())));
  pdef->setOptimizationObjective(m.objective);
  m.sampler_seed->store(m.rng.next());

  const ob::PlannerPtr planner = makeOmplPlanner(name_, m.si);
  applyOmplParams(*planner);
  planner->setProblemDefinition(pdef);
  planner->setup();
  ob::PlannerTerminationCondition ptc =
      ob::timedPlannerTerminationCondition(params_.time_budget_ms * 1e-3);
  // Must outlive the solve: the condition it converts to refers to it.
  ob::IterationTerminationCondition iterations(unsigned(std::max(1, params_.iteration_budget)));
  if (params_.iteration_budget > 0) ptc = ob::plannerOrTerminationCondition(ptc, iterations);
  const ob::PlannerStatus status = planner->solve(ptc);
  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  const bool approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
  if ((!exact && !(approximate && params_.accept_approximate == 1)) || !pdef->hasSolution())
    return false;
  auto path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  if (path.getStateCount() < 2 || path.length() < step) return false;
  if (approximate) {
    const auto* last = path.getStates().back()->as<ob::SE2StateSpace::StateType>();
    // An approximate solution must make progress toward the goal.
    if ((Vec2(last->getX(), last->getY()) - gl).norm() > gl.norm() - step) return false;
  }
  if (params_.simplify == 2 || (params_.simplify == 1 && !isOptimising(name_))) {
    og::PathSimplifier simplifier(m.si, pdef->getGoal(), m.objective);
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
  }
  path.interpolate(std::max(2u, unsigned(std::ceil(path.length() / 0.25)) + 1u));
  m.plan.clear();
  m.s.clear();
  for (std::size_t k = 0; k < path.getStateCount(); ++k) {
    const Vec2 q = c.toWorld(path.getStates()[k]);
    m.s.push_back(m.plan.empty() ? 0.0 : m.s.back() + (q - m.plan.back()).norm());
    m.plan.push_back(q);
  }
  m.progress = 0;
  m.since_plan = 0;
  m.have_plan = true;
  ++(exact ? stats_.exact : stats_.approximate);
  return true;
}

Arc Replanning::follow(Member& m, const UavState& member) const {
  const double length = std::max(member.speed, 0.0) * context_.time_step;
  const double kmax = curvatureBound(params_, context_.cruise_speed);
  const double jmax = params_.max_heading_jump_deg * M_PI / 180.0;
  // Closest point of the plan from the current progress on (projection onto the segments).
  std::size_t best = m.progress;
  double best_d = std::numeric_limits<double>::infinity(), best_s = m.s[m.progress];
  for (std::size_t k = m.progress; k + 1 < m.plan.size(); ++k) {
    const Vec2 a = m.plan[k], b = m.plan[k + 1];
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((member.position - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (member.position - (a + t * ab)).norm();
    if (d < best_d) {
      best_d = d;
      best = k;
      best_s = m.s[k] + t * std::sqrt(len2);
    }
  }
  m.progress = best;
  // The point lookahead_steps * L further along.
  const double s_t = std::min(best_s + params_.lookahead_steps * length, m.s.back());
  std::size_t k = best;
  while (k + 1 < m.s.size() - 1 && m.s[k + 1] < s_t) ++k;
  const double seg = m.s[k + 1] - m.s[k];
  const double u = seg > 0 ? std::clamp((s_t - m.s[k]) / seg, 0.0, 1.0) : 1.0;
  const Vec2 target = m.plan[k] + u * (m.plan[k + 1] - m.plan[k]);

  const Vec2 chord = target - member.position;
  const double d = chord.norm();
  double jump = 0.0, kappa = 0.0;
  if (d > 1e-6) {
    const double alpha = wrapAngle(std::atan2(chord.y(), chord.x()) - member.heading);
    // The arc from the position with the start heading through the target has 2 sin(a) / d.
    const double reach = std::asin(std::min(1.0, kmax * d / 2.0));  // largest |a| kmax reaches
    if (std::fabs(alpha) > reach) {
      jump = std::clamp(alpha - std::copysign(reach, alpha), -jmax, jmax);
    }
    const double rest = alpha - jump;
    kappa = std::fabs(rest) >= M_PI / 2 ? std::copysign(kmax, rest)
                                         : std::clamp(2.0 * std::sin(rest) / d, -kmax, kmax);
  }
  return {member.position, wrapAngle(member.heading + jump), kappa, length};
}

void Replanning::plan(const SwarmView& view, std::vector<Arc>& arcs) {
  const std::size_t n = view.members.size();
  for (std::size_t i = 0; i < n && i < members_.size(); ++i) {
    Member& m = *members_[i];
    if (view.modes[i] != Mode::Avoiding) {
      m.have_plan = false;
      continue;
    }
    const UavState& me = view.members[i];
    const double step = std::max(me.speed, 1e-3) * context_.time_step;
    // Is the plan being followed still good?
    bool usable = m.have_plan;
    if (usable) {
      buildSnapshot(*m.checker, i, view, context_, params_, m.level);  // the plan's own level
      follow(m, me);  // updates the progress
      usable = m.s.back() - m.s[m.progress] >= step * (params_.lookahead_steps + 1.0);
      for (std::size_t k = m.progress; usable && k < m.plan.size(); ++k) {
        if (m.s[k] - m.s[m.progress] > params_.horizon) break;
        usable = m.checker->worldClearance(m.plan[k]) > 0.0;
      }
    }
    const bool due = !usable || ++m.since_plan >= params_.replan_every;
    if (due) {
      if (!solve(i, view)) {
        if (usable) {
          ++stats_.fallback_previous;
        } else {
          ++stats_.fallback_nominal;
          m.have_plan = false;
          continue;  // arcs[i] stays the nominal arc
        }
      }
    } else {
      ++stats_.followed;
    }
    arcs[i] = follow(m, me);
  }
}

// =================================================================================================
// The LocalPlanner adapter
// =================================================================================================
ReplanningPlanner::ReplanningPlanner(const std::string& ompl_planner)
    : params_(Replanning::parameters().defaults()),
      core_(ompl_planner),
      specs_(Replanning::parameters().specs()) {
  for (const auto& s : core_.omplParamSpecs()) specs_.push_back(s);
}

void ReplanningPlanner::setParam(const std::string& name, double value) {
  if (Replanning::parameters().has(name)) {
    Replanning::parameters().set(params_, name, value);
  } else if (core_.hasOmplParam(name)) {
    core_.setOmplParam(name, value);
  } else {
    std::vector<std::string> names;
    for (const auto& s : specs_) names.push_back(s.name);
    const std::string hint = nearestName(name, names);
    throw std::invalid_argument("unknown parameter '" + name + "' of ompl/" +
                                core_.omplPlanner() +
                                (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
}

double ReplanningPlanner::getParam(const std::string& name) const {
  if (Replanning::parameters().has(name)) return Replanning::parameters().get(params_, name);
  return core_.getOmplParam(name);
}

void ReplanningPlanner::reset(const PlanningContext& context, std::uint64_t seed) {
  core_.configure(params_);
  core_.reset(context, seed);
}

}  // namespace e2coop

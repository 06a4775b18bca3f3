#pragma once
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ffr {

/// The OMPL query made for every move (docs/planning.md).
struct PathPlannerSettings {
  std::string name = "rrtstar";  ///< rrtstar | prmstar | bitstar
  int iterations = 1500;         ///< planner iterations per query (deterministic termination)
  double range = 1.0;            ///< longest tree edge, where the planner has a "range" parameter
  double goal_bias = 0.1;        ///< probability of sampling the goal, where the planner has "goal_bias"
  std::uint64_t seed = 1;        ///< every query's random streams derive from it
  double time_limit = 60.0;      ///< CPU seconds for the whole ordering; then the plan is timed_out
  /// Further OMPL parameters by their declared names (planner->params()), e.g. rewire_factor.
  std::map<std::string, std::string> params;
};

/// Which modules move when and where they wait (docs/planning.md, "Ordering").
struct OrderingSettings {
  double park_spacing = 2.4;    ///< distance between parking spots: two parked modules leave a lane
  double park_clearance = 2.2;  ///< least distance from a parking spot to any start or target position
  double grid_cell = 0.05;      ///< cell of the free-space grid used for reachability and enclosure
};

/// Clearances and the speed law along every path (docs/planning.md, "Scheduling").
struct ScheduleSettings {
  double cruise_speed = 0.75;     ///< fraction of v_max: feedback needs head-room above the plan
  double arrival_speed = 0.25;    ///< fraction of v_max on the last stretch: contacts begin slowly
  double arrival_length = 0.8;    ///< length of that last stretch
  double static_margin = 0.15;    ///< extra clearance from standing modules a path is not touching
  double pair_margin = 0.3;       ///< extra clearance between two modules moving at once
  double check_dt = 0.025;        ///< time step of the separation check
  double start_step = 0.1;        ///< resolution of the start-time search
  double release_delay = 0.2;     ///< a parent leaves this long after its last child
  double latch_delay = 0.3;       ///< a child arrives this long after its target parent
};

/// The NLopt refinement of all trajectories together (docs/planning.md, "Refinement").
struct OptimizerSettings {
  std::string name = "nlopt";       ///< nlopt | none
  std::string algorithm = "LD_MMA"; ///< any NLopt algorithm name taking inequality constraints
  int maxeval = 200;
  int inner_maxeval = 10;           ///< MMA/CCSA inner iterations per step (NLopt's "inner_maxeval")
  /// Wall-clock safety net: MMA's dual subproblem can stall for minutes on the kinks of the
  /// separation constraints. Only when it fires (MAXTIME_REACHED) does the result depend on
  /// the machine's speed; the acceptance check applies either way.
  double max_seconds = 3.0;
  double xtol_rel = 1e-4;
  double sample_dt = 0.1;           ///< time grid of the separation constraints
  double ks_sharpness = 40.0;       ///< Kreisselmeier-Steinhauser aggregation of a pair's samples
};

/// Gains of the tracking controller.
struct TrackingSettings {
  double position_gain = 2.0;  ///< 1/s: velocity command per unit of position error
  double velocity_gain = 4.0;  ///< 1/s: force per unit of velocity error (times mass)
};

/// Every planner setting; each field is a key "section.field" of a JSON document.
struct PlanSettings {
  PathPlannerSettings planner;
  OrderingSettings ordering;
  ScheduleSettings schedule;
  OptimizerSettings optimizer;
  TrackingSettings tracking;
};

/// Throws Error naming the first bad setting: an unknown planner, optimiser or NLopt
/// algorithm, an OMPL parameter the planner does not declare or rejects, a value out of range.
void validate(const PlanSettings& settings);

void to_json(nlohmann::json& j, const PlanSettings& s);
/// Strict: unknown keys and wrongly typed values are errors naming the key.
void from_json(const nlohmann::json& j, PlanSettings& s);

/// The planner names accepted by planner.name.
std::vector<std::string> path_planner_names();

}  // namespace ffr

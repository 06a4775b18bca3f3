#pragma once
#include <memory>
#include <string>

#include "env/controller.hpp"
#include "env/settings.hpp"
#include "env/task.hpp"
#include "plan/ordering.hpp"
#include "plan/plan_settings.hpp"
#include "plan/trajectory.hpp"

namespace ffr {

enum class PlanStatus : std::uint8_t {
  solved,     ///< every module reaches its slot
  unsolved,   ///< the ordering got stuck; the schedule holds the moves found up to then
  timed_out,  ///< planner.time_limit ran out; the schedule holds the moves found up to then
};
std::string_view to_string(PlanStatus status);

/// What planning cost and produced.
struct PlanStats {
  double planning_cpu_seconds = 0;  ///< process CPU time of plan_task (single thread)
  int moves = 0;                    ///< legs, parking trips included
  int parked = 0;                   ///< modules that waited at a parking spot
  int path_queries = 0;             ///< OMPL queries, failed ones included
  double path_length = 0;           ///< total over all legs
  double makespan_scheduled = 0;    ///< after list scheduling, seconds
  double makespan_optimized = 0;    ///< after the refinement (= scheduled when it was kept)
  bool refinement_accepted = false; ///< NLopt's trajectories were accepted and are executed
  std::string refinement_outcome;   ///< NLopt's result and why it was kept or dropped
};

struct PlanResult {
  PlanStatus status = PlanStatus::unsolved;
  std::string reason;  ///< empty when solved
  std::shared_ptr<const Schedule> schedule;
  PlanStats stats;
};

/// The whole pipeline of SPEC §9 on the task's own assignment: ordering with one OMPL
/// query per move, list scheduling, NLopt refinement. Throws Error on bad settings; an
/// unsolvable or timed-out task is a result, never an exception or an endless retry.
PlanResult plan_task(const Task& task, const EnvSettings& env, const PlanSettings& settings);

/// The controller that executes a plan in an Env of the same task and settings.
std::unique_ptr<Controller> make_tracking_controller(const PlanResult& plan, const PlanSettings& settings);

}  // namespace ffr

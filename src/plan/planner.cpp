#include "plan/planner.hpp"

#include <ctime>

#include "plan/scheduler.hpp"
#include "plan/tracking_controller.hpp"
#include "plan/trajectory_optimizer.hpp"

namespace ffr {
namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::solved: return "solved";
    case PlanStatus::unsolved: return "unsolved";
    case PlanStatus::timed_out: return "timed_out";
  }
  return "unknown";
}

PlanResult plan_task(const Task& task, const EnvSettings& env, const PlanSettings& settings) {
  validate(settings);
  const double begin = cpu_seconds();
  bool timed_out = false;
  const PathQuery query = [&](const PathRequest& request) -> std::optional<std::vector<Vec2>> {
    if (cpu_seconds() - begin > settings.planner.time_limit) {
      timed_out = true;
      return std::nullopt;
    }
    return plan_path(request, settings.planner);
  };
  const Ordering ordering = order_moves(task, settings, env.episode.tau, query);
  Schedule schedule = schedule_moves(ordering, task, env.world, settings.schedule);

  PlanResult result;
  result.status = ordering.complete ? PlanStatus::solved : timed_out ? PlanStatus::timed_out : PlanStatus::unsolved;
  result.reason = ordering.complete ? "" : timed_out ? "planner.time_limit reached: " + ordering.failure
                                                     : ordering.failure;
  PlanStats& stats = result.stats;
  stats.moves = static_cast<int>(schedule.legs.size());
  for (const Leg& leg : schedule.legs) stats.parked += leg.move.kind == MoveKind::to_park ? 1 : 0;
  stats.path_queries = ordering.path_queries;
  stats.path_length = schedule.path_length();
  stats.makespan_scheduled = schedule.makespan();
  stats.makespan_optimized = stats.makespan_scheduled;
  if (settings.optimizer.name == "nlopt" && ordering.complete) {
    Refinement refinement = refine_schedule(schedule, task, settings);
    stats.refinement_accepted = refinement.accepted;
    stats.refinement_outcome = refinement.status + ", " + std::to_string(refinement.evaluations) +
                               " evaluations: " + refinement.reason;
    schedule = std::move(refinement.schedule);
    stats.makespan_optimized = schedule.makespan();
  }
  result.schedule = std::make_shared<const Schedule>(std::move(schedule));
  stats.planning_cpu_seconds = cpu_seconds() - begin;
  return result;
}

std::unique_ptr<Controller> make_tracking_controller(const PlanResult& plan, const PlanSettings& settings) {
  return std::make_unique<TrackingController>(plan.schedule, settings.tracking);
}

}  // namespace ffr

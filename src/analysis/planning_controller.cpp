#include "analysis/planning_controller.hpp"

#include "env/env.hpp"

#include <algorithm>

namespace ffr {

PlanningController::PlanningController(PlanSettings settings) : settings_(std::move(settings)) { validate(settings_); }

void PlanningController::begin_episode(Env& env, std::uint64_t seed) {
  PlanSettings settings = settings_;
  settings.planner.seed = seed;
  plans_.push_back(plan_task(env.task(), env.settings(), settings));
  tracking_ = make_tracking_controller(plans_.back(), settings);
  tracking_->begin_episode(env, seed);
}

void PlanningController::act(const Env& env, std::span<float> actions) {
  if (!tracking_) {
    std::fill(actions.begin(), actions.end(), 0.0f);
    return;
  }
  tracking_->act(env, actions);
}

nlohmann::json plan_to_json(const PlanResult& plan) {
  const PlanStats& s = plan.stats;
  return {{"status", to_string(plan.status)},
          {"reason", plan.reason},
          {"planning_cpu_seconds", s.planning_cpu_seconds},
          {"moves", s.moves},
          {"parked", s.parked},
          {"path_queries", s.path_queries},
          {"path_length", s.path_length},
          {"makespan_scheduled", s.makespan_scheduled},
          {"makespan_optimized", s.makespan_optimized},
          {"refinement_accepted", s.refinement_accepted},
          {"refinement_outcome", s.refinement_outcome}};
}

}  // namespace ffr

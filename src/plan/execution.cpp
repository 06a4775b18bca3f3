#include "plan/execution.hpp"

#include <algorithm>
#include <cmath>

#include "env/rollout.hpp"

namespace ffr {

std::vector<EpisodeMetrics> execute_plan(const PlanResult& plan, std::shared_ptr<const Task> task,
                                         const EnvSettings& env_settings, const PlanSettings& settings, int episodes,
                                         std::uint64_t seed) {
  const auto controller = make_tracking_controller(plan, settings);
  return run_rollout(std::move(task), env_settings, *controller, {.episodes = episodes, .seed = seed, .record = false},
                     false)
      .metrics;
}

EnvSettings planner_episode_settings(EnvSettings env) {
  const double seconds = kPlannerSecondsPerModule * env.task.modules;
  env.episode.t_max = std::max(env.episode.t_max, static_cast<int>(std::ceil(seconds / env.world.dt)));
  return env;
}

}  // namespace ffr

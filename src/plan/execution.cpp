#include "plan/execution.hpp"

#include <algorithm>
#include <cmath>

#include "env/env.hpp"
#include "env/rng.hpp"

namespace ffr {

std::vector<EpisodeMetrics> execute_plan(const PlanResult& plan, std::shared_ptr<const Task> task,
                                         const EnvSettings& env_settings, const PlanSettings& settings, int episodes,
                                         std::uint64_t seed) {
  Env env(std::move(task), env_settings);
  const auto controller = make_tracking_controller(plan, settings);
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  std::vector<EpisodeMetrics> metrics;
  for (int e = 0; e < episodes; ++e) {
    run_episode(env, *controller, episode_seed(seed, 0, static_cast<std::uint64_t>(e)), actions);
    metrics.push_back(env.metrics());
  }
  return metrics;
}

EnvSettings planner_episode_settings(EnvSettings env) {
  const double seconds = kPlannerSecondsPerModule * env.task.modules;
  env.episode.t_max = std::max(env.episode.t_max, static_cast<int>(std::ceil(seconds / env.world.dt)));
  return env;
}

}  // namespace ffr

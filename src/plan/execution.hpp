#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "env/metrics.hpp"
#include "env/settings.hpp"
#include "env/task.hpp"
#include "plan/planner.hpp"

namespace ffr {

/// Runs `episodes` episodes of the plan's tracking controller in the simulator (run_rollout:
/// episode e with episode_seed(seed, 0, e)) and returns each episode's metrics.
std::vector<EpisodeMetrics> execute_plan(const PlanResult& plan, std::shared_ptr<const Task> task,
                                         const EnvSettings& env, const PlanSettings& settings, int episodes,
                                         std::uint64_t seed);

/// Simulated time a planned episode is given per module. Plans move modules one wave
/// after another (makespans of 33-73 s for N = 12-20 against T_max = 30 s), so planner
/// runs lengthen T_max to at least this many seconds per module; the distributed
/// termination still ends an episode as soon as the shape is done.
inline constexpr double kPlannerSecondsPerModule = 10.0;

/// `env` with episode.t_max raised to kPlannerSecondsPerModule x N when that is longer.
EnvSettings planner_episode_settings(EnvSettings env);

}  // namespace ffr

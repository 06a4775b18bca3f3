// A plan executed by the tracking controller in the simulator: no conflict, the shape
// reached. Fixed seeds; the plan is deterministic.
#include <gtest/gtest.h>

#include <cstdio>

#include "plan/execution.hpp"
#include "plan/planner.hpp"

namespace ffr {
namespace {

struct Outcome {
  PlanResult plan;
  std::vector<EpisodeMetrics> episodes;
};

Outcome plan_and_run(const std::string& task_name, int modules, int episodes) {
  EnvSettings env;
  env.task.name = task_name;
  env.task.modules = modules;
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  const PlanSettings settings;
  Outcome out{plan_task(*task, env, settings), {}};
  out.episodes = execute_plan(out.plan, task, planner_episode_settings(env), settings, episodes, 1);
  const PlanStats& s = out.plan.stats;
  std::printf("%s N=%d: %s, %d moves (%d parked), %.2f s CPU, makespan %.1f s\n", task_name.c_str(), modules,
              std::string(to_string(out.plan.status)).c_str(), s.moves, s.parked, s.planning_cpu_seconds,
              s.makespan_scheduled);
  for (const EpisodeMetrics& m : out.episodes) {
    std::printf("  MC %.1f CR %.1f conflicts %d steps %d terminated %d\n", m.congruence, m.conflict_rate,
                m.conflicts, m.steps, m.terminated ? 1 : 0);
  }
  return out;
}

TEST(PlanExecution, RectangleToTriangleTwelveModulesHasNoConflictAndReachesTheShape) {
  const Outcome out = plan_and_run("r2t", 12, 3);
  ASSERT_EQ(out.plan.status, PlanStatus::solved) << out.plan.reason;
  for (const EpisodeMetrics& m : out.episodes) {
    EXPECT_EQ(m.conflicts, 0);
    EXPECT_EQ(m.conflict_rate, 0.0);
    EXPECT_GE(m.congruence, 95.0);
  }
}

}  // namespace
}  // namespace ffr

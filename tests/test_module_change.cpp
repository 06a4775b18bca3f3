// Modules failing or joining mid-episode (env/module_change.hpp): what the change leaves,
// the task that continues from it, and the accounting of the whole episode.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "env/controller.hpp"
#include "env/env.hpp"
#include "core/error.hpp"
#include "env/module_change.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

EnvSettings settings_of(int modules, int t_max = 60) {
  EnvSettings s;
  s.task.name = "r2t";
  s.task.modules = modules;
  s.episode.t_max = t_max;
  return s;
}

/// An env of `settings` after `steps` greedy steps (so modules are on the move).
Env moved_env(const EnvSettings& settings, int steps) {
  Env env(std::make_shared<const Task>(make_task(settings.task, settings.world.radius)), settings);
  env.reset(3);
  GreedyController greedy;
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  for (int t = 0; t < steps; ++t) {
    greedy.act(env, actions);
    env.step(actions);
  }
  return env;
}

TEST(ModuleChange, FailedModulesLeaveWithTheirLatches) {
  const EnvSettings s = settings_of(12);
  const Env env = moved_env(s, 8);
  Rng rng(5);
  const ChangedConfiguration c = apply_module_change(env, {-3, 8}, rng);
  ASSERT_EQ(c.config.size(), 9);
  ASSERT_EQ(c.origin.size(), 9u);
  std::set<int> survivors(c.origin.begin(), c.origin.end());
  EXPECT_EQ(survivors.size(), 9u);
  for (int i = 0; i < 9; ++i) {
    const int o = c.origin[i];
    ASSERT_GE(o, 0);
    ASSERT_LT(o, 12);
    if (i > 0) {
      EXPECT_GT(o, c.origin[i - 1]) << "survivors keep their order";
    }
    EXPECT_EQ(c.config.positions[i], env.positions()[o]);
    const int old_parent = env.parents()[o];
    const int parent = c.config.parents[i];
    if (old_parent == kNoParent || !survivors.count(old_parent)) {
      EXPECT_EQ(parent, kNoParent) << "a latch onto a failed module is gone";
    } else {
      ASSERT_GE(parent, 0);
      EXPECT_EQ(c.origin[parent], old_parent);
    }
  }
}

TEST(ModuleChange, JoiningModulesTouchAndLatchOntoTheStructureWithoutOverlap) {
  const EnvSettings s = settings_of(12);
  const Env env = moved_env(s, 8);
  Rng rng(7);
  const ChangedConfiguration c = apply_module_change(env, {4, 8}, rng);
  ASSERT_EQ(c.config.size(), 16);
  const double r = c.config.radius;
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(c.origin[i], i < 12 ? i : -1);
    for (int j = 0; j < i; ++j) {
      if (i >= 12) {
        EXPECT_GE((c.config.positions[i] - c.config.positions[j]).norm(), 2 * r - 1e-9) << i << " " << j;
      }
    }
  }
  for (int i = 12; i < 16; ++i) {
    const int host = c.config.parents[i];
    ASSERT_GE(host, 0);
    ASSERT_LT(host, i);
    const double d = (c.config.positions[i] - c.config.positions[host]).norm();
    EXPECT_GE(d, 2 * r);
    EXPECT_LE(d, 2 * r + s.world.c_tol / 2) << "within the latch's slack";
  }
}

TEST(ModuleChange, ContinuedTaskTargetsTheRegeneratedShapeWhereTheOldTargetWas) {
  const EnvSettings s = settings_of(12);
  const Env env = moved_env(s, 8);
  Rng rng(9);
  ChangedConfiguration c = apply_module_change(env, {-2, 8}, rng);
  const Task next = continued_task(env.task(), s.task, s.world.radius, c.config);
  ASSERT_EQ(next.size(), 10);
  EXPECT_EQ(next.target.size(), 10);
  EXPECT_LT((next.target.centroid() - env.task().target.centroid()).norm(), 1e-9);
  EXPECT_EQ(next.start.positions, c.config.positions);
  std::set<int> slots(next.slot_of_module.begin(), next.slot_of_module.end());
  EXPECT_EQ(slots.size(), 10u) << "every module has its own slot";
}

TEST(ModuleChange, EpisodeLengthAndConflictAccountingOverBothParts) {
  // Idle modules never finish: each part runs to t_max, so the episode is at_step + t_max long.
  const EnvSettings s = settings_of(12, 40);
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  const auto idle = make_controller("idle");
  const EpisodeMetrics m = run_changed_episode(task, s, *idle, 11, {-2, 15});
  EXPECT_EQ(m.steps, 15 + 40);
  EXPECT_EQ(m.conflict_rate, 0);
  EXPECT_FALSE(m.terminated);
  // Random actions cause conflicts; CR counts modules over the 14 that took part.
  const auto random = make_controller("random");
  const EpisodeMetrics joined = run_changed_episode(task, s, *random, 11, {2, 15});
  const double causes = joined.conflict_rate * 14 / 100;
  EXPECT_NEAR(causes, std::round(causes), 1e-9);
  EXPECT_GT(joined.conflicts, 0);
  EXPECT_GE(causes, 1);
  EXPECT_LE(causes, joined.conflicts) << "each module counted caused at least one conflict";
}

TEST(ModuleChange, GreedyControllerRecoversFromFailureAndJoining) {
  const EnvSettings s = settings_of(12, 200);
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  GreedyController greedy;
  std::vector<float> actions(static_cast<std::size_t>(task->size()) * Env::kActionSize);
  Env env(task, s);
  run_episode(env, greedy, 11, actions);
  const double steady = env.metrics().congruence;
  for (const int k : {-3, 3}) {
    const EpisodeMetrics m = run_changed_episode(task, s, greedy, 11, {k, 30});
    EXPECT_GT(m.congruence, steady - 10) << "change " << k << ": steady MC " << steady;
    EXPECT_GE(m.steps, 30);
  }
}

TEST(ModuleChange, ChangesThatCannotApplyAreClearErrors) {
  const EnvSettings s = settings_of(8, 60);
  const auto message = [&](const ModuleChange& c, const EnvSettings& settings) {
    try {
      check_module_change(c, settings, 8);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({0, 10}, s).find("remove or add"), std::string::npos);
  EXPECT_NE(message({-1, 60}, s).find("step 60"), std::string::npos);
  EXPECT_NE(message({-3, 10}, s).find("leaves 5"), std::string::npos);
  EXPECT_EQ(message({-2, 10}, s), "");
  EnvSettings file_target = s;
  file_target.task.name = "custom";
  file_target.task.start = "rectangle";
  file_target.task.target = "my_shape.json";
  EXPECT_NE(message({1, 10}, file_target).find("built-in target"), std::string::npos);
}

}  // namespace
}  // namespace ffr

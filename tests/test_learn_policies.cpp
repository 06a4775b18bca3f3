// The pretrained policies shipped in data/policies/ load with today's settings and still
// solve their tasks: a regression guard for the checkpoint format and the environment.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "analysis/rollout_output.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"
#include "learn/trainer.hpp"
#include "scratch.hpp"

namespace {

using namespace ffr;

struct Shipped {
  const char* folder;
  const char* task;
  int modules;
  double congruence_floor;  ///< a margin below the MC these 5 episodes gave when it was shipped
  double break_cost;        ///< reward.c_b it was trained with (docs/results.md: rounds 7, 10 and 11)
  double away_cost;         ///< reward.c_a it was trained with (rounds 6, 7, 18 and 39)
  double loaded_gain = 1.0; ///< learn.base_loaded_gain it was trained with (round 12)
  double approach_gain = 2.0; ///< learn.base_approach_gain it was trained with (rounds 15, 16)
  double speed_lead = 0.0;    ///< learn.base_speed_lead it was trained with (round 18)
  double closing_cap = 0.0;   ///< learn.base_closing_cap it was trained with (round 21)
  double conflict_cost = 3.0; ///< reward.c_c it was trained with (round 33: 20 for its last 4M)
  double loaded_hold = 0.0;   ///< learn.base_loaded_hold it was trained with (round 39)
  double loaded_hold_seated = 1.0; ///< learn.base_loaded_hold_seated it was trained with (round 39)
};

class ShippedPolicy : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedPolicy, LoadsAndReachesItsCongruence) {
  const Shipped& shipped = GetParam();
  const std::string dir = std::string(FFR_SOURCE_DIR) + "/data/policies/" + shipped.folder;
  ASSERT_TRUE(std::filesystem::exists(dir + "/checkpoint.pt")) << dir;
  EnvSettings s;
  s.task.name = shipped.task;
  s.task.modules = shipped.modules;
  PolicyController policy(dir, true, observation_size(s.observation));
  EXPECT_EQ(policy.settings().env.task.name, shipped.task);
  EXPECT_EQ(policy.info().modules, shipped.modules);
  EXPECT_EQ(policy.settings().learn.algo, Algorithm::appo);
  EXPECT_EQ(policy.settings().learn.base, BaseController::greedy) << "the controller study's recipe";
  EXPECT_EQ(policy.settings().env.reward.c_b, shipped.break_cost);
  EXPECT_EQ(policy.settings().env.reward.c_a, shipped.away_cost);
  EXPECT_EQ(policy.settings().learn.base_loaded_gain, shipped.loaded_gain);
  EXPECT_EQ(policy.settings().learn.base_approach_gain, shipped.approach_gain);
  EXPECT_EQ(policy.settings().learn.base_speed_lead, shipped.speed_lead);
  EXPECT_EQ(policy.settings().learn.base_closing_cap, shipped.closing_cap);
  EXPECT_EQ(policy.settings().env.reward.c_c, shipped.conflict_cost);
  EXPECT_EQ(policy.settings().learn.base_loaded_hold, shipped.loaded_hold);
  EXPECT_EQ(policy.settings().learn.base_loaded_hold_seated, shipped.loaded_hold_seated);
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  const RolloutResult r = run_rollout(task, s, policy, {.episodes = 5, .seed = 11, .record = false}, false);
  EXPECT_GE(r.summary.congruence.mean, shipped.congruence_floor);
}

// The seed-1 APPO runs of rounds 11 (N = 12 and 32), 12 (N = 64 r2a, with the loaded
// gain 0.4), 15 (N = 64 r2phi) and 16 (N = 32 r2a), the last two with the approach gain 3,
// 18 (N = 64 r2t: the speed lead 0.5, the approach gain 4 and the away cost 0.4), 21
// (N = 20: the closing cap 0.2) and 33 (N = 64 r2a: the closing cap 0.1 and the away cost
// 0.4, 4M agent-steps continued for 4M more at c_c = 20) and 39 (N = 32 r2phi: the hold 1 off
// the target parent, the closing cap 0.2 and the away cost 0.025) of the controller study
// (docs/results.md), trained on the corrected greedy law;
// every one gave MC 100 on these 5 episodes when it was shipped, but appo-r2phi-n32 (99.4;
// greedy's MC on r2phi at N = 32 is 92.0) and appo-r2phi-n64 (95.3; greedy's MC there is
// 88.5).
INSTANTIATE_TEST_SUITE_P(Tasks, ShippedPolicy,
                         ::testing::Values(Shipped{"appo-r2t", "r2t", 12, 99.0, 3.0, 0.05},
                                           Shipped{"appo-r2a", "r2a", 12, 99.0, 3.0, 0.05},
                                           Shipped{"appo-r2phi", "r2phi", 12, 99.0, 3.0, 0.05},
                                           Shipped{"appo-r2t-n20", "r2t", 20, 99.0, 3.0, 0.05, 1.0, 2.0, 0.0, 0.2},
                                           Shipped{"appo-r2a-n20", "r2a", 20, 99.0, 3.0, 0.05, 1.0, 2.0, 0.0, 0.2},
                                           Shipped{"appo-r2phi-n20", "r2phi", 20, 99.0, 3.0, 0.05, 1.0, 2.0, 0.0, 0.2},
                                           Shipped{"appo-r2t-n32", "r2t", 32, 99.0, 3.0, 0.05},
                                           Shipped{"appo-r2a-n32", "r2a", 32, 98.0, 3.0, 0.05, 1.0, 3.0},
                                           Shipped{"appo-r2phi-n32", "r2phi", 32, 98.0, 3.0, 0.025, 1.0, 2.0, 0.0, 0.2, 3.0, 1.0, 0.0},
                                           Shipped{"appo-r2t-n64", "r2t", 64, 98.0, 3.0, 0.4, 1.0, 4.0, 0.5},
                                           Shipped{"appo-r2a-n64", "r2a", 64, 98.0, 3.0, 0.4, 1.0, 2.0, 0.0, 0.1, 20.0},
                                           Shipped{"appo-r2phi-n64", "r2phi", 64, 93.0, 3.0, 0.05, 1.0, 3.0}),
                         [](const ::testing::TestParamInfo<Shipped>& param) {
                           std::string name = param.param.folder;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The shipped generalist (docs/results.md, the seventh runs' seed 1): trained on random pairs
// of 8 to 32 modules, it builds a held-out pair of 30 and a named task of 12 it never saw.
// Its MC on these 5 episodes when it was shipped: 100 and 100.
TEST(ShippedGeneralist, BuildsShapesItNeverSawAtAnyN) {
  const std::string dir = std::string(FFR_SOURCE_DIR) + "/data/policies/generalist";
  const std::string holdout = std::string(FFR_SOURCE_DIR) + "/data/tasks/holdout/";
  EnvSettings s;
  PolicyController policy(dir, true, observation_size(s.observation));
  EXPECT_EQ(policy.settings().env.task.name, "random");
  EXPECT_EQ(policy.settings().env.task.modules, 8);
  EXPECT_EQ(policy.settings().env.task.modules_max, 32);
  EXPECT_EQ(policy.info().modules, 32);
  EnvSettings pair = s, named = s;
  pair.task.name = "custom";
  pair.task.start = holdout + "45-start.json";
  pair.task.target = holdout + "45-target.json";
  named.task.name = "r2a";
  named.task.modules = 12;
  for (const auto& [env, floor] : {std::pair{pair, 99.0}, std::pair{named, 95.0}}) {
    auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
    const RolloutResult r = run_rollout(task, env, policy, {.episodes = 5, .seed = 11, .record = false}, false);
    EXPECT_GE(r.summary.congruence.mean, floor) << task->name;
  }
}

TEST(Policy, TrainedOnAShapeFileTaskLoadsWhateverTaskModulesSays) {
  // task.modules is only the size of built-in shapes; these files have 12 modules each, so
  // APPO's 12 personal alphas must be sized from the task, not from the setting.
  RunSettings s;
  s.env.task.name = "custom";
  s.env.task.start = std::string(FFR_SOURCE_DIR) + "/data/shapes/rectangle_12.json";
  s.env.task.target = std::string(FFR_SOURCE_DIR) + "/data/shapes/triangle_12.json";
  s.env.task.modules = 6;
  s.env.episode.t_max = 20;
  s.learn.worlds = 1;
  s.learn.env_threads = 1;
  s.learn.hidden = 16;
  const std::string dir = test::scratch_dir("policies", "shape_file").string();
  Trainer trainer(s, 1, dir);
  trainer.iterate();
  trainer.save_checkpoint();
  PolicyController policy(dir, true, observation_size(s.env.observation));
  EXPECT_EQ(policy.info().modules, 12);
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  const RolloutResult r = run_rollout(task, s.env, policy, {.episodes = 1, .seed = 3, .record = false}, false);
  EXPECT_EQ(r.metrics.size(), 1u);
}

}  // namespace

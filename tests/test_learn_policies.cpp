// The pretrained policies shipped in data/policies/ load with today's settings and still
// solve their tasks: a regression guard for the checkpoint format and the environment.
#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/rollout.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"

namespace {

using namespace ffr;

struct Shipped {
  const char* task;
  double congruence_floor;  ///< a margin below what docs/results.md reports for 20 episodes
};

class ShippedPolicy : public ::testing::TestWithParam<Shipped> {};

TEST_P(ShippedPolicy, LoadsAndReachesItsCongruence) {
  const std::string task_name = GetParam().task;
  const std::string dir = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-" + task_name;
  ASSERT_TRUE(std::filesystem::exists(dir + "/checkpoint.pt")) << dir;
  EnvSettings s;
  s.task.name = task_name;
  PolicyController policy(dir, true, observation_size(s.observation));
  EXPECT_EQ(policy.settings().env.task.name, task_name);
  EXPECT_EQ(policy.settings().learn.algo, "appo");
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  const RolloutResult r = run_rollout(task, s, policy, {.episodes = 5, .seed = 11, .record = false}, false);
  EXPECT_GE(r.summary.congruence.mean, GetParam().congruence_floor);
}

INSTANTIATE_TEST_SUITE_P(Tasks, ShippedPolicy,
                         ::testing::Values(Shipped{"r2t", 90.0}, Shipped{"r2a", 90.0}, Shipped{"r2phi", 60.0}));

}  // namespace

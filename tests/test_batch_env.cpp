#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "env/batch_env.hpp"
#include "env/controller.hpp"
#include "env/env.hpp"
#include "core/error.hpp"
#include "env/rng.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

EnvSettings short_episodes() {
  EnvSettings s;
  s.task.name = "r2a";
  s.episode.t_max = 40;  // a few hundred steps see several auto-resets
  return s;
}

std::shared_ptr<const Task> task_of(const EnvSettings& s) {
  return std::make_shared<Task>(make_task(s.task, s.world.radius));
}

/// Seeded random actions in [-1, 1], the link component included.
void random_actions(Rng& rng, std::vector<float>& actions) {
  for (float& a : actions) a = static_cast<float>(uniform(rng, -1.0, 1.0));
}

template <class T>
bool same_bits(std::span<const T> a, std::span<const T> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

bool same_metrics(const EpisodeMetrics& a, const EpisodeMetrics& b) {
  return std::memcmp(&a.congruence, &b.congruence, sizeof(double)) == 0 &&
         std::memcmp(&a.geometric, &b.geometric, sizeof(double)) == 0 &&
         std::memcmp(&a.topological, &b.topological, sizeof(double)) == 0 &&
         std::memcmp(&a.average_time, &b.average_time, sizeof(double)) == 0 &&
         std::memcmp(&a.conflict_rate, &b.conflict_rate, sizeof(double)) == 0 && a.completed == b.completed &&
         a.conflicts == b.conflicts && a.steps == b.steps && a.terminated == b.terminated;
}

TEST(WorldModules, SpreadsTheRangeEvenlyOverTheWorlds) {
  TaskSettings t;
  t.modules = 6;
  t.modules_max = 10;
  EXPECT_EQ(world_modules(t, 0, 3), 6);
  EXPECT_EQ(world_modules(t, 1, 3), 8);
  EXPECT_EQ(world_modules(t, 2, 3), 10);
  t.modules = 8;
  t.modules_max = 32;
  std::vector<int> n;
  for (int k = 0; k < 16; ++k) n.push_back(world_modules(t, k, 16));
  EXPECT_EQ(n.front(), 8);
  EXPECT_EQ(n.back(), 32);
  EXPECT_EQ(n[1], 10) << "8 + 24/15 = 9.6, rounded";
  EXPECT_TRUE(std::ranges::is_sorted(n));
  EXPECT_EQ(world_modules(t, 0, 1), 8) << "one world: the smallest";
  t.modules_max = 0;
  EXPECT_EQ(world_modules(t, 5, 16), 8) << "no range";
  t.modules_max = 4;
  EXPECT_EQ(world_modules(t, 5, 16), 8) << "a range below task.modules is none";
}

TEST(BatchEnv, WorldsOfARangeOfModulesArePaddedToTheLargest) {
  EnvSettings s = short_episodes();
  s.task.name = "random";
  s.task.modules = 6;
  s.task.modules_max = 10;
  BatchEnv batch(task_of(s), s, 3, 2, 7);
  ASSERT_EQ(batch.modules(), 10);
  EXPECT_EQ(batch.agents(), 30);
  const int sizes[] = {6, 8, 10};
  const std::size_t obs = static_cast<std::size_t>(batch.observation_size());
  // The last world alone, as the third of three run-wide worlds (data-parallel training).
  BatchEnv last(task_of(s), s, 1, 1, 7, 2, 3);
  ASSERT_EQ(last.env(0).size(), 10);
  Rng rng(5);
  std::vector<float> actions(3 * batch.agents());
  for (int t = 0; t < 90; ++t) {
    for (int b = 0; b < 3; ++b) {
      ASSERT_EQ(batch.env(b).size(), sizes[b]);
      for (int i = 0; i < 10; ++i) {
        const std::size_t k = static_cast<std::size_t>(b) * 10 + i;
        if (i >= sizes[b]) {
          EXPECT_EQ(batch.active()[k], 0) << "padding never acts";
          EXPECT_EQ(batch.rewards()[k], 0.0f);
          for (std::size_t o = 0; o < obs; ++o) ASSERT_EQ(batch.observations()[k * obs + o], 0.0f) << "step " << t;
        }
      }
    }
    EXPECT_TRUE(same_bits(batch.observations().subspan(20 * obs), last.observations())) << "step " << t;
    EXPECT_TRUE(same_bits(batch.rewards().subspan(20), last.rewards())) << "step " << t;
    random_actions(rng, actions);  // the padding's actions too, which must change nothing
    batch.step(actions);
    last.step(std::span<const float>(actions).subspan(60));
  }
  EXPECT_EQ(batch.episodes_finished(), 6) << "each world ran two 40-step episodes, each a new draw of its own N";

  EnvSettings files = s;
  files.task.name = "custom";
  files.task.start = std::string(FFR_SOURCE_DIR) + "/data/shapes/rectangle_12.json";
  files.task.target = std::string(FFR_SOURCE_DIR) + "/data/shapes/triangle_12.json";
  files.task.modules = 12;
  files.task.modules_max = 20;
  try {
    BatchEnv fixed(task_of(files), files, 2, 1, 7);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("task.modules_max = 20"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("shape files fix it"), std::string::npos) << e.what();
  }
}

TEST(BatchEnv, Shapes) {
  const EnvSettings s = short_episodes();
  BatchEnv batch(task_of(s), s, 3, 2, 7);
  EXPECT_EQ(batch.worlds(), 3);
  EXPECT_EQ(batch.modules(), 12);
  EXPECT_EQ(batch.agents(), 36);
  EXPECT_EQ(batch.observation_size(), batch.env(0).observation_size());
  EXPECT_EQ(batch.observations().size(), 36u * batch.observation_size());
  EXPECT_EQ(batch.rewards().size(), 36u);
  EXPECT_EQ(batch.mean_field_rewards().size(), 36u);
  EXPECT_EQ(batch.global_rewards().size(), 3u);
  EXPECT_EQ(batch.dones().size(), 3u);
  EXPECT_EQ(batch.truncations().size(), 3u);
}

TEST(BatchEnv, BitIdenticalWithOneAndTwoThreads) {
  const EnvSettings s = short_episodes();
  const auto task = task_of(s);
  const int worlds = 3;
  BatchEnv one(task, s, worlds, 1, 99);
  BatchEnv two(task, s, worlds, 2, 99);
  ASSERT_TRUE(same_bits(one.observations(), two.observations()));
  Rng rng(2024);
  std::vector<float> actions(static_cast<std::size_t>(one.agents()) * Env::kActionSize);
  int dones = 0;
  for (int t = 0; t < 300; ++t) {
    random_actions(rng, actions);
    one.step(actions);
    two.step(actions);
    ASSERT_TRUE(same_bits(one.observations(), two.observations())) << "step " << t;
    ASSERT_TRUE(same_bits(one.rewards(), two.rewards())) << "step " << t;
    ASSERT_TRUE(same_bits(one.mean_field_rewards(), two.mean_field_rewards())) << "step " << t;
    ASSERT_TRUE(same_bits(one.global_rewards(), two.global_rewards())) << "step " << t;
    ASSERT_TRUE(same_bits(one.dones(), two.dones())) << "step " << t;
    ASSERT_TRUE(same_bits(one.truncations(), two.truncations())) << "step " << t;
    for (int b = 0; b < worlds; ++b) {
      if (!one.dones()[b]) continue;
      ++dones;
      ASSERT_TRUE(same_metrics(one.final_metrics(b), two.final_metrics(b))) << "step " << t << " world " << b;
    }
  }
  // Every world was reset several times (t_max = 40 at most per episode).
  EXPECT_GE(dones, worlds * 7);
  EXPECT_EQ(one.episodes_finished(), dones);
  EXPECT_EQ(two.episodes_finished(), dones);
}

TEST(BatchEnv, WorldDependsOnlyOnSeedWorldAndEpisode) {
  const EnvSettings s = short_episodes();
  const auto task = task_of(s);
  const std::uint64_t seed = 5;
  const int b = 1;
  BatchEnv batch(task, s, 3, 2, seed);
  Env single(task, s);
  single.reset(episode_seed(seed, b, 0));
  const int n = batch.modules(), size = batch.observation_size();
  const auto world_obs = [&] { return batch.observations().subspan(static_cast<std::size_t>(b) * n * size, n * size); };
  ASSERT_TRUE(same_bits(world_obs(), single.observations()));

  Rng rng(77);
  std::vector<float> actions(static_cast<std::size_t>(batch.agents()) * Env::kActionSize);
  std::uint64_t episode = 0;
  int resets = 0;
  for (int t = 0; t < 130; ++t) {
    random_actions(rng, actions);
    batch.step(actions);
    single.step(std::span<const float>(actions).subspan(static_cast<std::size_t>(b) * n * Env::kActionSize,
                                                          static_cast<std::size_t>(n) * Env::kActionSize));
    ASSERT_EQ(batch.dones()[b] != 0, single.done()) << "step " << t;
    ASSERT_TRUE(same_bits(batch.rewards().subspan(static_cast<std::size_t>(b) * n, n), single.rewards())) << t;
    ASSERT_TRUE(same_bits(batch.mean_field_rewards().subspan(static_cast<std::size_t>(b) * n, n),
                          single.mean_field_rewards()))
        << t;
    ASSERT_EQ(batch.global_rewards()[b], static_cast<float>(single.global_reward())) << t;
    if (single.done()) {
      ASSERT_TRUE(same_metrics(batch.final_metrics(b), single.metrics())) << t;
      EXPECT_EQ(batch.truncations()[b] != 0, single.truncated());
      single.reset(episode_seed(seed, b, ++episode));
      ++resets;
    }
    ASSERT_TRUE(same_bits(world_obs(), single.observations())) << "step " << t;
  }
  EXPECT_GE(resets, 3);
}

TEST(BatchEnv, ResetRestartsFirstEpisodes) {
  const EnvSettings s = short_episodes();
  const auto task = task_of(s);
  BatchEnv batch(task, s, 2, 1, 3);
  const std::vector<float> initial(batch.observations().begin(), batch.observations().end());
  Rng rng(1);
  std::vector<float> actions(static_cast<std::size_t>(batch.agents()) * Env::kActionSize);
  for (int t = 0; t < 50; ++t) {
    random_actions(rng, actions);
    batch.step(actions);
  }
  batch.reset();
  EXPECT_TRUE(same_bits(batch.observations(), std::span<const float>(initial)));
  // The two worlds start from different jitter: different seeds.
  const int per_world = batch.modules() * batch.observation_size();
  EXPECT_FALSE(same_bits(batch.observations().first(per_world), batch.observations().subspan(per_world, per_world)));
}

TEST(BatchEnv, ObservationLayoutIsWorldMajorModuleMinor) {
  const EnvSettings s = short_episodes();
  BatchEnv batch(task_of(s), s, 3, 2, 11);
  Rng rng(3);
  std::vector<float> actions(static_cast<std::size_t>(batch.agents()) * Env::kActionSize);
  for (int t = 0; t < 5; ++t) {
    random_actions(rng, actions);
    batch.step(actions);
  }
  const int n = batch.modules(), size = batch.observation_size();
  for (int b = 0; b < batch.worlds(); ++b) {
    const Env& env = batch.env(b);
    for (int i = 0; i < n; ++i) {
      const std::size_t agent = static_cast<std::size_t>(b) * n + i;
      for (int k = 0; k < size; ++k) {
        ASSERT_EQ(batch.observations()[agent * size + k], env.observations()[static_cast<std::size_t>(i) * size + k])
            << "world " << b << " module " << i << " field " << k;
      }
      ASSERT_EQ(batch.rewards()[agent], env.rewards()[i]);
      ASSERT_EQ(batch.mean_field_rewards()[agent], env.mean_field_rewards()[i]);
      // Spot-check against the world's own state: goal minus position.
      const Vec2 to_goal = env.task().goal[i] - env.positions()[i];
      ASSERT_FLOAT_EQ(batch.observations()[agent * size], static_cast<float>(to_goal.x()));
    }
    // The Env's spans are views into the batch buffers, not copies.
    EXPECT_EQ(env.observations().data(), batch.observations().data() + static_cast<std::size_t>(b) * n * size);
  }
}

TEST(BatchEnv, WrongActionSizeThrows) {
  const EnvSettings s = short_episodes();
  BatchEnv batch(task_of(s), s, 2, 2, 1);
  std::vector<float> too_few(static_cast<std::size_t>(batch.agents()) * Env::kActionSize - 1, 0.0f);
  std::vector<float> too_many(static_cast<std::size_t>(batch.agents()) * Env::kActionSize + 3, 0.0f);
  EXPECT_THROW(batch.step(too_few), Error);
  EXPECT_THROW(batch.step(too_many), Error);
  EXPECT_THROW(batch.step(std::span<const float>()), Error);
  // Nothing was stepped.
  EXPECT_EQ(batch.env(0).step_count(), 0);
  EXPECT_EQ(batch.env(1).step_count(), 0);
}

TEST(BatchEnv, NonFiniteActionThrowsFromEveryThread) {
  const EnvSettings s = short_episodes();
  const auto task = task_of(s);
  // With 3 worlds on 2 threads, world 0 runs on the caller's thread and worlds 1-2 on the
  // worker. A NaN or infinity in any of them surfaces as ffr::Error from step().
  for (int world : {0, 2}) {
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
      BatchEnv batch(task, s, 3, 2, 1);
      // Motor commands that move every module, so a world that stepped would show it.
      std::vector<float> actions(static_cast<std::size_t>(batch.agents()) * Env::kActionSize, 0.5f);
      actions[(static_cast<std::size_t>(world) * batch.modules() + 4) * Env::kActionSize + 1] = bad;
      const std::vector<float> before(batch.observations().begin(), batch.observations().end());
      EXPECT_THROW(batch.step(actions), Error) << "world " << world;
      // No world stepped, not even those before the bad one.
      EXPECT_TRUE(std::equal(before.begin(), before.end(), batch.observations().begin())) << "world " << world;
      // The pool survives the exception: a good step afterwards works.
      std::fill(actions.begin(), actions.end(), 0.0f);
      EXPECT_NO_THROW(batch.step(actions));
    }
  }
}

TEST(BatchEnv, BadSizesAreErrors) {
  const EnvSettings s = short_episodes();
  const auto task = task_of(s);
  EXPECT_THROW(BatchEnv(task, s, 0, 1, 1), Error);
  EXPECT_THROW(BatchEnv(task, s, 2, 0, 1), Error);
}

TEST(BatchEnv, FinalStepRewardsSurviveTheAutoReset) {
  // The rewards reported with done(b) are those of the episode's last transition, not the
  // zeros of the fresh episode that replaced it.
  EnvSettings s = short_episodes();
  s.episode.t_max = 5;
  const auto task = task_of(s);
  BatchEnv batch(task, s, 2, 2, 8);
  Env single(task, s);
  single.reset(episode_seed(8, 1, 0));
  const std::vector<float> idle(static_cast<std::size_t>(batch.agents()) * Env::kActionSize, 0.0f);
  for (int t = 0; t < 5; ++t) {
    batch.step(idle);
    single.step(std::span<const float>(idle).first(static_cast<std::size_t>(batch.modules()) * Env::kActionSize));
  }
  ASSERT_TRUE(batch.dones()[0] && batch.dones()[1]);
  ASSERT_TRUE(single.done());
  const int n = batch.modules();
  EXPECT_TRUE(same_bits(batch.rewards().subspan(n, n), single.rewards()));
  EXPECT_TRUE(same_bits(batch.mean_field_rewards().subspan(n, n), single.mean_field_rewards()));
  // Idle modules barely move, and none is in place: each reward is about -c_t - c_a.
  const double idle_reward = -(s.reward.c_t + s.reward.c_a);
  for (int i = 0; i < batch.agents(); ++i) EXPECT_NEAR(batch.rewards()[i], idle_reward, 2e-3) << i;
  // The worlds themselves restarted.
  EXPECT_EQ(batch.env(0).step_count(), 0);
  EXPECT_EQ(batch.final_metrics(0).steps, 5);
  EXPECT_TRUE(batch.truncations()[0]);
}

TEST(BatchEnv, ActiveFollowsEachWorldsProtocolAndResets) {
  // active(k) is the acting test the learners use: a running world and a module the
  // distributed protocol has not stopped; with auto-reset off a finished world is inactive.
  // Greedy modules reach their slots and stop.
  EnvSettings s = short_episodes();
  s.episode.t_max = 120;
  for (const bool auto_reset : {true, false}) {
    BatchEnv batch(task_of(s), s, 3, 2, 4);
    batch.set_auto_reset(auto_reset);
    EXPECT_TRUE(std::ranges::all_of(batch.active(), [](std::uint8_t a) { return a == 1; }));
    const std::size_t per_world = static_cast<std::size_t>(batch.modules()) * Env::kActionSize;
    std::vector<float> actions(per_world * batch.worlds());
    GreedyController greedy;
    int stopped = 0;
    for (int t = 0; t < 130; ++t) {
      for (int b = 0; b < batch.worlds(); ++b) greedy.act(batch.env(b), std::span(actions).subspan(b * per_world, per_world));
      batch.step(actions);
      for (int b = 0; b < batch.worlds(); ++b) {
        const Env& e = batch.env(b);
        for (int i = 0; i < batch.modules(); ++i) {
          const bool acts = !e.done() && !(e.terminated_modules() & module_bit(i));
          EXPECT_EQ(batch.active()[b * batch.modules() + i] != 0, acts) << auto_reset << " " << t << " " << b;
          stopped += !e.done() && !acts;
        }
      }
    }
    EXPECT_GT(stopped, 0) << "greedy modules at their slots stop under the protocol";
    batch.reset(1);
    EXPECT_TRUE(std::ranges::all_of(batch.active(), [](std::uint8_t a) { return a == 1; }));
  }
}

TEST(Env, BadActionsThrowAndLeaveTheEpisodeAlone) {
  const EnvSettings s = short_episodes();
  Env env(task_of(s), s);
  const std::vector<Vec2> before(env.positions().begin(), env.positions().end());
  std::vector<float> actions(3 * env.size(), 0.5f);
  actions[3 * 5 + 2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(env.step(actions), Error);
  actions[3 * 5 + 2] = -std::numeric_limits<float>::infinity();
  EXPECT_THROW(env.step(actions), Error);
  std::vector<float> short_actions(3 * env.size() - 1, 0.0f);
  EXPECT_THROW(env.step(short_actions), Error);
  std::vector<float> long_actions(3 * env.size() + 3, 0.0f);
  EXPECT_THROW(env.step(long_actions), Error);
  EXPECT_EQ(env.step_count(), 0);
  for (int i = 0; i < env.size(); ++i) EXPECT_EQ(env.positions()[i], before[i]);
  actions[3 * 5 + 2] = 0.0f;
  env.step(actions);
  EXPECT_EQ(env.step_count(), 1);
}

}  // namespace
}  // namespace ffr

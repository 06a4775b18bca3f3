// The optional faults of SPEC §1: a dead motor, latches that break, noisy sensing.
#include <gtest/gtest.h>

#include <cmath>

#include "env/env.hpp"
#include "env/observation.hpp"
#include "scripted_env.hpp"

namespace {

using namespace ffr;

/// A straight chain 0 <- 1 <- 2 along x (1 latched to 0, 2 latched to 1); target = start.
std::shared_ptr<const Task> chain_task() {
  Configuration c;
  c.name = "chain";
  c.positions = {{0, 0}, {1, 0}, {2, 0}};
  c.parents = {kNoParent, 0, 1};
  return std::make_shared<const Task>(make_task("chain", c, c, false));
}

EnvSettings quiet() { return test::scripted_settings(3); }

std::vector<float> drive_x(int n, std::initializer_list<int> modules, float link = 0.0f) {
  std::vector<float> a(3 * n, 0.0f);
  for (int i = 0; i < n; ++i) a[3 * i + 2] = link;
  for (int i : modules) a[3 * i] = 1.0f;
  return a;
}

TEST(Faults, DeadMotorStopsPushingFromItsStep) {
  EnvSettings s = quiet();
  s.faults.dead_motor_module = 2;
  s.faults.dead_motor_step = 6;
  Env env(chain_task(), s);
  env.reset(1);
  const auto release_all = drive_x(3, {}, -1.0f);
  env.step(release_all);  // everyone free
  const auto push = drive_x(3, {2});  // the front module drives away alone
  for (int t = 0; t < 4; ++t) env.step(push);  // steps 2..5: its motor still works
  EXPECT_GT(env.velocities()[2].x(), 0.9);
  for (int t = 0; t < 10; ++t) env.step(push);  // from step 6 it is dead: damping stops it
  EXPECT_LT(env.velocities()[2].norm(), 0.2);
}

TEST(Faults, OverloadedLatchBreaksAndItsDisintegrationIsLogged) {
  EnvSettings s = quiet();
  s.faults.latch_break_force = 1.0;
  Env env(chain_task(), s);
  env.reset(1);
  const auto pull = drive_x(3, {1, 2});  // 1 and 2 pull away from 0
  for (int t = 0; t < 5 && env.parents()[1] == 0; ++t) env.step(pull);
  EXPECT_EQ(env.parents()[1], kNoParent) << "the 1-0 latch should have broken";
  EXPECT_EQ(env.parents()[2], 1);
  ASSERT_FALSE(env.events().empty());
  EXPECT_EQ(env.events().front().kind, ConflictKind::disintegration);
  EXPECT_EQ(env.events().front().cause, 1);
  EXPECT_EQ(env.events().front().other, 0);

  // Without the fault the same pull keeps the chain whole.
  Env strong(chain_task(), quiet());
  strong.reset(1);
  for (int t = 0; t < 20; ++t) strong.step(pull);
  EXPECT_EQ(strong.parents()[1], 0);
  EXPECT_TRUE(strong.events().empty());
}

TEST(Faults, LatchStrainCostsTheModuleWhoseLatchIsPulled) {
  // The same pull with and without the strain cost: positions agree step for step (the
  // reward does not act on the physics), and the rewards differ by the cost alone.
  EnvSettings plain = quiet();
  EnvSettings strained = plain;
  strained.reward.c_s = 1.0;
  strained.reward.strain_onset = 0.0;
  Env a(chain_task(), plain), b(chain_task(), strained);
  a.reset(1);
  b.reset(1);
  const auto pull = drive_x(3, {1, 2});
  for (int t = 0; t < 3; ++t) {
    a.step(pull);
    b.step(pull);
  }
  ASSERT_EQ(b.parents()[1], 0) << "the default break force holds this pull";
  ASSERT_EQ(a.positions()[2], b.positions()[2]);
  const double cost_0 = a.rewards()[0] - b.rewards()[0];
  const double cost_1 = a.rewards()[1] - b.rewards()[1];
  const double cost_2 = a.rewards()[2] - b.rewards()[2];
  EXPECT_EQ(cost_0, 0.0) << "module 0 is the root: it has no latch of its own";
  EXPECT_GT(cost_2, 0.0);
  EXPECT_GT(cost_1, cost_2) << "1's latch carries both pulls";
  EXPECT_LT(cost_1, 1.0) << "below the break force the cost is below c_s";

  // Latches that cannot break carry no strain cost.
  strained.faults.latch_break_force = 0.0;
  plain.faults.latch_break_force = 0.0;
  Env c(chain_task(), plain), d(chain_task(), strained);
  c.reset(1);
  d.reset(1);
  for (int t = 0; t < 3; ++t) {
    c.step(pull);
    d.step(pull);
  }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c.rewards()[i], d.rewards()[i]) << i;
}

TEST(Faults, SensorNoiseChangesObservationsOnly) {
  EnvSettings noisy = quiet();
  noisy.faults.sensor_noise = 0.1;
  Env clean_env(chain_task(), quiet()), noisy_env(chain_task(), noisy);
  clean_env.reset(4);
  noisy_env.reset(4);
  const auto push = drive_x(3, {0, 1, 2});
  double squares = 0;
  int count = 0;
  for (int t = 0; t < 50; ++t) {
    clean_env.step(push);
    noisy_env.step(push);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(clean_env.positions()[i], noisy_env.positions()[i]);
      EXPECT_EQ(clean_env.rewards()[i], noisy_env.rewards()[i]);
      for (int c = 0; c < 2; ++c) {
        const int k = i * clean_env.observation_size() + obs::kGoal + c;
        const double d = noisy_env.observations()[k] - clean_env.observations()[k];
        squares += d * d;
        ++count;
      }
    }
  }
  EXPECT_NEAR(std::sqrt(squares / count), 0.1, 0.02);
}

}  // namespace

// Consequences of conflicts (SPEC §1): an impact that breaks a latch is charged to the
// module that hit, restitution makes modules bounce, and the conflict cost c_c is charged
// to the module that caused a conflict, in the step it caused it.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "env/env.hpp"
#include "core/error.hpp"
#include "scripted_env.hpp"

namespace {

using namespace ffr;

/// A chain 0 <- 1 <- 2 along x and a striker 3 two to the left of module 0, in line with the
/// chain, linked to the chain's end 2 around a loop of anchors (4..10) below that stays
/// out of its way; target = start.
std::shared_ptr<const Task> striker_task() {
  Configuration c;
  c.name = "striker";
  c.positions = {{0, 0},   {1, 0},  {2, 0},  {-2, 0}, {-2, -1}, {-2, -2},
                 {-1, -2}, {0, -2}, {1, -2}, {2, -2}, {2, -1}};
  c.parents = {kNoParent, 0, 1, 4, 5, 6, 7, 8, 9, 10, 2};
  return std::make_shared<const Task>(make_task("striker", c, c, false));
}

constexpr int kModules = 11, kStriker = 3;

EnvSettings quiet() { return test::scripted_settings(kModules); }

/// The striker lets go of its anchor (a leaf letting go: no conflict) in the first step
/// and drives along the chain (+x) into module 0 at full speed; everyone else holds still.
std::vector<float> strike(const Env& env) {
  std::vector<float> a(3 * kModules, 0.0f);
  a[3 * kStriker] = 1.0f;
  if (env.step_count() == 0) a[3 * kStriker + 2] = -1.0f;
  return a;
}

int events_of(const Env& env, ConflictKind kind, int cause) {
  int count = 0;
  for (const ConflictEvent& e : env.events()) count += e.kind == kind && e.cause == cause;
  return count;
}

TEST(Consequences, ImpactThatBreaksALatchIsChargedToTheHitter) {
  EnvSettings s = quiet();
  // Weak latches: the impact breaks two of the chain's latches in the step it lands.
  s.faults.latch_break_force = 5.0;
  Env env(striker_task(), s);
  env.reset(1);
  for (int t = 0; t < 15; ++t) env.step(strike(env));
  ASSERT_GE(events_of(env, ConflictKind::collision, kStriker), 1) << "the striker should have hit the chain";
  const int breaks = events_of(env, ConflictKind::disintegration, kStriker);
  EXPECT_EQ(breaks, 2) << "the impact should have broken 1's and 2's latches, each splitting the chain";
  EXPECT_EQ(static_cast<int>(env.events().size()), breaks + events_of(env, ConflictKind::collision, kStriker))
      << "every conflict is the striker's: none is charged to a module whose latch broke";
  EXPECT_EQ(env.conflict_causes(), module_bit(kStriker));

  // The same strike with latches that never break: a collision, no disintegration.
  EnvSettings unbreakable = quiet();
  unbreakable.faults.latch_break_force = 0.0;
  Env strong(striker_task(), unbreakable);
  strong.reset(1);
  for (int t = 0; t < 15; ++t) strong.step(strike(strong));
  EXPECT_GE(events_of(strong, ConflictKind::collision, kStriker), 1);
  EXPECT_EQ(events_of(strong, ConflictKind::disintegration, kStriker), 0);
  for (int i = 0; i < kModules; ++i) {
    if (i == kStriker || i == 0) continue;  // the striker let go; 0 is the root
    EXPECT_NE(strong.parents()[i], kNoParent) << "module " << i;
  }
}

TEST(Consequences, ConflictCostIsChargedToTheCauseInTheStepItCausedIt) {
  EnvSettings costly = quiet();
  costly.reward.c_c = 0.5;
  Env free_env(striker_task(), quiet()), paid_env(striker_task(), costly);
  free_env.reset(2);
  paid_env.reset(2);
  int charged_steps = 0;
  for (int t = 0; t < 15; ++t) {
    const std::size_t events_before = paid_env.events().size();
    free_env.step(strike(free_env));
    paid_env.step(strike(paid_env));
    ModuleMask caused = 0;
    for (std::size_t k = events_before; k < paid_env.events().size(); ++k) caused |= module_bit(paid_env.events()[k].cause);
    for (int i = 0; i < kModules; ++i) {
      const double expected = (caused & module_bit(i)) ? 0.5 : 0.0;
      EXPECT_NEAR(free_env.rewards()[i] - paid_env.rewards()[i], expected, 1e-6) << "module " << i << " step " << t;
    }
    charged_steps += (caused & module_bit(kStriker)) != 0;
  }
  EXPECT_GE(charged_steps, 1) << "the striker should have been charged at least once";
  // The physics is the same: the cost changes rewards only.
  for (int i = 0; i < kModules; ++i) EXPECT_EQ(free_env.positions()[i], paid_env.positions()[i]);
}

/// A chain 0 <- 1 <- 2 <- 3 along x; target = start.
std::shared_ptr<const Task> chain_task() {
  Configuration c;
  c.name = "chain";
  c.positions = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  c.parents = {kNoParent, 0, 1, 2};
  return std::make_shared<const Task>(make_task("chain", c, c, false));
}

/// Two episodes of `task` from the same seed, with weak latches (F_break = 5): the second
/// charges a pulled-apart latch's parent c_b = 0.7, the first does not.
std::pair<Env, Env> without_and_with_break_cost(std::shared_ptr<const Task> task, int modules) {
  EnvSettings s = test::scripted_settings(modules);
  s.faults.latch_break_force = 5.0;
  EnvSettings paid = s;
  paid.reward.c_b = 0.7;
  std::pair<Env, Env> envs{Env(task, s), Env(task, paid)};
  envs.first.reset(1);
  envs.second.reset(1);
  return envs;
}

TEST(Consequences, BreakCostIsChargedToTheParentOfALatchPulledApart) {
  // Modules 0 and 1 drive along -x, 2 and 3 along +x: 2's latch onto 1 carries both pairs'
  // pull and gives way, splitting {0, 1} from {3}. 2 is the cause; 1 held the latch.
  auto [free_env, paid_env] = without_and_with_break_cost(chain_task(), 4);
  const std::vector<float> pull{-1, 0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0};
  free_env.step(pull);
  paid_env.step(pull);
  ASSERT_EQ(paid_env.events().size(), 1u);
  EXPECT_EQ(paid_env.events()[0].kind, ConflictKind::disintegration);
  EXPECT_EQ(paid_env.events()[0].cause, 2);
  EXPECT_EQ(paid_env.events()[0].other, 1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(free_env.rewards()[i] - paid_env.rewards()[i], i == 1 ? 0.7 : 0.0, 1e-6) << "module " << i;
  }

  // A latch broken by a strike is the striker's alone: no holder is charged.
  auto [struck, struck_paid] = without_and_with_break_cost(striker_task(), kModules);
  for (int t = 0; t < 15; ++t) {
    struck.step(strike(struck));
    struck_paid.step(strike(struck_paid));
    for (int i = 0; i < kModules; ++i) EXPECT_EQ(struck.rewards()[i], struck_paid.rewards()[i]) << "step " << t;
  }
  ASSERT_EQ(events_of(struck_paid, ConflictKind::disintegration, kStriker), 2) << "the strike broke two latches";
}

/// The speed at which two modules separate after module 0 coasted into a resting module 1
/// at full speed (no ground friction, so nothing but the contact changes the velocities).
double separation_speed(double restitution) {
  WorldSettings s;
  s.restitution = restitution;
  s.linear_damping = 0.0;
  Configuration c;
  c.positions = {{0, 0}, {2, 0}};
  c.parents = {kNoParent, kNoParent};
  World world(s, c);
  std::vector<ConflictEvent> collisions;
  world.set_motor(0, 1.0, 0.0);
  for (int t = 1; t <= 40 && collisions.empty(); ++t) {
    world.step(t, 0.5 * s.v_max, collisions);
    if (world.position(1).x() - world.position(0).x() < 1.3) world.set_motor(0, 0.0, 0.0);
  }
  EXPECT_FALSE(collisions.empty()) << "restitution " << restitution << ": module 0 never reached module 1";
  world.step(41, 0.5 * s.v_max, collisions);
  return world.velocity(1).x() - world.velocity(0).x();
}

TEST(Consequences, RestitutionMakesModulesBounce) {
  // Equal masses: a dead stop leaves both moving together, restitution e separates them
  // at e times the closing speed (here v_max = 1).
  EXPECT_NEAR(separation_speed(0.0), 0.0, 0.05);
  EXPECT_NEAR(separation_speed(0.8), 0.8, 0.1);
}

TEST(Consequences, NewSettingsAreValidated) {
  EnvSettings s;
  s.world.restitution = 1.5;
  EXPECT_THROW(validate(s), Error);
  s = EnvSettings{};
  s.reward.c_c = -0.1;
  EXPECT_THROW(validate(s), Error);
  s = EnvSettings{};
  s.reward.c_b = -1.0;
  EXPECT_THROW(validate(s), Error);
  s = EnvSettings{};
  s.reward.c_a = std::nan("");
  EXPECT_THROW(validate(s), Error);
}

}  // namespace

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "env/env.hpp"
#include "env/rng.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"
#include "env/termination.hpp"

namespace ffr {
namespace {

ModuleMask all_of(int n) { return module_bit(n) - 1; }

/// Runs the protocol with everyone local_ok until all terminate (or `rounds` pass); returns
/// the round (1-based) at which each module terminated, -1 if it did not.
std::vector<int> termination_rounds(const std::vector<int>& parents, int rounds, double loss = 0.0,
                                    std::uint64_t seed = 1) {
  const int n = static_cast<int>(parents.size());
  DistributedTermination protocol;
  protocol.reset(n);
  Rng rng(seed);
  std::vector<int> at(n, -1);
  for (int round = 1; round <= rounds && !protocol.all_terminated(); ++round) {
    protocol.step(parents, all_of(n), loss, rng);
    for (int i = 0; i < n; ++i) {
      if ((protocol.terminated() & module_bit(i)) && at[i] < 0) at[i] = round;
    }
  }
  return at;
}

TEST(CycleVirtualRoots, HandCases) {
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{-1, 0, 1, 2}), 0u);          // a chain
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{-1, 0, 0, 1, 1}), 0u);       // a tree
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{1, 2, 0}), module_bit(0));  // 0 -> 1 -> 2 -> 0
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{-1, 2, 3, 1}), module_bit(1));
  // Module 0 hangs off the cycle {1, 2, 3}: it is on the tail, not the cycle.
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{1, 2, 3, 1}), module_bit(1));
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{4, 3, 1, 5, 3, 4}), module_bit(3));  // 3 -> 5 -> 4 -> 3
  // Two components, each with its own loop: {0, 1} via 2 and the cycle {3, 4, 5}.
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{2, 0, 1, 5, 3, 4, 5}), module_bit(0) | module_bit(3));
  EXPECT_EQ(cycle_virtual_roots(std::vector<int>{-1}), 0u);
}

// Chain 0 <- 1 <- 2 <- 3 <- 4: leaf 4 is D = 4 hops from the root. Omega leaves the leaf in
// round 1 and climbs one hop per round, so the root holds Omega from its child and decides in
// round D + 1 = 5; Omega2 then descends one hop per round: depth k terminates in round 5 + k.
TEST(DistributedTermination, ChainClimbsThenDescendsOneHopPerRound) {
  const std::vector<int> parents{-1, 0, 1, 2, 3};
  DistributedTermination protocol;
  protocol.reset(5);
  Rng rng(1);
  const std::vector<ModuleMask> expected_omega{0b10000, 0b11000, 0b11100, 0b11110, 0b11111};
  for (int round = 1; round <= 5; ++round) {
    protocol.step(parents, all_of(5), 0.0, rng);
    EXPECT_EQ(protocol.omega(), expected_omega[round - 1]) << "round " << round;
    EXPECT_EQ(protocol.terminated(), round < 5 ? 0u : module_bit(0)) << "round " << round;
  }
  EXPECT_EQ(termination_rounds(parents, 50), (std::vector<int>{5, 6, 7, 8, 9}));
}

TEST(DistributedTermination, ChainOrderDoesNotMatter) {
  // The same chain with the indices shuffled: 3 is the root, 3 <- 0 <- 4 <- 1 <- 2.
  const std::vector<int> parents{3, 4, 1, -1, 0};
  EXPECT_EQ(termination_rounds(parents, 50), (std::vector<int>{6, 8, 9, 5, 7}));
}

TEST(DistributedTermination, TreeWaitsForTheDeepestBranch) {
  // Root 0 with children 1 and 2; 1 has leaves 3 and 4; 2 has 5, which has leaf 6.
  // Depth 3 (module 6): the root decides in round 4; depth k terminates in round 4 + k.
  const std::vector<int> parents{-1, 0, 0, 1, 1, 2, 5};
  EXPECT_EQ(termination_rounds(parents, 50), (std::vector<int>{4, 5, 5, 6, 6, 6, 7}));
}

TEST(DistributedTermination, LoopUsesLowestIndexOnCycleAsVirtualRoot) {
  // Cycle 0 -> 1 -> 2 -> 0 with 3 latched to 1. Virtual root 0 ignores its own parent link,
  // so the protocol tree is 0 <- 2 <- 1 <- 3: depths 1, 2, 3; root decides in round 4.
  const std::vector<int> parents{1, 2, 0, 1};
  DistributedTermination protocol;
  protocol.reset(4);
  Rng rng(1);
  protocol.step(parents, all_of(4), 0.0, rng);
  EXPECT_EQ(protocol.virtual_roots(), module_bit(0));
  EXPECT_EQ(termination_rounds(parents, 50), (std::vector<int>{4, 6, 5, 7}));

  // The lowest index need not be module 0: cycle 4 -> 2 -> 3 -> 4, tail 0 -> 1 -> 4.
  const std::vector<int> other{1, 4, 3, 4, 2};
  protocol.reset(5);
  protocol.step(other, all_of(5), 0.0, rng);
  EXPECT_EQ(protocol.virtual_roots(), module_bit(2));
  // Tree rooted at 2: 2 <- 4 <- {1, 3}, 1 <- 0. Depths: 4:1, 1:2, 3:2, 0:3.
  EXPECT_EQ(termination_rounds(other, 50), (std::vector<int>{7, 6, 4, 6, 5}));
}

TEST(DistributedTermination, SeparateComponentsTerminateIndependently) {
  // {0 <- 1} and {2 <- 3 <- 4}: each root decides on its own component.
  const std::vector<int> parents{-1, 0, -1, 2, 3};
  EXPECT_EQ(termination_rounds(parents, 50), (std::vector<int>{2, 3, 3, 4, 5}));
}

TEST(DistributedTermination, OmegaIsWithdrawnWhenAModuleStopsBeingLocalOk) {
  const std::vector<int> parents{-1, 0, 1, 2};  // root 0, leaf 3: the root would decide in round 4
  DistributedTermination protocol;
  protocol.reset(4);
  Rng rng(1);
  const ModuleMask all = all_of(4);
  protocol.step(parents, all, 0.0, rng);  // round 1: {3}
  protocol.step(parents, all, 0.0, rng);  // round 2: {3, 2}
  EXPECT_EQ(protocol.omega(), 0b1100u);
  // Round 3: module 1 drifts off its target just before it would vouch for its subtree.
  protocol.step(parents, all & ~module_bit(1), 0.0, rng);
  EXPECT_EQ(protocol.omega(), 0b1100u);
  // Round 4: back in place and sending again, but the root has nothing from it yet.
  protocol.step(parents, all, 0.0, rng);
  EXPECT_EQ(protocol.omega(), 0b1110u);
  EXPECT_EQ(protocol.terminated(), 0u);
  protocol.step(parents, all, 0.0, rng);  // round 5: the root decides, one round late
  EXPECT_EQ(protocol.terminated(), module_bit(0));
}

TEST(DistributedTermination, WithdrawalStopsTheWave) {
  // Module 2 (depth 2) leaves in round 3, the round in which it would first have vouched for
  // its subtree, and stays away: the wave from the leaf stops below it and nothing above 2
  // ever sends.
  const std::vector<int> parents{-1, 0, 1, 2, 3};  // leaf 4 at depth 4
  DistributedTermination protocol;
  protocol.reset(5);
  Rng rng(1);
  const ModuleMask all = all_of(5), without_2 = all & ~module_bit(2);
  protocol.step(parents, all, 0.0, rng);        // round 1: {4}
  protocol.step(parents, all, 0.0, rng);        // round 2: {4, 3}
  protocol.step(parents, without_2, 0.0, rng);  // round 3: 2 would have joined; it withdraws
  EXPECT_EQ(protocol.omega(), 0b11000u);
  protocol.step(parents, without_2, 0.0, rng);  // round 4: the wave that did start stops at 2
  EXPECT_EQ(protocol.omega(), 0b11000u);
  for (int round = 5; round <= 40; ++round) protocol.step(parents, without_2, 0.0, rng);
  EXPECT_EQ(protocol.omega(), 0b11000u);
  EXPECT_EQ(protocol.terminated(), 0u);
}

TEST(DistributedTermination, PermanentWithdrawalBlocksTheRoot) {
  // The root's child leaves in round 3 (before the root's round-4 decision) for good.
  const std::vector<int> parents{-1, 0, 1, 2};
  DistributedTermination protocol;
  protocol.reset(4);
  Rng rng(1);
  for (int round = 1; round <= 40; ++round) {
    protocol.step(parents, round < 3 ? all_of(4) : all_of(4) & ~module_bit(1), 0.0, rng);
  }
  EXPECT_EQ(protocol.terminated(), 0u);
  EXPECT_EQ(protocol.omega(), 0b1100u);  // the subtree below 1 still vouches for itself
}

TEST(DistributedTermination, StaleDecisionDoesNotStopAModuleOutOfPlace) {
  // Messages climb one hop per round, so the root decides on what its subtree reported
  // depth rounds ago. Module 2 leaving in round 3 is too late to stop the root's round-4
  // decision (1 vouched in round 3 on 2's round-2 Omega), but 2 does not terminate while it
  // is out of place, and neither does 3 below it, so the episode does not end.
  const std::vector<int> parents{-1, 0, 1, 2};
  DistributedTermination protocol;
  protocol.reset(4);
  Rng rng(1);
  for (int round = 1; round <= 40; ++round) {
    protocol.step(parents, round < 3 ? all_of(4) : all_of(4) & ~module_bit(2), 0.0, rng);
    if (round == 3) {
      EXPECT_EQ(protocol.omega(), 0b1010u);
    }
    if (round == 4) {
      EXPECT_EQ(protocol.terminated(), module_bit(0));
    }
  }
  EXPECT_EQ(protocol.terminated(), module_bit(0) | module_bit(1));
  EXPECT_FALSE(protocol.all_terminated());
}

TEST(DistributedTermination, Omega2OnlyStopsModulesThatAreInPlace) {
  // Documented choice (termination.hpp): a module that receives Omega2 but is no longer
  // local_ok does not terminate, and so does not pass Omega2 on.
  const std::vector<int> parents{-1, 0, 1};
  DistributedTermination protocol;
  protocol.reset(3);
  Rng rng(1);
  for (int round = 1; round <= 3; ++round) protocol.step(parents, all_of(3), 0.0, rng);
  ASSERT_EQ(protocol.terminated(), module_bit(0));  // root decided in round 3
  for (int round = 4; round <= 20; ++round) protocol.step(parents, all_of(3) & ~module_bit(1), 0.0, rng);
  EXPECT_EQ(protocol.terminated(), module_bit(0));
  // Once 1 is back in place the root's repeated Omega2 reaches it, then 2.
  protocol.step(parents, all_of(3), 0.0, rng);
  EXPECT_EQ(protocol.terminated(), module_bit(0) | module_bit(1));
  protocol.step(parents, all_of(3), 0.0, rng);
  EXPECT_TRUE(protocol.all_terminated());
}

TEST(DistributedTermination, TerminationIsFinal) {
  const std::vector<int> parents{-1, 0};
  DistributedTermination protocol;
  protocol.reset(2);
  Rng rng(1);
  for (int round = 0; round < 3; ++round) protocol.step(parents, 0b11, 0.0, rng);
  ASSERT_TRUE(protocol.all_terminated());
  protocol.step(parents, 0, 0.0, rng);
  EXPECT_TRUE(protocol.all_terminated());
  protocol.reset(2);
  EXPECT_EQ(protocol.terminated(), 0u);
  EXPECT_FALSE(protocol.all_terminated());
}

TEST(DistributedTermination, MessageLossDelaysButIsDeterministic) {
  // A binary tree of 7 modules: the root needs both children's Omega in the same round.
  const std::vector<int> parents{-1, 0, 0, 1, 1, 2, 2};
  const std::vector<int> lossless = termination_rounds(parents, 1000);
  ASSERT_EQ(lossless, (std::vector<int>{3, 4, 4, 5, 5, 5, 5}));
  int later = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const std::vector<int> lossy = termination_rounds(parents, 1000, 0.5, seed);
    EXPECT_EQ(lossy, termination_rounds(parents, 1000, 0.5, seed)) << "seed " << seed;
    for (int i = 0; i < 7; ++i) {
      ASSERT_GE(lossy[i], lossless[i]) << "seed " << seed << " module " << i;
    }
    later += lossy[6] > lossless[6];
  }
  // Every seed terminates; with half the messages lost the last module nearly always stops
  // later than without loss.
  EXPECT_GE(later, 18);
}

TEST(DistributedTermination, NearTotalLossPreventsTermination) {
  const std::vector<int> parents{-1, 0, 1, 2};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const std::vector<int> rounds = termination_rounds(parents, 300, 0.99, seed);
    EXPECT_EQ(rounds[3], -1) << "seed " << seed;
  }
}

// ---- The modes at the environment level ----

EnvSettings mode_settings(TerminationMode termination) {
  EnvSettings s;
  s.episode.termination = termination;
  return s;
}

/// Protocol depth of each module in a tree of parent pointers (root: 0).
int max_depth(const std::vector<int>& parents) {
  int deepest = 0;
  for (int i = 0; i < static_cast<int>(parents.size()); ++i) {
    int depth = 0;
    for (int v = i; parents[v] >= 0; v = parents[v]) ++depth;
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

std::shared_ptr<const Task> in_place_task(const char* shape) {
  const Configuration c = make_builtin_shape(shape, 12);
  return std::make_shared<Task>(make_task("in place", c, c, true));
}

void run_idle(Env& env, int max_steps) {
  const std::vector<float> idle(3 * env.size(), 0.0f);
  for (int k = 0; k < max_steps && !env.done(); ++k) env.step(idle);
}

TEST(EnvTermination, DistributedOnAStartThatIsTheTarget) {
  const auto task = in_place_task("rectangle");
  const int depth = max_depth(task->start.parents);
  ASSERT_GE(depth, 2);
  Env env(task, mode_settings(TerminationMode::distributed));
  env.reset(4);
  const std::vector<float> idle(3 * env.size(), 0.0f);
  for (int t = 1; t <= depth; ++t) {
    env.step(idle);
    EXPECT_EQ(env.terminated_modules(), 0u) << "step " << t;
  }
  env.step(idle);  // step depth + 1: the root decides
  EXPECT_EQ(mask_count(env.terminated_modules()), 1);
  run_idle(env, 100);
  EXPECT_TRUE(env.done());
  EXPECT_FALSE(env.truncated());
  EXPECT_EQ(env.step_count(), 2 * depth + 1);
  EXPECT_TRUE(env.metrics().terminated);
}

TEST(EnvTermination, MessageLossDelaysTheEpisodeDeterministically) {
  const auto task = in_place_task("rectangle");
  const int lossless = 2 * max_depth(task->start.parents) + 1;
  EnvSettings s = mode_settings(TerminationMode::distributed);
  s.faults.message_loss = 0.5;
  s.episode.t_max = 3000;
  Env env(task, s);
  std::vector<int> lengths;
  for (std::uint64_t seed : {4, 4, 5}) {
    env.reset(seed);
    run_idle(env, 3000);
    EXPECT_TRUE(env.done());
    EXPECT_FALSE(env.truncated()) << "seed " << seed;
    lengths.push_back(env.step_count());
  }
  EXPECT_EQ(lengths[0], lengths[1]);  // same seed, same episode
  EXPECT_GT(lengths[0], lossless);
  EXPECT_GT(lengths[2], lossless);
}

TEST(EnvTermination, DistributedHandlesTheLoopOfPhi) {
  const auto task = in_place_task("phi");
  Env env(task, mode_settings(TerminationMode::distributed));
  env.reset(4);
  run_idle(env, 100);
  EXPECT_TRUE(env.done());
  EXPECT_FALSE(env.truncated());
  EXPECT_EQ(mask_count(env.terminated_modules()), 12);
}

TEST(EnvTermination, GlobalEndsWhenAllModulesComplete) {
  Env env(in_place_task("triangle"), mode_settings(TerminationMode::global));
  env.reset(4);
  run_idle(env, 100);
  EXPECT_EQ(env.step_count(), 1);
  EXPECT_TRUE(env.done());
  EXPECT_FALSE(env.truncated());
  // The global check does not use the protocol.
  EXPECT_EQ(env.terminated_modules(), 0u);
}

TEST(EnvTermination, GlobalDoesNotEndWhileAModuleIsOff) {
  EnvSettings s = mode_settings(TerminationMode::global);
  s.episode.t_max = 30;
  const auto task = in_place_task("triangle");
  // A leaf (latched, nobody latched to it) lets go and drives away; the others idle.
  int leaf = -1;
  for (int i = 0; i < task->size() && leaf < 0; ++i) {
    const auto& p = task->start.parents;
    if (p[i] >= 0 && std::find(p.begin(), p.end(), i) == p.end()) leaf = i;
  }
  ASSERT_GE(leaf, 0);
  Env env(task, s);
  env.reset(4);
  std::vector<float> actions(3 * env.size(), 0.0f);
  actions[3 * leaf] = 1.0f;
  actions[3 * leaf + 2] = -1.0f;
  for (int t = 0; t < 30; ++t) env.step(actions);
  EXPECT_TRUE(env.done());
  EXPECT_TRUE(env.truncated());
  EXPECT_EQ(env.step_count(), 30);
  EXPECT_FALSE(env.metrics().terminated);
}

TEST(EnvTermination, FixedEndsAtFixedSteps) {
  EnvSettings s = mode_settings(TerminationMode::fixed);
  s.episode.fixed_steps = 7;
  Env env(in_place_task("arrow"), s);
  env.reset(4);
  run_idle(env, 6);
  EXPECT_FALSE(env.done());
  run_idle(env, 100);
  EXPECT_TRUE(env.done());
  EXPECT_EQ(env.step_count(), 7);
  EXPECT_FALSE(env.truncated());
  // Further steps are ignored.
  run_idle(env, 1);
  EXPECT_EQ(env.step_count(), 7);
}

TEST(EnvTermination, TMaxTruncates) {
  EnvSettings s = mode_settings(TerminationMode::fixed);
  s.episode.fixed_steps = 50;
  s.episode.t_max = 12;
  Env env(in_place_task("arrow"), s);
  env.reset(4);
  run_idle(env, 11);
  EXPECT_FALSE(env.done());
  EXPECT_FALSE(env.truncated());
  run_idle(env, 100);
  EXPECT_TRUE(env.done());
  EXPECT_TRUE(env.truncated());
  EXPECT_EQ(env.step_count(), 12);
  EXPECT_FALSE(env.metrics().terminated);

  // Fixed steps equal to T_max: the criterion, not truncation.
  s.episode.fixed_steps = 12;
  Env same(in_place_task("arrow"), s);
  same.reset(4);
  run_idle(same, 100);
  EXPECT_EQ(same.step_count(), 12);
  EXPECT_FALSE(same.truncated());
}

TEST(EnvTermination, DistributedTruncatedWhenTargetIsElsewhere) {
  // r2t with idle modules: nobody is at its target, so the protocol never ends it.
  EnvSettings s = mode_settings(TerminationMode::distributed);
  s.episode.t_max = 20;
  auto task = std::make_shared<Task>(make_task(s.task, s.world.radius));
  Env env(task, s);
  env.reset(4);
  run_idle(env, 100);
  EXPECT_EQ(env.step_count(), 20);
  EXPECT_TRUE(env.truncated());
}

TEST(EnvTermination, TerminatedModulesHoldStill) {
  // Once a module has terminated its actions are ignored: it neither moves nor lets go.
  const auto task = in_place_task("rectangle");
  Env env(task, mode_settings(TerminationMode::distributed));
  env.reset(4);
  const int n = env.size();
  const std::vector<float> idle(3 * n, 0.0f);
  while (env.terminated_modules() == 0) env.step(idle);
  const int root = std::countr_zero(env.terminated_modules());
  const Vec2 before = env.positions()[root];
  std::vector<float> push(3 * n, 0.0f);
  push[3 * root] = 1.0f;
  push[3 * root + 2] = 1.0f;
  env.step(push);
  EXPECT_LT((env.positions()[root] - before).norm(), 0.01);
  EXPECT_EQ(env.parents()[root], task->start.parents[root]);
}

}  // namespace
}  // namespace ffr

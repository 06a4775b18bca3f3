// The greedy law (deploy/greedy_law.hpp) against hand-computed actions, and the
// GreedyController that drives every module by it still builds the shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "deploy/greedy_law.hpp"
#include "env/base_controller.hpp"
#include "env/controller.hpp"
#include "env/env.hpp"
#include "env/observation.hpp"
#include "env/rollout.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

constexpr std::size_t kSlots = 8;

/// A free module's observation with every neighbour slot empty.
std::vector<float> observation(float goal_x, float goal_y, float vx, float vy) {
  std::vector<float> o(obs::kOwnSize + kSlots * obs::kNeighbourSize, 0.0f);
  o[obs::kGoal] = goal_x;
  o[obs::kGoal + 1] = goal_y;
  o[obs::kVelocity] = vx;
  o[obs::kVelocity + 1] = vy;
  return o;
}

std::vector<float> act(const std::vector<float>& o) {
  std::vector<float> a(3);
  deploy::greedy_action(o.data(), kSlots, deploy::GreedyParameters{}, a.data());
  return a;
}

TEST(GreedyLaw, FarFromTheGoalItDrivesAtFullSpeedTowardsIt) {
  // desired = v_max (1, 0); force = m (c v + 4 (v - 0)) = 1 (2 + 4) = 6 of f_max 6.07.
  const auto a = act(observation(2.0f, 0.0f, 0.0f, 0.0f));
  EXPECT_FLOAT_EQ(a[0], 6.0f / 6.07f);
  EXPECT_FLOAT_EQ(a[1], 0.0f);
  EXPECT_EQ(a[2], 0.0f) << "a free module with no target parent in reach holds";
}

TEST(GreedyLaw, NearTheGoalTheSpeedFallsWithTheDistance) {
  // distance 0.25: desired speed min(1, 2 x 0.25) = 0.5 along (0, 1); v = (0.1, 0.2).
  // force_x = 2 x 0 + 4 (0 - 0.1) = -0.4; force_y = 2 x 0.5 + 4 (0.5 - 0.2) = 2.2.
  const auto a = act(observation(0.0f, 0.25f, 0.1f, 0.2f));
  EXPECT_NEAR(a[0], -0.4 / 6.07, 1e-6);
  EXPECT_NEAR(a[1], 2.2 / 6.07, 1e-6);
}

TEST(GreedyLaw, ForceIsClippedToTheMotorRange) {
  // Moving away at full speed: force_x = 2 x 1 + 4 (1 + 1) = 10 > f_max.
  const auto a = act(observation(5.0f, 0.0f, -1.0f, 0.0f));
  EXPECT_EQ(a[0], 1.0f);
}

TEST(GreedyLaw, LatchesOntoATouchingTargetParentAndLetsGoOnlyAsALeaf) {
  auto o = observation(0.0f, 0.0f, 0.0f, 0.0f);
  o[obs::kTargetParent] = 1.04f;  // touching: centre distance <= 2r + c_tol = 1.05
  o[obs::kTargetParentNear] = 1.0f;
  EXPECT_EQ(act(o)[2], 1.0f) << "free, touching its target parent: latch";
  o[obs::kTargetParent] = 1.2f;
  EXPECT_EQ(act(o)[2], 0.0f) << "its target parent within d but not touching: hold";

  o[obs::kLatched] = 1.0f;  // latched to another module (parent is not target)
  EXPECT_EQ(act(o)[2], -1.0f) << "a leaf on the wrong parent lets go";
  o[obs::kOwnSize + 3 * obs::kNeighbourSize + obs::kSlotIsChild] = 1.0f;
  EXPECT_EQ(act(o)[2], 0.0f) << "a module with a child holds: letting go would disintegrate";
  o[obs::kTargetParent] = 1.0f;
  EXPECT_EQ(act(o)[2], 1.0f) << "touching its target parent, it switches even with a child";
  o[obs::kParentIsTarget] = 1.0f;
  EXPECT_EQ(act(o)[2], 0.0f) << "on its target parent already: hold";
}

TEST(GreedyLaw, AModuleWhoseTargetParentIsItsOwnChildWaits) {
  // The root of a start tree whose target parent is one of its children: the environment
  // never latches a child (it is linked already), so a latch command would latch another
  // touching module, which closes a cycle when that is a descendant.
  auto o = observation(1.0f, 0.0f, 0.0f, 0.0f);
  o[obs::kTargetParent] = 1.0f;
  o[obs::kTargetParentNear] = 1.0f;
  float* slot = o.data() + obs::kOwnSize + 2 * obs::kNeighbourSize;
  slot[obs::kSlotIsTargetParent] = 1.0f;
  slot[obs::kSlotPresent] = 1.0f;
  EXPECT_EQ(act(o)[2], 1.0f) << "touching a target parent that is no child: latch";
  slot[obs::kSlotIsChild] = 1.0f;
  EXPECT_EQ(act(o)[2], 0.0f) << "the touching target parent is its own child: hold";
  EXPECT_FLOAT_EQ(act(o)[0], 6.0f / 6.07f) << "it still drives towards its goal";
  slot[obs::kSlotIsChild] = 0.0f;
  o[obs::kOwnSize + 5 * obs::kNeighbourSize + obs::kSlotIsChild] = 1.0f;
  EXPECT_EQ(act(o)[2], 1.0f) << "another slot's child does not stop the switch";
}

TEST(GreedyLaw, AModuleHoldingChildrenDrivesWithTheLoadedGain) {
  deploy::GreedyParameters p;
  p.loaded_gain = 0.4f;
  auto o = observation(5.0f, 0.0f, -1.0f, 0.0f);  // the law's force is clipped to 1 (above)
  std::vector<float> a(3);
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_EQ(a[0], 1.0f) << "a module without children drives as the greedy law";
  o[obs::kOwnSize + 5 * obs::kNeighbourSize + obs::kSlotIsChild] = 1.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], 0.4f) << "the gain scales the clipped force, so the motor range holds";
  o[obs::kGoal] = 0.0f;
  o[obs::kGoal + 1] = 0.25f;
  o[obs::kVelocity] = 0.1f;
  o[obs::kVelocity + 1] = 0.2f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 0.4 * -0.4 / 6.07, 1e-6);  // the hand values of NearTheGoal..., times 0.4
  EXPECT_NEAR(a[1], 0.4 * 2.2 / 6.07, 1e-6);
  EXPECT_EQ(a[2], 0.0f) << "the link is the law's";
}

TEST(GreedyLaw, WithASpeedLeadTheDesiredSpeedLeadsTheModulesOwnByAtMostIt) {
  deploy::GreedyParameters p;
  p.speed_lead = 0.5f;
  std::vector<float> a(3);
  auto o = observation(0.0f, 2.0f, 0.0f, 0.0f);
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // At rest: desired (0, 0.5) instead of (0, 1); force = 1 (2 x 0.5 + 4 x 0.5) = 3.
  EXPECT_FLOAT_EQ(a[0], 0.0f);
  EXPECT_FLOAT_EQ(a[1], 3.0f / 6.07f);
  o[obs::kVelocity] = 0.3f;
  o[obs::kVelocity + 1] = 0.4f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // |v| = 0.5, so desired (0, 1), the law's own: x: 4 (0 - 0.3) = -1.2; y: 2 + 4 (1 - 0.4) = 4.4.
  EXPECT_NEAR(a[0], -1.2 / 6.07, 1e-6);
  EXPECT_NEAR(a[1], 4.4 / 6.07, 1e-6);
  o[obs::kGoal + 1] = 0.1f;
  o[obs::kVelocity] = 0.0f;
  o[obs::kVelocity + 1] = 0.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // Near the goal the profile's 2 |g| = 0.2 is below the lead: force = 6 x 0.2 = 1.2.
  EXPECT_NEAR(a[1], 1.2 / 6.07, 1e-6);
  EXPECT_EQ(a[2], 0.0f) << "the link is the law's";
}

TEST(GreedyLaw, TheApproachGainSetsTheDesiredSpeedNearTheGoal) {
  deploy::GreedyParameters p;
  EXPECT_EQ(p.approach_gain, 2.0f) << "the greedy law's own";
  p.approach_gain = 3.0f;
  std::vector<float> a(3);
  auto o = observation(0.0f, 0.25f, 0.0f, 0.0f);
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // At rest 0.25 m from the goal: desired 3 x 0.25 = 0.75 instead of 0.5; force = 6 x 0.75.
  EXPECT_FLOAT_EQ(a[0], 0.0f);
  EXPECT_NEAR(a[1], 4.5 / 6.07, 1e-6);
  o[obs::kGoal + 1] = 0.4f;
  o[obs::kVelocity + 1] = 0.5f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // 3 x 0.4 is above v_max, so desired 1: force = 2 + 4 (1 - 0.5) = 4 (the law's 2 x 0.4 = 0.8: 3.2).
  EXPECT_NEAR(a[1], 4.0 / 6.07, 1e-6);
  p.speed_lead = 0.2f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // The lead still caps it: desired 0.5 + 0.2 = 0.7, force = 1.4 + 0.8 = 2.2.
  EXPECT_NEAR(a[1], 2.2 / 6.07, 1e-6);
  EXPECT_EQ(a[2], 0.0f) << "the link is the law's";
}

TEST(GreedyLaw, TheClosingCapSlowsAModuleBeforeItHitsAnUnlinkedOne) {
  deploy::GreedyParameters p;
  EXPECT_EQ(p.closing_cap, 0.0f) << "the greedy law's own: no cap";
  p.closing_cap = 0.2f;
  std::vector<float> a(3);
  auto o = observation(2.0f, 0.0f, 0.0f, 0.0f);
  float* slot = o.data() + obs::kOwnSize;
  slot[obs::kSlotPresent] = 1.0f;
  slot[obs::kSlotPosition] = 1.25f;  // centres 1.25, the gap beyond 2r + c_tol = 1.05 is 0.2
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  // Allowed closing speed 0.2 + 3 x 0.2 = 0.8 onto the neighbour at rest: desired (0.8, 0),
  // force = 1 (2 x 0.8 + 4 x 0.8) = 4.8.
  EXPECT_NEAR(a[0], 4.8 / 6.07, 1e-6);
  EXPECT_FLOAT_EQ(a[1], 0.0f);
  slot[obs::kSlotPosition] = 1.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 1.2 / 6.07, 1e-6) << "touching: desired 0.2, the cap itself";
  slot[obs::kSlotVelocity] = 0.5f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 4.2 / 6.07, 1e-6) << "the neighbour moves away at 0.5: desired 0.7";
  slot[obs::kSlotVelocity] = 0.0f;
  slot[obs::kSlotPosition] = 0.0f;
  slot[obs::kSlotPosition + 1] = 1.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], 6.0f / 6.07f) << "a neighbour beside the path does not slow it";
  EXPECT_FLOAT_EQ(a[1], 0.0f);
  slot[obs::kSlotPosition] = 1.0f;
  slot[obs::kSlotPosition + 1] = 0.0f;
  for (const int linked : {obs::kSlotIsParent, obs::kSlotIsChild}) {
    slot[linked] = 1.0f;
    deploy::greedy_action(o.data(), kSlots, p, a.data());
    EXPECT_FLOAT_EQ(a[0], 6.0f / 6.07f) << "a linked module cannot be hit (SPEC §5)";
    slot[linked] = 0.0f;
  }
  slot[obs::kSlotPresent] = 0.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], 6.0f / 6.07f) << "an empty slot is no neighbour";
}

TEST(GreedyLaw, TheLoadedHoldMovesALoadedModuleWithItsLinksAlongThem) {
  deploy::GreedyParameters p;
  EXPECT_EQ(p.loaded_hold, 0.0f) << "the greedy law's own: no hold";
  p.loaded_hold = 0.5f;
  std::vector<float> a(3);
  auto o = observation(-2.0f, 2.0f, 0.0f, 0.0f);  // desired v_max (-1, 1) / sqrt 2
  o[obs::kLatched] = 1.0f;
  float* parent = o.data() + obs::kOwnSize;
  parent[obs::kSlotPresent] = 1.0f;
  parent[obs::kSlotIsParent] = 1.0f;
  parent[obs::kSlotPosition] = 1.0f;  // at +x: the goal's -x part pulls the latch apart
  float* child = parent + obs::kNeighbourSize;
  child[obs::kSlotPresent] = 1.0f;
  child[obs::kSlotPosition + 1] = -1.0f;  // at -y, not yet flagged as a child
  const float law = 6.0f / std::sqrt(2.0f) / 6.07f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], -law) << "a module without children drives as the greedy law";
  EXPECT_FLOAT_EQ(a[1], law);
  child[obs::kSlotIsChild] = 1.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], -0.5f * law) << "half of the pull away from the parent is held";
  EXPECT_FLOAT_EQ(a[1], 0.5f * law) << "and half of the pull away from the child";
  p.loaded_hold = 1.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 0.0f, 1e-6) << "all of it: the module keeps to its links";
  EXPECT_NEAR(a[1], 0.0f, 1e-6);
  parent[obs::kSlotVelocity] = 0.5f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 3.0 / 6.07, 1e-6) << "it moves with a parent that moves: 2 x 0.5 + 4 (0.5 - 0)";
  parent[obs::kSlotVelocity] = 0.0f;
  o[obs::kParentIsTarget] = 1.0f;
  p.loaded_hold_seated = 0.5f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], -0.5f * law) << "on its target parent it keeps half of the hold";
  EXPECT_FLOAT_EQ(a[1], 0.5f * law);
  p.loaded_hold_seated = 0.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_FLOAT_EQ(a[0], -law) << "and none of it";
  o[obs::kParentIsTarget] = 0.0f;
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 0.0f, 1e-6) << "off its target parent the whole hold stays";
  p.loaded_hold_seated = 1.0f;
  o[obs::kGoal] = 2.0f;  // the goal now lies beyond the parent: the hold also stops a push into it
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 0.0f, 1e-6);
  child[obs::kSlotIsChild] = 0.0f;
  parent[obs::kSlotIsParent] = 0.0f;
  child[obs::kSlotIsChild] = 1.0f;
  child[obs::kSlotPosition + 1] = 0.0f;
  child[obs::kSlotPosition] = -1.0f;  // a child behind, the former parent now unlinked ahead
  deploy::greedy_action(o.data(), kSlots, p, a.data());
  EXPECT_NEAR(a[0], 0.0f, 1e-6) << "driving away from the child is held";
  EXPECT_NEAR(a[1], law, 1e-6) << "an unlinked neighbour is no link";
}

TEST(GreedyLaw, TheResidualActionIsTheClippedSumWithTheCorrection) {
  const auto o = observation(2.0f, 0.0f, 0.0f, 0.0f);  // greedy: (6/6.07, 0, 0)
  const float correction[3] = {0.5f, -0.25f, 0.7f};
  float a[3];
  deploy::residual_action(o.data(), kSlots, deploy::GreedyParameters{}, correction, a);
  EXPECT_EQ(a[0], 1.0f);
  EXPECT_FLOAT_EQ(a[1], -0.25f);
  EXPECT_FLOAT_EQ(a[2], 0.7f);
}

TEST(GreedyLaw, ParametersComeFromTheWorldSettings) {
  WorldSettings w;
  w.v_max = 0.8;
  w.c_tol = 0.1;
  const deploy::GreedyParameters p = greedy_parameters(w);
  EXPECT_FLOAT_EQ(p.v_max, 0.8f);
  EXPECT_FLOAT_EQ(p.touch_distance, 1.1f);
  EXPECT_FLOAT_EQ(p.f_max, static_cast<float>(w.f_max));
  EXPECT_EQ(p.loaded_gain, 1.0f) << "the greedy controller is the plain law";
  EXPECT_EQ(p.speed_lead, 0.0f);
  EXPECT_EQ(p.approach_gain, static_cast<float>(deploy::kGreedyGain));
  EXPECT_EQ(p.closing_cap, 0.0f);
  EXPECT_EQ(p.loaded_hold, 0.0f);
  EXPECT_EQ(p.loaded_hold_seated, 1.0f);
  const deploy::GreedyParameters tuned = greedy_parameters(w, {0.4, 0.5, 3.0, 0.2, 0.7, 0.3});
  EXPECT_FLOAT_EQ(tuned.loaded_gain, 0.4f);
  EXPECT_FLOAT_EQ(tuned.speed_lead, 0.5f);
  EXPECT_FLOAT_EQ(tuned.approach_gain, 3.0f);
  EXPECT_FLOAT_EQ(tuned.closing_cap, 0.2f);
  EXPECT_FLOAT_EQ(tuned.loaded_hold, 0.7f);
  EXPECT_FLOAT_EQ(tuned.loaded_hold_seated, 0.3f);
}

TEST(GreedyLaw, ActionMapWithoutABaseOnlyClips) {
  EnvSettings s;
  const ActionMap none(BaseController::none, {}, s), greedy(BaseController::greedy, {}, s);
  const auto o = observation(2.0f, 0.0f, 0.0f, 0.0f);
  const std::vector<float> out = {1.5f, -0.2f, -3.0f};
  std::vector<float> a(3), g(3);
  none.apply(o, out, a);
  EXPECT_EQ(a, (std::vector<float>{1.0f, -0.2f, -1.0f}));
  greedy.apply(o, out, g);
  EXPECT_EQ(g[0], 1.0f);
  EXPECT_FLOAT_EQ(g[1], -0.2f);
  EXPECT_EQ(g[2], -1.0f);
}

TEST(GreedyLaw, TheActionMapPassesItsTuningToItsBase) {
  EnvSettings s;
  const ActionMap gentle(BaseController::greedy, {0.4, 0.0}, s), soft_start(BaseController::greedy, {1.0, 0.5}, s);
  auto o = observation(2.0f, 0.0f, 0.0f, 0.0f);
  o[obs::kOwnSize + obs::kSlotIsChild] = 1.0f;
  const std::vector<float> zero = {0.0f, 0.0f, 0.0f};
  std::vector<float> a(3);
  gentle.apply(o, zero, a);
  EXPECT_FLOAT_EQ(a[0], 0.4f * static_cast<float>(6.0 / s.world.f_max));
  soft_start.apply(o, zero, a);
  EXPECT_FLOAT_EQ(a[0], static_cast<float>(3.0 / s.world.f_max)) << "from rest, half the desired speed";
}

/// `episodes` greedy episodes of `task_name` at `modules` modules and evaluation seed 1000.
RolloutResult greedy_rollout(const char* task_name, int modules, int episodes, bool record) {
  EnvSettings s;
  s.task.name = task_name;
  s.task.modules = modules;
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  GreedyController greedy;
  return run_rollout(task, s, greedy, {episodes, 1000, record}, false);
}

TEST(GreedyLaw, TheGreedyControllerStillBuildsTheShapeWithFewConflicts) {
  const RolloutResult r = greedy_rollout("r2t", 12, 4, false);
  EXPECT_GE(r.summary.congruence.mean, 99.0);
  EXPECT_LE(r.summary.conflict_rate.mean, 10.0);
}

TEST(GreedyLaw, TheClosingCapRemovesMostOfGreedysConflictsOnR2aAtN20) {
  // The base alone, in the simulator: an untrained residual policy acts as this controller.
  EnvSettings s;
  s.task.name = "r2a";
  s.task.modules = 20;
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  const ActionMap capped(BaseController::greedy, {1.0, 0.0, deploy::kGreedyGain, 0.2}, s);
  struct CappedGreedy final : Controller {
    const ActionMap* map = nullptr;
    std::vector<float> zero;
    void act(const Env& env, std::span<float> actions) override {
      zero.assign(actions.size(), 0.0f);
      map->apply(env.observations(), zero, actions);
    }
  } controller;
  controller.map = &capped;
  GreedyController greedy;
  const RolloutResult with_cap = run_rollout(task, s, controller, {4, 1000, false}, false);
  const RolloutResult without = run_rollout(task, s, greedy, {4, 1000, false}, false);
  EXPECT_EQ(with_cap.summary.congruence.mean, 100.0) << "r2a is still built";
  EXPECT_LT(with_cap.summary.conflict_rate.mean, 0.6 * without.summary.conflict_rate.mean)
      << with_cap.summary.conflict_rate.mean << " against greedy's " << without.summary.conflict_rate.mean;
}

TEST(GreedyLaw, TheGreedyControllerClosesNoCycleAtN64) {
  // r2t at N = 64: the start tree's root has one of its children as target parent. Before
  // the law held there, it closed a cycle every step or two for the whole episode.
  const RolloutResult r = greedy_rollout("r2t", 64, 1, true);
  ASSERT_EQ(r.records.size(), 1u);
  int closures = 0;
  for (const ConflictEvent& e : r.records[0].events) closures += e.kind == ConflictKind::closure;
  EXPECT_EQ(closures, 0);
  EXPECT_EQ(r.metrics[0].congruence, 100.0);
}

}  // namespace
}  // namespace ffr

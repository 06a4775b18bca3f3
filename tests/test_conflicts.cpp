#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "env/conflicts.hpp"
#include "env/env.hpp"
#include "core/error.hpp"
#include "env/graph.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

constexpr double kRow = std::numbers::sqrt3 / 2.0;

LinkGraph graph(int n, std::initializer_list<std::pair<int, int>> edges) {
  LinkGraph g(n);
  for (const auto& [i, j] : edges) g.link(i, j);
  return g;
}

Configuration config(std::vector<Vec2> positions, std::vector<int> parents, const char* name = "hand") {
  Configuration c;
  c.name = name;
  c.positions = std::move(positions);
  c.parents = std::move(parents);
  return c;
}

/// Scripted episodes: no jitter, no termination before `steps`, the start is the target
/// unless one is given (so goals sit where the modules start).
class Scripted {
 public:
  explicit Scripted(const Configuration& start, const Configuration* target = nullptr,
                    double collision_speed = 0.5) {
    EnvSettings s;
    s.task.jitter = 0.0;
    s.episode.termination = TerminationMode::fixed;
    s.episode.fixed_steps = 10000;
    s.episode.t_max = 10000;
    s.conflicts.collision_speed = collision_speed;
    task_ = std::make_shared<Task>(make_task("scripted", start, target ? *target : start, false));
    env_ = std::make_unique<Env>(task_, s);
    env_->reset(1);
    actions_.assign(3 * env_->size(), 0.0f);
  }

  Env& env() { return *env_; }
  int n() const { return env_->size(); }
  /// Sets module i's action for the following steps.
  void set(int i, float sx, float sy, float link = 0.0f) {
    actions_[3 * i] = sx;
    actions_[3 * i + 1] = sy;
    actions_[3 * i + 2] = link;
  }
  void idle() { std::fill(actions_.begin(), actions_.end(), 0.0f); }
  void step(int times = 1) {
    for (int k = 0; k < times; ++k) env_->step(actions_);
  }
  /// One step with a one-off link command for module i (it holds afterwards).
  void link_step(int i, float link) {
    actions_[3 * i + 2] = link;
    env_->step(actions_);
    actions_[3 * i + 2] = 0.0f;
  }
  double distance(int i, int j) const { return (env_->positions()[i] - env_->positions()[j]).norm(); }
  const std::vector<ConflictEvent>& events() const { return env_->events(); }

 private:
  std::shared_ptr<Task> task_;
  std::unique_ptr<Env> env_;
  std::vector<float> actions_;
};

// ---- Unit rules ----

TEST(IsDisintegration, HandCases) {
  const LinkGraph chain = graph(4, {{0, 1}, {1, 2}, {2, 3}});
  // Module 1 lets go of 0 while 2 and 3 hang on it.
  EXPECT_TRUE(is_disintegration(chain, graph(4, {{1, 2}, {2, 3}}), 1));
  // The leaf lets go.
  EXPECT_FALSE(is_disintegration(chain, graph(4, {{0, 1}, {1, 2}}), 3));
  // A release inside a loop keeps the rest together.
  const LinkGraph loop = graph(3, {{0, 1}, {1, 2}, {2, 0}});
  EXPECT_FALSE(is_disintegration(loop, graph(3, {{1, 2}, {2, 0}}), 1));
  // A switch that keeps the structure connected: 2 moves from 1 to 0 in a triangle.
  EXPECT_FALSE(is_disintegration(graph(3, {{0, 1}, {1, 2}}), graph(3, {{0, 1}, {0, 2}}), 2));
  // A switch of a module with a child into another component splits its old one.
  EXPECT_TRUE(is_disintegration(graph(6, {{0, 1}, {1, 2}, {2, 3}}), graph(6, {{0, 1}, {2, 3}, {2, 5}}), 2));
  // A hub with three children lets go of its parent 4: 4 is cut off from them.
  const LinkGraph star = graph(5, {{1, 0}, {2, 0}, {3, 0}, {0, 4}});
  EXPECT_TRUE(is_disintegration(star, graph(5, {{1, 0}, {2, 0}, {3, 0}}), 0));
  // A module that was alone.
  EXPECT_FALSE(is_disintegration(LinkGraph(3), LinkGraph(3), 1));
  // Changes elsewhere do not concern module 0's component.
  EXPECT_FALSE(is_disintegration(graph(5, {{0, 1}, {2, 3}, {3, 4}}), graph(5, {{0, 1}, {3, 4}}), 0));
}

TEST(IsClosure, HandCases) {
  const LinkGraph chain = graph(3, {{0, 1}, {1, 2}});
  EXPECT_TRUE(is_closure(chain, LinkGraph(3), 0, 2));
  EXPECT_TRUE(is_closure(chain, chain, 2, 0));  // the closing edge is not a target edge
  EXPECT_FALSE(is_closure(chain, graph(3, {{0, 1}, {1, 2}, {2, 0}}), 0, 2));
  EXPECT_FALSE(is_closure(chain, graph(3, {{0, 2}}), 2, 0));
  // No cycle: joining two components, or a module that is alone.
  EXPECT_FALSE(is_closure(graph(4, {{0, 1}, {2, 3}}), LinkGraph(4), 1, 2));
  EXPECT_FALSE(is_closure(graph(3, {{0, 1}}), LinkGraph(3), 2, 0));
}

TEST(JudgeCollision, FasterTowardsTheOtherIsTheCause) {
  // a at (0, 0), b at (1, 0): normal +x.
  CollisionJudgement j = judge_collision(3, 7, 0, 0, 1, 0, 1.0, 0, -0.3, 0);
  EXPECT_DOUBLE_EQ(j.closing_speed, 1.3);
  EXPECT_EQ(j.cause, 3);
  EXPECT_EQ(j.other, 7);
  j = judge_collision(3, 7, 0, 0, 1, 0, 0.2, 0, -0.9, 0);
  EXPECT_DOUBLE_EQ(j.closing_speed, 1.1);
  EXPECT_EQ(j.cause, 7);
  EXPECT_EQ(j.other, 3);
  // b at rest, hit by a.
  j = judge_collision(0, 1, 0, 0, 1, 0, 0.8, 0, 0, 0);
  EXPECT_DOUBLE_EQ(j.closing_speed, 0.8);
  EXPECT_EQ(j.cause, 0);
  // a catches up with b going the same way: closing 0.2, a is the cause.
  j = judge_collision(0, 1, 0, 0, 1, 0, 1.0, 0, 0.8, 0);
  EXPECT_NEAR(j.closing_speed, 0.2, 1e-12);
  EXPECT_EQ(j.cause, 0);
  // Sliding past each other does not close.
  j = judge_collision(0, 1, 0, 0, 1, 0, 0, 5.0, 0, -5.0);
  EXPECT_DOUBLE_EQ(j.closing_speed, 0.0);
  // Moving apart: negative.
  j = judge_collision(0, 1, 0, 0, 1, 0, -1.0, 0, 1.0, 0);
  EXPECT_DOUBLE_EQ(j.closing_speed, -2.0);
}

TEST(JudgeCollision, OnlyTheNormalComponentCounts) {
  // a at (1, 1), b at (1.6, 1.8): normal (0.6, 0.8). a's speed towards b: 0.6; b's towards a: 0.8.
  const CollisionJudgement j = judge_collision(0, 1, 1, 1, 1.6, 1.8, 1.0, 0.0, 0.0, -1.0);
  EXPECT_NEAR(j.closing_speed, 1.4, 1e-12);
  EXPECT_EQ(j.cause, 1);
  EXPECT_EQ(j.other, 0);
}

TEST(ConflictKind, NamesRoundTrip) {
  for (ConflictKind k : {ConflictKind::collision, ConflictKind::disintegration, ConflictKind::closure}) {
    EXPECT_EQ(conflict_kind_from_string(to_string(k)), k);
  }
  EXPECT_EQ(to_string(ConflictKind::disintegration), "disintegration");
  EXPECT_THROW(conflict_kind_from_string("crash"), Error);
}

// ---- Collisions in scripted episodes ----

/// Two modules at (0, 0) and (1, 0), 1 latched to 0. Step 1: 1 lets go (a leaf: no
/// conflict); then it drives off along +x and coasts to a stop, leaving a gap of about 1.
Scripted separated_pair(double collision_speed = 0.5) {
  Scripted s(config({{0, 0}, {1, 0}}, {kNoParent, 0}), nullptr, collision_speed);
  s.link_step(1, -1.0f);
  s.set(1, 1.0f, 0.0f);
  s.step(8);
  s.idle();
  s.step(25);
  return s;
}

/// Drives both until they touch (or 60 steps); returns the number of steps taken.
int drive_until_contact(Scripted& s, float sx0, float sx1) {
  s.set(0, sx0, 0.0f);
  s.set(1, sx1, 0.0f);
  for (int k = 1; k <= 60; ++k) {
    s.step();
    if (s.distance(0, 1) <= 1.0 + 1e-3) {
      s.step(2);
      return k;
    }
  }
  return -1;
}

TEST(Collision, SeparationIsConflictFree) {
  Scripted s = separated_pair();
  EXPECT_TRUE(s.events().empty());
  EXPECT_EQ(s.env().parents()[1], kNoParent);
  EXPECT_GT(s.distance(0, 1), 1.8);
  EXPECT_LT(s.env().velocities()[1].norm(), 0.05);
}

TEST(Collision, ModuleHittingOneAtRestCausesIt) {
  Scripted s = separated_pair();
  ASSERT_TRUE(s.events().empty());
  const int start_step = s.env().step_count();
  ASSERT_GT(drive_until_contact(s, 0.0f, -1.0f), 0);
  ASSERT_EQ(s.events().size(), 1u);
  const ConflictEvent& e = s.events()[0];
  EXPECT_EQ(e.kind, ConflictKind::collision);
  EXPECT_EQ(e.cause, 1);
  EXPECT_EQ(e.other, 0);
  EXPECT_GT(e.step, start_step);
  EXPECT_LE(e.step, s.env().step_count());
  EXPECT_EQ(s.env().conflict_causes(), module_bit(1));
  EXPECT_DOUBLE_EQ(s.env().metrics().conflict_rate, 50.0);
}

TEST(Collision, HeadOnTheFasterModuleIsTheCause) {
  // Module 0 at full force (v_max), module 1 at a tenth (terminal speed about 0.3).
  Scripted a = separated_pair();
  ASSERT_GT(drive_until_contact(a, 1.0f, -0.1f), 0);
  ASSERT_EQ(a.events().size(), 1u);
  EXPECT_EQ(a.events()[0].kind, ConflictKind::collision);
  EXPECT_EQ(a.events()[0].cause, 0);
  EXPECT_EQ(a.events()[0].other, 1);
  EXPECT_EQ(a.env().conflict_causes(), module_bit(0));

  Scripted b = separated_pair();
  ASSERT_GT(drive_until_contact(b, 0.1f, -1.0f), 0);
  ASSERT_EQ(b.events().size(), 1u);
  EXPECT_EQ(b.events()[0].cause, 1);
  EXPECT_EQ(b.events()[0].other, 0);
}

TEST(Collision, SlowTouchIsNotACollision) {
  // Terminal speed with 10 % force is F_max 0.1 / damping = 0.30 < 0.5 v_max.
  Scripted s = separated_pair();
  ASSERT_GT(drive_until_contact(s, 0.0f, -0.1f), 0);
  EXPECT_TRUE(s.events().empty());
  EXPECT_EQ(s.env().metrics().conflict_rate, 0.0);
  // Pushing on against it afterwards is not a new contact either.
  s.step(10);
  EXPECT_TRUE(s.events().empty());
}

TEST(Collision, ThresholdIsTheSetting) {
  // With the threshold at 0.2 v_max the same slow touch counts.
  Scripted s = separated_pair(0.2);
  ASSERT_GT(drive_until_contact(s, 0.0f, -0.1f), 0);
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0].cause, 1);
}

TEST(Collision, LatchedModulesDoNotCollide) {
  // Module 1 pushes straight into its parent with full force: the joint holds it, no contact.
  Scripted s(config({{0, 0}, {1, 0}}, {kNoParent, 0}));
  s.set(1, -1.0f, 0.0f);
  s.step(20);
  EXPECT_TRUE(s.events().empty());
  EXPECT_GE(s.distance(0, 1), 0.99);
}

// ---- Disintegration ----

TEST(Disintegration, ModuleWithAChildReleases) {
  // Chain 0 <- 1 <- 2 along x; 1 lets go of 0 while 2 hangs on it.
  Scripted s(config({{0, 0}, {1, 0}, {2, 0}}, {kNoParent, 0, 1}));
  s.link_step(1, -1.0f);
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0], (ConflictEvent{1, ConflictKind::disintegration, 1, 0}));
  EXPECT_EQ(s.env().parents()[1], kNoParent);
  EXPECT_EQ(s.env().parents()[2], 1);
  EXPECT_NEAR(s.env().metrics().conflict_rate, 100.0 / 3.0, 1e-12);
}

TEST(Disintegration, BridgeReleasesAndMovesAway) {
  // Left cluster {0, 1, 2} (2 and 1 latched to 0), bridge 3 latched to 1, right cluster
  // {4, 5, 6} hanging on the bridge (4 on 3, 5 and 6 on 4).
  Scripted s(config({{0, 0}, {1, 0}, {0.5, kRow}, {2, 0}, {3, 0}, {3.5, kRow}, {4, 0}},
                    {kNoParent, 0, 0, 1, 3, 4, 4}));
  s.set(3, 0.0f, -1.0f, -1.0f);  // let go and drive away (downwards)
  s.step();
  s.set(3, 0.0f, -1.0f, 0.0f);
  s.step(10);
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0], (ConflictEvent{1, ConflictKind::disintegration, 3, 1}));
  EXPECT_EQ(s.env().conflict_causes(), module_bit(3));
  // The bridge is gone from the left cluster, and the right one still hangs on it (sliding
  // round its shell rather than being towed rigidly: the latch is freeform).
  EXPECT_GT(s.distance(1, 3), 1.3);
  EXPECT_EQ(s.env().parents()[4], 3);
  EXPECT_TRUE(s.env().touching(3, 4));
}

TEST(Disintegration, LeafLettingGoAndDrivingOffIsNot) {
  Scripted s(config({{0, 0}, {1, 0}, {2, 0}}, {kNoParent, 0, 1}));
  s.set(2, 1.0f, 0.0f, -1.0f);
  s.step();
  s.set(2, 1.0f, 0.0f, 0.0f);
  s.step(15);
  EXPECT_EQ(s.env().parents()[2], kNoParent);
  EXPECT_GT(s.distance(1, 2), 2.0);
  EXPECT_TRUE(s.events().empty());
  EXPECT_EQ(s.env().metrics().conflict_rate, 0.0);
}

TEST(Disintegration, ReleaseInsideALoopIsNot) {
  // Triangle with a directed cycle 1 -> 0 -> 2 -> 1: any one link can go.
  Scripted s(config({{0, 0}, {1, 0}, {0.5, kRow}}, {2, 0, 1}));
  s.link_step(1, -1.0f);
  EXPECT_EQ(s.env().parents()[1], kNoParent);
  EXPECT_TRUE(s.events().empty());
}

TEST(Disintegration, SwitchThatKeepsTheStructureConnectedIsNot) {
  // Triangle, 1 on 0 and 2 on 1. Module 2 switches: its only candidate is 0.
  Scripted s(config({{0, 0}, {1, 0}, {0.5, kRow}}, {kNoParent, 0, 1}));
  s.link_step(2, 1.0f);
  EXPECT_EQ(s.env().parents()[2], 0);
  EXPECT_TRUE(s.env().links().linked(0, 2));
  EXPECT_FALSE(s.env().links().linked(1, 2));
  EXPECT_TRUE(s.events().empty());
}

TEST(Disintegration, ReleaseWhenFreeDoesNothing) {
  Scripted s(config({{0, 0}, {1, 0}}, {kNoParent, 0}));
  s.link_step(0, -1.0f);  // 0 is the root: nothing to release
  EXPECT_EQ(s.env().parents()[1], 0);
  EXPECT_TRUE(s.events().empty());
}

// ---- Closure ----

TEST(Closure, LatchClosingACycleThroughANonTargetEdge) {
  // Triangle, 1 on 0 and 2 on 1; the free root 0 latches: its candidate is 2.
  Scripted s(config({{0, 0}, {1, 0}, {0.5, kRow}}, {kNoParent, 0, 1}));
  s.link_step(0, 1.0f);
  EXPECT_EQ(s.env().parents()[0], 2);
  ASSERT_EQ(s.events().size(), 1u);
  EXPECT_EQ(s.events()[0], (ConflictEvent{1, ConflictKind::closure, 0, 2}));
  EXPECT_NEAR(s.env().metrics().conflict_rate, 100.0 / 3.0, 1e-12);
}

TEST(Closure, NoClosureWhenTheClosingEdgeIsATargetEdge) {
  // Same start; the target has the loop 0 -> 2 -> 1 -> 0, so {0, 2} is a target edge.
  const Configuration start = config({{0, 0}, {1, 0}, {0.5, kRow}}, {kNoParent, 0, 1});
  const Configuration target = config({{0, 0}, {1, 0}, {0.5, kRow}}, {2, 0, 1}, "loop");
  Scripted s(start, &target);
  ASSERT_EQ(s.env().task().target_parent[0], 2);
  s.link_step(0, 1.0f);
  EXPECT_EQ(s.env().parents()[0], 2);
  EXPECT_TRUE(s.events().empty());
}

TEST(Closure, SwitchThatClosesALoopAndSplitsCountsOnce) {
  // Rhombus: 0 (0, 0), 1 (1, 0), 2 (0.5, h), 3 (1.5, h); 1 on 0, 2 on 1, 3 on 2.
  // Module 1 switches to its only candidate 3: it closes the loop 1-2-3 through the
  // non-target edge {1, 3} and cuts 0 off. Two conflicts, one cause: CR = 100 / 4.
  Scripted s(config({{0, 0}, {1, 0}, {0.5, kRow}, {1.5, kRow}}, {kNoParent, 0, 1, 2}));
  s.link_step(1, 1.0f);
  EXPECT_EQ(s.env().parents()[1], 3);
  ASSERT_EQ(s.events().size(), 2u);
  EXPECT_EQ(s.events()[0], (ConflictEvent{1, ConflictKind::closure, 1, 3}));
  EXPECT_EQ(s.events()[1], (ConflictEvent{1, ConflictKind::disintegration, 1, 0}));
  EXPECT_EQ(s.env().metrics().conflicts, 2);
  EXPECT_DOUBLE_EQ(s.env().metrics().conflict_rate, 25.0);
}

TEST(Closure, TargetParentIsPreferredAmongCandidates) {
  // 3 touches 1 and 2; its target parent is 2, although 1 is nearer its goal
  // (1.52, h - 0.02): 1.0013 from 1 against 1.0202 from 2.
  const Configuration start =
      config({{0, 0}, {1, 0}, {0.5, kRow}, {1.5, kRow}}, {kNoParent, 0, 0, 1});
  Configuration target = start;
  target.positions[3] = Vec2(1.52, kRow - 0.02);
  target.parents = {kNoParent, 0, 0, 2};
  Scripted s(start, &target);
  s.link_step(3, -1.0f);  // let go of 1 (a leaf)
  s.link_step(3, 1.0f);   // latch again: 2 is the target parent
  EXPECT_EQ(s.env().parents()[3], 2);
  EXPECT_TRUE(s.events().empty());  // {2, 3} is a target edge, and 3 was free
}

TEST(ConflictRate, CountsEachModuleOnce) {
  // Module 0 closes the triangle's loop, lets go (inside a loop: fine), closes it again.
  Scripted s(config({{0, 0}, {1, 0}, {0.5, kRow}}, {kNoParent, 0, 1}));
  s.link_step(0, 1.0f);
  s.link_step(0, -1.0f);
  s.link_step(0, 1.0f);
  ASSERT_EQ(s.events().size(), 2u);
  EXPECT_EQ(s.events()[0], (ConflictEvent{1, ConflictKind::closure, 0, 2}));
  EXPECT_EQ(s.events()[1], (ConflictEvent{3, ConflictKind::closure, 0, 2}));
  EXPECT_EQ(s.env().conflict_causes(), module_bit(0));
  EXPECT_EQ(s.env().metrics().conflicts, 2);
  EXPECT_NEAR(s.env().metrics().conflict_rate, 100.0 / 3.0, 1e-12);
  // A second module causes one: 0 lets go of 2 and 1 lets go of 0 in the same step. Link
  // actions run in module order, each on the topology its predecessors left: 0 opens the
  // loop (no conflict), leaving the chain 2 -> 1 -> 0; then 1 lets go while 2 hangs on it.
  s.set(0, 0.0f, 0.0f, -1.0f);
  s.set(1, 0.0f, 0.0f, -1.0f);
  s.step();
  ASSERT_EQ(s.events().size(), 3u);
  EXPECT_EQ(s.events()[2], (ConflictEvent{4, ConflictKind::disintegration, 1, 0}));
  EXPECT_EQ(s.env().conflict_causes(), module_bit(0) | module_bit(1));
  EXPECT_NEAR(s.env().metrics().conflict_rate, 200.0 / 3.0, 1e-12);
}

TEST(ConflictRate, ResetClearsEventsAndCauses) {
  Scripted s(config({{0, 0}, {1, 0}, {2, 0}}, {kNoParent, 0, 1}));
  s.link_step(1, -1.0f);
  ASSERT_FALSE(s.events().empty());
  s.env().reset(2);
  EXPECT_TRUE(s.env().events().empty());
  EXPECT_EQ(s.env().conflict_causes(), 0u);
  EXPECT_EQ(s.env().metrics().conflict_rate, 0.0);
}

}  // namespace
}  // namespace ffr

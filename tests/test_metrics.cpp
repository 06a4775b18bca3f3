#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

#include "env/controller.hpp"
#include "env/env.hpp"
#include "env/graph.hpp"
#include "env/metrics.hpp"
#include "env/record.hpp"
#include "env/rollout.hpp"
#include "env/shapes.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

LinkGraph graph(int n, std::initializer_list<std::pair<int, int>> edges) {
  LinkGraph g(n);
  for (const auto& [i, j] : edges) g.link(i, j);
  return g;
}

/// A straight chain of n touching modules along x, each latched to its left neighbour.
Configuration line(int n, const std::string& name = "line") {
  Configuration c;
  c.name = name;
  for (int i = 0; i < n; ++i) {
    c.positions.emplace_back(static_cast<double>(i), 0.0);
    c.parents.push_back(i == 0 ? kNoParent : i - 1);
  }
  return c;
}

TEST(Jaccard, HandGraphs) {
  EXPECT_DOUBLE_EQ(jaccard(graph(4, {{0, 1}, {1, 2}}), graph(4, {{1, 2}, {2, 3}})), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(jaccard(graph(4, {{0, 1}, {1, 2}}), graph(4, {{2, 1}, {1, 0}})), 1.0);
  EXPECT_DOUBLE_EQ(jaccard(graph(4, {{0, 1}}), graph(4, {{2, 3}})), 0.0);
  EXPECT_DOUBLE_EQ(jaccard(LinkGraph(4), LinkGraph(4)), 1.0);
  EXPECT_DOUBLE_EQ(jaccard(LinkGraph(4), graph(4, {{0, 3}})), 0.0);
  EXPECT_DOUBLE_EQ(jaccard(graph(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}}), graph(5, {{0, 1}, {1, 2}, {2, 4}})), 2.0 / 5.0);
  // Edges at the top of the 64-bit masks count too.
  EXPECT_DOUBLE_EQ(jaccard(graph(64, {{62, 63}, {0, 63}}), graph(64, {{63, 62}})), 1.0 / 2.0);
}

class CongruenceTest : public ::testing::Test {
 protected:
  // Target: the 4-module line at x = 0..3 (no centring, so slots are where they are).
  const Task task = make_task("line", line(4, "start"), line(4, "target"), false);
  const double tau = 0.25;
};

TEST_F(CongruenceTest, TargetItselfScoresHundred) {
  const Congruence c =
      congruence(task.target.positions, LinkGraph::from_parents(task.target.parents), task, tau);
  EXPECT_DOUBLE_EQ(c.geometric, 1.0);
  EXPECT_DOUBLE_EQ(c.topological, 1.0);
  EXPECT_DOUBLE_EQ(c.score, 100.0);
}

TEST_F(CongruenceTest, AnyPermutationOfModulesScoresHundred) {
  const int n = 4;
  std::vector<int> slot{0, 1, 2, 3};
  int permutations = 0;
  do {
    // Module i sits on slot[i]; its links are the target links of its slot, mapped to modules.
    std::vector<int> module_on(n);
    for (int i = 0; i < n; ++i) module_on[slot[i]] = i;
    std::vector<Vec2> positions(n);
    std::vector<int> parents(n);
    for (int i = 0; i < n; ++i) {
      positions[i] = task.target.positions[slot[i]];
      const int p = task.target.parents[slot[i]];
      parents[i] = p == kNoParent ? kNoParent : module_on[p];
    }
    const Congruence c = congruence(positions, LinkGraph::from_parents(parents), task, tau);
    EXPECT_DOUBLE_EQ(c.score, 100.0) << "permutation " << permutations;
    ++permutations;
  } while (std::next_permutation(slot.begin(), slot.end()));
  EXPECT_EQ(permutations, 24);
}

TEST_F(CongruenceTest, PermutedPositionsWithUnpermutedLinksLoseTopology) {
  // Modules 0 and 3 swap places but keep their links {0,1}, {1,2}, {2,3}. The matching puts
  // module 3 on slot 0 and module 0 on slot 3, so the matched target edges are {3,1}, {1,2},
  // {2,0}; only {1,2} is shared out of 5 distinct edges: h = 1/5.
  std::vector<Vec2> positions = task.target.positions;
  std::swap(positions[0], positions[3]);
  const Congruence c = congruence(positions, LinkGraph::from_parents(task.target.parents), task, tau);
  EXPECT_DOUBLE_EQ(c.geometric, 1.0);
  EXPECT_DOUBLE_EQ(c.topological, 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(c.score, 100.0 * (1.0 + 0.2) / 2.0);
}

TEST_F(CongruenceTest, OneModuleMovedAwayAndUnlinked) {
  // The end module 3 drives 1.0 further out along +x and lets go of module 2. Its own slot
  // stays the nearest one, so the matching is the identity:
  //   g = 3/4 (module 3 is 1.0 > tau from slot 3);
  //   links {0,1}, {1,2} vs target {0,1}, {1,2}, {2,3}: h = 2/3.
  std::vector<Vec2> positions = task.target.positions;
  positions[3] = Vec2(4.0, 0.0);
  const Congruence c = congruence(positions, graph(4, {{0, 1}, {1, 2}}), task, tau);
  EXPECT_DOUBLE_EQ(c.geometric, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(c.topological, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.score, 100.0 * (3.0 / 4.0 + 2.0 / 3.0) / 2.0);
}

TEST_F(CongruenceTest, SmallDisplacementWithinTauStillCounts) {
  std::vector<Vec2> positions = task.target.positions;
  positions[3] += Vec2(0.2, 0.1);  // 0.2236 < tau
  positions[0] += Vec2(-0.26, 0.0);  // just outside tau
  const Congruence c = congruence(positions, LinkGraph::from_parents(task.target.parents), task, tau);
  EXPECT_DOUBLE_EQ(c.geometric, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(c.topological, 1.0);
}

TEST(CongruenceBuiltin, MovedExtremeModuleOnRectangle) {
  // The same rule on a built-in target: move the right-most module (the one largest in x,
  // lowest index on ties) by 1.0 along +x and drop every link it has. Its own slot is then
  // strictly the nearest to it, so the matching is the identity and
  //   g = (N - 1) / N,  h = (E - deg) / E  with E = N - 1 target edges (a tree).
  const Configuration rect = make_builtin_shape("rectangle", 12);
  const Task task = make_task("r2r", rect, rect, false);
  const int n = task.size();
  int m = 0;
  for (int i = 1; i < n; ++i) {
    if (rect.positions[i].x() > rect.positions[m].x() + 1e-9) m = i;
  }
  std::vector<Vec2> positions = rect.positions;
  positions[m] += Vec2(1.0, 0.0);
  std::vector<int> parents = rect.parents;
  int degree = parents[m] == kNoParent ? 0 : 1;
  parents[m] = kNoParent;
  for (int i = 0; i < n; ++i) {
    if (parents[i] == m) {
      parents[i] = kNoParent;
      ++degree;
    }
  }
  ASSERT_GE(degree, 1);
  const int edges = n - 1;
  const Congruence c = congruence(positions, LinkGraph::from_parents(parents), task, 0.25);
  EXPECT_DOUBLE_EQ(c.geometric, (n - 1.0) / n);
  EXPECT_DOUBLE_EQ(c.topological, static_cast<double>(edges - degree) / edges);
}

TEST(CompletionTracker, LastStreakCounts) {
  CompletionTracker t;
  t.reset(3);
  EXPECT_EQ(t.completed(), 0);
  EXPECT_EQ(t.average_time(0.1), 0.0);
  // Steps 0..7. Module 0: complete from 1, leaves at 3, back from 5 on. Module 1: complete
  // from 0 throughout. Module 2: complete at 2 only.
  const std::vector<ModuleMask> frames{0b010, 0b011, 0b111, 0b010, 0b010, 0b011, 0b011, 0b011};
  for (int step = 0; step < static_cast<int>(frames.size()); ++step) t.update(step, frames[step]);
  EXPECT_EQ(t.completed(), 2);
  EXPECT_NEAR(t.average_time(0.1), (5 * 0.1 + 0 * 0.1) / 2.0, 1e-12);
  EXPECT_NEAR(t.average_time(0.5), (5 * 0.5 + 0) / 2.0, 1e-12);
  // Module 2 comes back at step 8; module 0 leaves again.
  t.update(8, 0b110);
  EXPECT_EQ(t.completed(), 2);
  EXPECT_NEAR(t.average_time(0.1), (0 + 8) * 0.1 / 2.0, 1e-12);
  t.update(9, 0);
  EXPECT_EQ(t.completed(), 0);
  EXPECT_EQ(t.average_time(0.1), 0.0);
}

TEST(CompleteModules, NeedsPositionAndExactLinks) {
  const Task task = make_task("line", line(3, "s"), line(3, "t"), false);
  std::vector<Vec2> positions = task.goal;
  LinkGraph links = task.target_links;
  EXPECT_EQ(complete_modules(positions, links, task, 0.25), 0b111u);
  positions[2] += Vec2(0.3, 0.0);
  EXPECT_EQ(complete_modules(positions, links, task, 0.25), 0b011u);
  positions[2] = task.goal[2];
  links.link(0, 2);  // an extra link spoils both of its ends
  EXPECT_EQ(complete_modules(positions, links, task, 0.25), 0b010u);
  links.unlink(0, 2);
  links.unlink(1, 2);  // a missing link too
  EXPECT_EQ(complete_modules(positions, links, task, 0.25), 0b001u);
}

TEST(AverageTime, StartEqualsTargetCompletesAtStepZero) {
  EnvSettings s;
  s.episode.termination = TerminationMode::global;
  const Configuration rect = make_builtin_shape("rectangle", 12);
  auto task = std::make_shared<Task>(make_task("r2r", rect, rect, true));
  Env env(task, s);
  env.reset(5);
  const std::vector<float> idle(3 * env.size(), 0.0f);
  env.step(idle);
  ASSERT_TRUE(env.done());
  const EpisodeMetrics m = env.metrics();
  EXPECT_TRUE(m.terminated);
  EXPECT_EQ(m.steps, 1);
  EXPECT_EQ(m.completed, 12);
  EXPECT_EQ(m.average_time, 0.0);
  EXPECT_DOUBLE_EQ(m.congruence, 100.0);
  EXPECT_EQ(m.conflict_rate, 0.0);
}

/// t_i of every module from the recorded frames alone: the step of the first frame of the
/// streak of complete frames that reaches the end; -1 when the last frame is not complete.
std::vector<int> completion_steps(const EpisodeRecord& record, double tau) {
  const int n = record.size();
  const LinkGraph target = LinkGraph::from_parents(record.target_parents);
  std::vector<int> since(n, -1);
  for (const RecordedFrame& f : record.frames) {
    const LinkGraph links = LinkGraph::from_parents(f.parents);
    for (int i = 0; i < n; ++i) {
      const bool ok = (f.positions[i] - record.goals[i]).norm() <= tau && links.neighbours(i) == target.neighbours(i);
      if (!ok) since[i] = -1;
      else if (since[i] < 0) since[i] = f.step;
    }
  }
  return since;
}

TEST(AverageTime, GreedyEpisodeMatchesRecordedFrames) {
  for (const char* name : {"r2t", "r2a"}) {
    EnvSettings s;
    s.task.name = name;
    s.episode.termination = TerminationMode::global;
    auto task = std::make_shared<Task>(make_task(s.task, s.world.radius));
    Env env(task, s);
    EpisodeRecord record;
    env.record_into(&record);
    env.reset(11);
    GreedyController greedy;
    greedy.begin_episode(env, 11);
    std::vector<float> actions(3 * env.size());
    while (!env.done()) {
      greedy.act(env, actions);
      env.step(actions);
    }
    ASSERT_EQ(static_cast<int>(record.frames.size()), env.step_count() + 1);
    const std::vector<int> since = completion_steps(record, s.episode.tau);
    double total = 0;
    int count = 0;
    for (int t : since) {
      if (t < 0) continue;
      total += t * s.world.dt;
      ++count;
    }
    const EpisodeMetrics m = env.metrics();
    // The global criterion ended it: everything is complete, and not all at the start.
    EXPECT_TRUE(m.terminated) << name;
    EXPECT_EQ(count, 12) << name;
    EXPECT_EQ(m.completed, count) << name;
    ASSERT_GT(count, 0);
    EXPECT_GT(total, 0.0) << name;
    EXPECT_NEAR(m.average_time, total / count, 1e-12) << name;
    EXPECT_NEAR(record.metrics.average_time, m.average_time, 1e-12) << name;
  }
}

TEST(AwayCost, ChargesExactlyTheModulesNotCompleteAfterEachStep) {
  // The same greedy episode twice: rewards do not move anything, so the two differ only by
  // c_a on the modules that are not complete (SPEC §6) after the step.
  EnvSettings s;
  s.task.name = "r2t";
  s.episode.termination = TerminationMode::global;
  s.reward.c_a = 0;
  EnvSettings charged = s;
  charged.reward.c_a = 0.05;
  auto task = std::make_shared<Task>(make_task(s.task, s.world.radius));
  Env free_env(task, s), paid_env(task, charged);
  free_env.reset(11);
  paid_env.reset(11);
  GreedyController greedy;
  greedy.begin_episode(free_env, 11);
  std::vector<float> actions(3 * free_env.size());
  int first_step_charged = -1, last_step_charged = -1;
  while (!free_env.done()) {
    greedy.act(free_env, actions);
    free_env.step(actions);
    paid_env.step(actions);
    int late = 0;
    for (int i = 0; i < free_env.size(); ++i) {
      const double cost = free_env.rewards()[i] - paid_env.rewards()[i];
      ASSERT_TRUE(std::abs(cost) < 1e-6 || std::abs(cost - 0.05) < 1e-6) << "module " << i << ": " << cost;
      late += cost > 0.025;
    }
    EXPECT_EQ(late, free_env.size() - free_env.metrics().completed) << "step " << free_env.step_count();
    if (late > 0) {
      if (first_step_charged < 0) first_step_charged = free_env.step_count();
      last_step_charged = free_env.step_count();
    }
  }
  EXPECT_EQ(first_step_charged, 1);
  EXPECT_EQ(last_step_charged, free_env.step_count() - 1) << "the episode ends when every module is complete";
}

TEST(MeanSem, HandValues) {
  const std::vector<double> four{1, 2, 3, 4};
  const MeanSem a = mean_sem(four);
  EXPECT_EQ(a.n, 4);
  EXPECT_DOUBLE_EQ(a.mean, 2.5);
  // s^2 = (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3; SEM = s / 2.
  EXPECT_DOUBLE_EQ(a.sem, std::sqrt(5.0 / 3.0) / 2.0);

  const std::vector<double> same{7, 7, 7};
  EXPECT_DOUBLE_EQ(mean_sem(same).mean, 7.0);
  EXPECT_DOUBLE_EQ(mean_sem(same).sem, 0.0);

  const std::vector<double> pair{0, 10};
  EXPECT_DOUBLE_EQ(mean_sem(pair).mean, 5.0);
  EXPECT_DOUBLE_EQ(mean_sem(pair).sem, std::sqrt(50.0) / std::sqrt(2.0));  // = 5

  const std::vector<double> one{3.5};
  EXPECT_EQ(mean_sem(one).n, 1);
  EXPECT_DOUBLE_EQ(mean_sem(one).mean, 3.5);
  EXPECT_EQ(mean_sem(one).sem, 0.0);

  const MeanSem none = mean_sem(std::span<const double>());
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.mean, 0.0);
  EXPECT_EQ(none.sem, 0.0);
}

EpisodeMetrics episode(double congruence, double conflict_rate, double average_time = 0) {
  EpisodeMetrics m;
  m.congruence = congruence;
  m.conflict_rate = conflict_rate;
  m.average_time = average_time;
  return m;
}

TEST(SummarizeSeeds, PoolsEpisodesAndTakesTheSemOfThePerSeedMeans) {
  // Seed means: MC 20, 40, 60, CR 10, 10, 40 and AT 1, 2, 3.
  const std::vector<std::vector<EpisodeMetrics>> per_seed{{episode(10, 0, 0.5), episode(30, 20, 1.5)},
                                                          {episode(40, 10, 2)},
                                                          {episode(50, 30, 3), episode(60, 40, 2), episode(70, 50, 4)}};
  const MetricsSummary s = summarize_seeds(per_seed);
  EXPECT_EQ(s.seeds, 3);
  EXPECT_EQ(s.episodes, 6);
  EXPECT_DOUBLE_EQ(s.congruence.mean, 260.0 / 6.0) << "episodes pooled, not seed means averaged";
  // MC: s^2 = (400 + 0 + 400) / 2 = 400, SEM = 20 / sqrt(3). CR: mean 20, s^2 = (100 + 100 + 400) / 2.
  EXPECT_DOUBLE_EQ(s.congruence_seed_sem, 20.0 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(s.conflict_rate_seed_sem, std::sqrt(300.0) / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(s.average_time_seed_sem, 1.0 / std::sqrt(3.0)) << "AT: s^2 = (1 + 0 + 1) / 2";

  const MetricsSummary one = summarize_seeds({per_seed[2]});
  EXPECT_EQ(one.seeds, 1);
  EXPECT_DOUBLE_EQ(one.congruence.mean, 60.0);
  EXPECT_TRUE(std::isnan(one.congruence_seed_sem)) << "one policy has no seed SEM";
  EXPECT_TRUE(std::isnan(one.conflict_rate_seed_sem));
  EXPECT_TRUE(std::isnan(one.average_time_seed_sem));
}

}  // namespace
}  // namespace ffr

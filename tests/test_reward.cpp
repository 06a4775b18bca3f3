#include <gtest/gtest.h>

#include <array>
#include <span>
#include <vector>

#include "env/graph.hpp"
#include "env/reward.hpp"
#include "env/settings.hpp"

namespace ffr {
namespace {

/// N_i of every module for the positions after the step.
std::vector<ModuleMask> neighbours(const std::vector<Vec2>& positions, double radius) {
  std::vector<ModuleMask> out(positions.size());
  neighbour_masks(positions, radius, out);
  return out;
}

LinkGraph graph(int n, std::initializer_list<std::pair<int, int>> edges) {
  LinkGraph g(n);
  for (const auto& [i, j] : edges) g.link(i, j);
  return g;
}

// Four modules. Target links: 0-1, 1-2, 2-3 (a chain). Initial links: 0-2, 2-3.
// Initial mismatches |l^0_ij - l^G_ij| summed over j:
//   module 0: has {2}, wants {1}      -> 2
//   module 1: has {},  wants {0, 2}   -> 2
//   module 2: has {0, 3}, wants {1, 3} -> 2
//   module 3: has {2}, wants {2}      -> 0, so its denominator is max(1, 0) = 1
class TopologicalReward : public ::testing::Test {
 protected:
  const LinkGraph target = graph(4, {{0, 1}, {1, 2}, {2, 3}});
  const LinkGraph initial = graph(4, {{0, 2}, {2, 3}});
};

TEST_F(TopologicalReward, GainingATargetLinkEarnsOneOverInitialMismatch) {
  const LinkGraph after = graph(4, {{0, 2}, {2, 3}, {0, 1}});
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 0), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 1), 1.0 / 2.0);
  // Modules whose links did not change get nothing.
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 2), 0.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 3), 0.0);
}

TEST_F(TopologicalReward, LosingATargetLinkCostsOneOverDenominator) {
  const LinkGraph after = graph(4, {{0, 2}});  // 2-3 is gone
  // Module 3 started matched: denominator max(1, 0) = 1.
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 3), -1.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 2), -1.0 / 2.0);
}

TEST_F(TopologicalReward, GainingANonTargetLinkIsPenalised) {
  const LinkGraph after = graph(4, {{0, 2}, {2, 3}, {1, 3}});
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 1), -1.0 / 2.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 3), -1.0);
}

TEST_F(TopologicalReward, DroppingANonTargetLinkIsRewarded) {
  const LinkGraph after = graph(4, {{2, 3}});  // 0-2 is gone
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 0), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 2), 1.0 / 2.0);
}

TEST_F(TopologicalReward, SwitchToTheTargetParentScoresBothChanges) {
  // Module 0 switches from 2 to 1: loses a wrong link and gains a right one.
  const LinkGraph after = graph(4, {{0, 1}, {2, 3}});
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 0), 2.0 / 2.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 1), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(topological_reward(initial, after, target, initial, 2), 1.0 / 2.0);
  // Later steps are scored against the same initial denominator, not the current mismatch.
  const LinkGraph later = graph(4, {{0, 1}, {1, 2}, {2, 3}});
  EXPECT_DOUBLE_EQ(topological_reward(after, later, target, initial, 1), 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(topological_reward(after, later, target, initial, 2), 1.0 / 2.0);
}

TEST_F(TopologicalReward, RewardsOverAnEpisodeSumToTheRemovedMismatch) {
  // Summed over the steps, (2) telescopes to (mismatch_0 - mismatch_T) / max(1, mismatch_0).
  const std::array<LinkGraph, 4> steps{initial, graph(4, {{2, 3}}), graph(4, {{2, 3}, {1, 2}}),
                                       graph(4, {{2, 3}, {1, 2}, {0, 1}})};
  for (int i = 0; i < 4; ++i) {
    double total = 0;
    for (std::size_t t = 1; t < steps.size(); ++t) total += topological_reward(steps[t - 1], steps[t], target, initial, i);
    EXPECT_DOUBLE_EQ(total, i == 3 ? 0.0 : 1.0) << "module " << i;
  }
}

TEST(GeometricReward, ProjectsDisplacementOnDirectionToGoal) {
  EXPECT_DOUBLE_EQ(geometric_reward({0, 0}, {0.3, 0.4}, {1, 0}), 0.3);
  EXPECT_DOUBLE_EQ(geometric_reward({0, 0}, {0.3, 0.4}, {3, 4}), (0.3 * 3 + 0.4 * 4) / 5.0);
  EXPECT_DOUBLE_EQ(geometric_reward({1, 1}, {0.9, 1.0}, {4, 1}), -0.1);  // moving away
  EXPECT_NEAR(geometric_reward({0, 0}, {0, 0.5}, {2, 0}), 0.0, 1e-15);   // sideways
  // The goal is measured from the position before the step, not after.
  EXPECT_DOUBLE_EQ(geometric_reward({0, 0}, {2, 0}, {1, 0}), 2.0);
}

TEST(GeometricReward, ZeroWhenAlreadyWithinOneMicronOfGoal) {
  EXPECT_EQ(geometric_reward({1, 1}, {1.5, 1}, {1, 1}), 0.0);
  EXPECT_EQ(geometric_reward({1, 1}, {1.5, 1}, {1 + 0.9e-6, 1}), 0.0);
  // Just outside the threshold the projection applies again.
  EXPECT_DOUBLE_EQ(geometric_reward({1, 1}, {1.5, 1}, {1 + 2e-6, 1}), 0.5);
}

TEST(AltruismReward, AddsAlphaTimesMeanField) {
  EXPECT_DOUBLE_EQ(altruism_reward(1.0, 0.5, -0.4), 0.8);
  EXPECT_DOUBLE_EQ(altruism_reward(-0.2, 0.6, 0.5), 0.1);
  EXPECT_DOUBLE_EQ(altruism_reward(0.3, 7.0, 0.0), 0.3);
}

// Three modules; target links 0-1 and 1-2; initially only 1-2. Module 0 latches to 1 in the
// step. Modules 0 and 1 are 1 apart; module 2 is exactly d = 3 from module 1 and farther
// from module 0.
TEST(WriteRewards, MatchesHandComputation) {
  const LinkGraph target = graph(3, {{0, 1}, {1, 2}});
  const LinkGraph initial = graph(3, {{1, 2}});
  const LinkGraph after = graph(3, {{0, 1}, {1, 2}});
  const std::vector<Vec2> before{{-1.0, 0.0}, {1.0, 0.0}, {4.0, 0.0}};
  const std::vector<Vec2> now{{0.0, 0.0}, {1.0, 0.0}, {4.0, 0.0}};
  const std::vector<Vec2> goals{{2.0, 0.0}, {1.0, 0.0}, {4.0, 3.0}};
  RewardSettings s;
  s.c_p = 2.0;
  s.c_q = 0.5;
  s.c_t = 0.1;
  std::vector<float> r(3), mf(3);
  const double global =
      write_rewards(initial, after, target, initial, before, now, goals, neighbours(now, 3.0), {}, s, r, mf);

  // Module 0: mismatch 1 -> 0, denominator 1: top = 1. geo = 1 (moved 1 towards x = 2).
  const double r0 = 2.0 * 1.0 + 0.5 * 1.0 - 0.1;
  // Module 1: mismatch 1 -> 0 over denominator 1: top = 1; it is on its goal: geo = 0.
  const double r1 = 2.0 * 1.0 + 0.5 * 0.0 - 0.1;
  // Module 2: nothing changed.
  const double r2 = -0.1;
  EXPECT_FLOAT_EQ(r[0], static_cast<float>(r0));
  EXPECT_FLOAT_EQ(r[1], static_cast<float>(r1));
  EXPECT_FLOAT_EQ(r[2], static_cast<float>(r2));
  // Neighbourhoods after the step (<= d): 0 sees {1}; 1 sees {0, 2} (2 is exactly 3 away); 2 sees {1}.
  EXPECT_FLOAT_EQ(mf[0], static_cast<float>(r1));
  EXPECT_FLOAT_EQ(mf[1], static_cast<float>((r0 + r2) / 2.0));
  EXPECT_FLOAT_EQ(mf[2], static_cast<float>(r1));
  EXPECT_NEAR(global, (r0 + r1 + r2) / 3.0, 1e-12);
}

TEST(NeighbourMasks, WithinSensingRadiusInclusive) {
  const std::vector<Vec2> p{{0, 0}, {1, 0}, {4, 0}, {0.5, 2.9}};  // 3 is 2.94 from 0 and 1
  const std::vector<ModuleMask> nb = neighbours(p, 3.0);
  EXPECT_EQ(nb[0], module_bit(1) | module_bit(3));
  EXPECT_EQ(nb[1], module_bit(0) | module_bit(2) | module_bit(3));  // 2 is exactly 3 away
  EXPECT_EQ(nb[2], module_bit(1));
  EXPECT_EQ(nb[3], module_bit(0) | module_bit(1));
}

TEST(WriteRewards, MeanFieldIsZeroWithoutNeighbours) {
  const LinkGraph none(2);
  const std::vector<Vec2> before{{0.0, 0.0}, {10.0, 0.0}};
  const std::vector<Vec2> now{{0.5, 0.0}, {10.0, 0.0}};
  const std::vector<Vec2> goals{{5.0, 0.0}, {20.0, 0.0}};
  RewardSettings s;  // defaults: c_p = 1, c_q = 1, c_t = 0.01
  std::vector<float> r(2), mf(2, 99.0f);
  const double global = write_rewards(none, none, none, none, before, now, goals, neighbours(now, 3.0), {}, s, r, mf);
  EXPECT_FLOAT_EQ(r[0], 0.5f - 0.01f);
  EXPECT_FLOAT_EQ(r[1], -0.01f);
  EXPECT_EQ(mf[0], 0.0f);
  EXPECT_EQ(mf[1], 0.0f);
  EXPECT_NEAR(global, (0.49 - 0.01) / 2.0, 1e-12);
  // With a larger sensing radius they see each other.
  write_rewards(none, none, none, none, before, now, goals, neighbours(now, 10.0), {}, s, r, mf);
  EXPECT_FLOAT_EQ(mf[0], -0.01f);
  EXPECT_FLOAT_EQ(mf[1], 0.49f);
}

TEST(WriteRewards, AltruismFromWrittenRewards) {
  // R^AS of (6) composed from what write_rewards produced.
  const LinkGraph none(2);
  const std::vector<Vec2> before{{0.0, 0.0}, {1.0, 0.0}};
  const std::vector<Vec2> now{{0.0, 0.2}, {1.0, 0.0}};
  const std::vector<Vec2> goals{{0.0, 1.0}, {1.0, -1.0}};
  RewardSettings s;
  s.c_t = 0.0;
  std::vector<float> r(2), mf(2);
  write_rewards(none, none, none, none, before, now, goals, neighbours(now, 3.0), {}, s, r, mf);
  EXPECT_NEAR(r[0], 0.2, 1e-6);
  EXPECT_NEAR(r[1], 0.0, 1e-6);
  EXPECT_NEAR(altruism_reward(r[1], mf[1], 0.5), 0.1, 1e-6);
  EXPECT_NEAR(altruism_reward(r[0], mf[0], -0.5), 0.2, 1e-6);
}

/// The rewards of three modules at rest 1 apart, with no link, under `s` (c_t = 0).
std::vector<float> rewards_at_rest(RewardSettings s, const StepCharges& charges,
                                   std::vector<float>* mean_field = nullptr) {
  const LinkGraph none(3);
  const std::vector<Vec2> at{{0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}};
  s.c_t = 0.0;
  std::vector<float> r(3), mf(3);
  write_rewards(none, none, none, none, at, at, at, neighbours(at, 1.5), charges, s, r, mf);
  if (mean_field != nullptr) *mean_field = mf;
  return r;
}

TEST(WriteRewards, ConflictCostGoesToTheCauseAndBreakCostToTheHolder) {
  RewardSettings s;
  s.c_c = 3.0;
  s.c_b = 0.5;
  std::vector<float> r = rewards_at_rest(s, {.conflict_causes = module_bit(2), .break_holders = module_bit(1) | module_bit(2), .latch_strain = {}});
  EXPECT_EQ(r[0], 0.0f);
  EXPECT_FLOAT_EQ(r[1], -0.5f) << "a latch onto 1 was pulled apart";
  EXPECT_FLOAT_EQ(r[2], -3.5f) << "caused a conflict, and held a latch that gave way";
  s.c_b = 0.0;
  r = rewards_at_rest(s, {.conflict_causes = module_bit(2), .break_holders = module_bit(1) | module_bit(2), .latch_strain = {}});
  EXPECT_EQ(r[1], 0.0f) << "off at 0";
  EXPECT_FLOAT_EQ(r[2], -3.0f);
}

TEST(WriteRewards, AwayCostGoesToEveryModuleNotYetComplete) {
  RewardSettings s;
  s.c_c = 3.0;
  s.c_a = 0.0;
  const StepCharges charges{.conflict_causes = module_bit(2), .away = module_bit(0) | module_bit(2), .latch_strain = {}};
  std::vector<float> mf;
  std::vector<float> r = rewards_at_rest(s, charges, &mf);
  EXPECT_EQ(r[0], 0.0f) << "off at 0";
  s.c_a = 0.05;
  r = rewards_at_rest(s, charges, &mf);
  EXPECT_FLOAT_EQ(r[0], -0.05f);
  EXPECT_EQ(r[1], 0.0f) << "complete: not charged";
  EXPECT_FLOAT_EQ(r[2], -3.05f) << "late, and caused a conflict";
  EXPECT_FLOAT_EQ(mf[1], (-0.05f - 3.05f) / 2) << "the mean field carries it to the neighbours";
}

TEST(StrainCost, RampsFromTheOnsetToTheBreak) {
  RewardSettings s;
  EXPECT_EQ(strain_cost(0.9, s), 0.0) << "off by default";
  s.c_s = 2.0;
  s.strain_onset = 0.5;
  EXPECT_EQ(strain_cost(0.0, s), 0.0);
  EXPECT_EQ(strain_cost(0.5, s), 0.0);
  EXPECT_DOUBLE_EQ(strain_cost(0.75, s), 1.0);  // 2 * (0.75 - 0.5) / 0.5
  EXPECT_DOUBLE_EQ(strain_cost(1.0, s), 2.0);
  EXPECT_DOUBLE_EQ(strain_cost(1.7, s), 2.0) << "a break costs c_s, and c_c as a conflict";
  s.strain_onset = 0.0;
  EXPECT_DOUBLE_EQ(strain_cost(0.25, s), 0.5);
}

TEST(WriteRewards, StrainIsChargedToTheStrainedModuleOnly) {
  RewardSettings s;
  s.c_s = 1.0;
  s.strain_onset = 0.5;
  const std::vector<double> strain{0.0, 0.8, 1.2};
  std::vector<float> mf;
  std::vector<float> r = rewards_at_rest(s, {.latch_strain = strain}, &mf);
  EXPECT_EQ(r[0], 0.0f);
  EXPECT_FLOAT_EQ(r[1], -0.6f);  // (0.8 - 0.5) / 0.5
  EXPECT_FLOAT_EQ(r[2], -1.0f);
  EXPECT_FLOAT_EQ(mf[0], -0.6f) << "the mean field carries it to the neighbours";
  r = rewards_at_rest(s, {});
  EXPECT_EQ(r[2], 0.0f) << "no strain given: latches cannot break";
}

}  // namespace
}  // namespace ffr

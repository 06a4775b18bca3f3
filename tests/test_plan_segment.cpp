// The exact segment-versus-disk test behind the OMPL motion validator, against dense
// sampling of random segments.
#include <gtest/gtest.h>

#include <algorithm>

#include "env/rng.hpp"
#include "plan/path_planner.hpp"
#include "plan/segment_disk.hpp"

namespace ffr {
namespace {

double sampled_distance(const Vec2& a, const Vec2& b, const Vec2& c, int samples) {
  double best = 1e300;
  for (int k = 0; k <= samples; ++k) best = std::min(best, (a + (b - a) * (double(k) / samples) - c).norm());
  return best;
}

TEST(SegmentDisk, DistanceMatchesDenseSampling) {
  Rng rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 a(uniform(rng, -3, 3), uniform(rng, -3, 3));
    const Vec2 b = trial % 50 == 0 ? a : Vec2(uniform(rng, -3, 3), uniform(rng, -3, 3));
    const Vec2 c(uniform(rng, -3, 3), uniform(rng, -3, 3));
    const double exact = segment_point_distance(a, b, c);
    const double sampled = sampled_distance(a, b, c, 20000);
    // Sampling can only overestimate, by at most half a sample step.
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_NEAR(exact, sampled, (b - a).norm() / 20000 + 1e-9);
  }
}

TEST(SegmentDisk, ClearanceVerdictMatchesSamplingAwayFromTheBoundary) {
  Rng rng(12);
  int blocked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 a(uniform(rng, -3, 3), uniform(rng, -3, 3)), b(uniform(rng, -3, 3), uniform(rng, -3, 3));
    const Vec2 c(uniform(rng, -2, 2), uniform(rng, -2, 2));
    const double clearance = 1.0;
    const double sampled = sampled_distance(a, b, c, 20000);
    if (std::abs(sampled - clearance) < 1e-3) continue;
    EXPECT_EQ(segment_clears_disk(a, b, c, clearance), sampled >= clearance);
    blocked += sampled < clearance ? 1 : 0;
  }
  EXPECT_GT(blocked, 200);  // both verdicts are exercised
}

TEST(SegmentDisk, ClearFractionIsTheFirstContact) {
  Rng rng(13);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec2 a(uniform(rng, -3, 3), uniform(rng, -3, 3)), b(uniform(rng, -3, 3), uniform(rng, -3, 3));
    const Vec2 c(uniform(rng, -2, 2), uniform(rng, -2, 2));
    const double s = segment_clear_fraction(a, b, c, 1.0);
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    if ((a - c).norm() < 1.0) {
      EXPECT_EQ(s, 0.0);
      continue;
    }
    // Up to s the segment is clear; just beyond it (when s < 1) it is not.
    EXPECT_GE(sampled_distance(a, a + s * (b - a), c, 2000), 1.0 - 1e-9);
    if (s < 1.0) {
      EXPECT_LT((a + std::min(1.0, s + 1e-6) * (b - a) - c).norm(), 1.0 + 1e-6);
    }
  }
}

TEST(SegmentDisk, PathValidityUsesEveryObstacleClearance) {
  const std::vector<Obstacle> obstacles = {{0, Vec2(0, 0), 1.0}, {1, Vec2(3, 0), 1.5}};
  const std::vector<Vec2> over = {Vec2(-2, 1.6), Vec2(5, 1.6)};
  const std::vector<Vec2> through = {Vec2(-2, 0.5), Vec2(5, 0.5)};
  EXPECT_TRUE(path_is_valid(over, obstacles));
  EXPECT_FALSE(path_is_valid(through, obstacles));
  EXPECT_FALSE(path_is_valid(std::vector<Vec2>{Vec2(-2, 1.2), Vec2(5, 1.2)}, obstacles));  // second disk's 1.5
}

}  // namespace
}  // namespace ffr

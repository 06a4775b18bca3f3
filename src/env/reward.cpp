#include "env/reward.hpp"

#include <algorithm>

namespace ffr {

double topological_reward(const LinkGraph& before, const LinkGraph& after, const LinkGraph& target,
                          const LinkGraph& initial, int i) {
  const ModuleMask goal = target.neighbours(i);
  const int mismatch_before = mask_count(before.neighbours(i) ^ goal);
  const int mismatch_after = mask_count(after.neighbours(i) ^ goal);
  const int mismatch_start = mask_count(initial.neighbours(i) ^ goal);
  return static_cast<double>(mismatch_before - mismatch_after) / std::max(1, mismatch_start);
}

double geometric_reward(const Vec2& before, const Vec2& after, const Vec2& goal) {
  const Vec2 to_goal = goal - before;
  const double distance = to_goal.norm();
  if (distance < 1e-6) return 0.0;
  return (after - before).dot(to_goal) / distance;
}

void neighbour_masks(std::span<const Vec2> positions, double radius, std::span<ModuleMask> out) {
  const int n = static_cast<int>(positions.size());
  const double r2 = radius * radius;
  std::fill(out.begin(), out.begin() + n, ModuleMask{0});
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((positions[j] - positions[i]).squaredNorm() > r2) continue;
      out[i] |= module_bit(j);
      out[j] |= module_bit(i);
    }
  }
}

double strain_cost(double strain, const RewardSettings& settings) {
  const double s0 = settings.strain_onset;
  return settings.c_s * std::clamp((strain - s0) / (1.0 - s0), 0.0, 1.0);
}

double write_rewards(const LinkGraph& links_before, const LinkGraph& links_after,
                     const LinkGraph& target, const LinkGraph& initial,
                     std::span<const Vec2> positions_before, std::span<const Vec2> positions_after,
                     std::span<const Vec2> goals, std::span<const ModuleMask> neighbours,
                     const StepCharges& charges, const RewardSettings& settings, std::span<float> rewards,
                     std::span<float> mean_field_rewards) {
  const int n = static_cast<int>(goals.size());
  const bool strained = settings.c_s > 0 && !charges.latch_strain.empty();
  const auto charged = [](ModuleMask who, int i, double cost) { return (who & module_bit(i)) ? cost : 0.0; };
  double total = 0;
  for (int i = 0; i < n; ++i) {
    const double r = settings.c_p * topological_reward(links_before, links_after, target, initial, i) +
                     settings.c_q * geometric_reward(positions_before[i], positions_after[i], goals[i]) -
                     settings.c_t - charged(charges.conflict_causes, i, settings.c_c) -
                     charged(charges.break_holders, i, settings.c_b) - charged(charges.away, i, settings.c_a) -
                     (strained ? strain_cost(charges.latch_strain[i], settings) : 0.0);
    rewards[i] = static_cast<float>(r);
    total += r;
  }
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    for (ModuleMask m = neighbours[i]; m != 0; m &= m - 1) sum += rewards[std::countr_zero(m)];
    const int count = mask_count(neighbours[i]);
    mean_field_rewards[i] = count == 0 ? 0.0f : static_cast<float>(sum / count);
  }
  return n == 0 ? 0.0 : total / n;
}

}  // namespace ffr

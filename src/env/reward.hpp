#pragma once
#include <span>

#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "env/settings.hpp"

namespace ffr {

/// Topological reward (2) of module i: the decrease of its link mismatch with the target
/// over the last step, normalised by its mismatch at the start (at least 1).
double topological_reward(const LinkGraph& before, const LinkGraph& after, const LinkGraph& target,
                          const LinkGraph& initial, int i);

/// Geometric reward (3): displacement projected on the direction to the goal; 0 when the
/// module was within 1e-6 of its goal.
double geometric_reward(const Vec2& before, const Vec2& after, const Vec2& goal);

/// The neighbourhood N_i of SPEC §4: modules j != i within `radius` of module i.
void neighbour_masks(std::span<const Vec2> positions, double radius, std::span<ModuleMask> out);

/// The latch-strain cost of a module whose latch carried `strain` = F / F_break in the step:
/// c_s * clip((strain - s0) / (1 - s0), 0, 1).
double strain_cost(double strain, const RewardSettings& settings);

/// What a step charges each module beside (2) and (3), as bit masks over the modules.
struct StepCharges {
  ModuleMask conflict_causes = 0;  ///< caused a conflict in the step: c_c each
  ModuleMask break_holders = 0;    ///< parent of a latch pulled apart into a disintegration: c_b each
  ModuleMask away = 0;             ///< not complete (SPEC §6) after the step: c_a each
  /// Each module's F / F_break in the step (0 when free), charged strain_cost; empty when no
  /// latch can break.
  std::span<const double> latch_strain;
};

/// Writes the individual rewards (1) and mean-field rewards (5) of all modules and
/// returns the global reward R^G. `neighbours` are the neighbourhoods after the step.
double write_rewards(const LinkGraph& links_before, const LinkGraph& links_after,
                     const LinkGraph& target, const LinkGraph& initial,
                     std::span<const Vec2> positions_before, std::span<const Vec2> positions_after,
                     std::span<const Vec2> goals, std::span<const ModuleMask> neighbours,
                     const StepCharges& charges, const RewardSettings& settings, std::span<float> rewards,
                     std::span<float> mean_field_rewards);

/// Altruism reward (6): R^AS = R + alpha R^MF.
inline double altruism_reward(double reward, double mean_field_reward, double alpha) {
  return reward + alpha * mean_field_reward;
}

}  // namespace ffr

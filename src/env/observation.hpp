#pragma once
#include <span>

#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "env/settings.hpp"

namespace ffr {

/// Layout of module i's observation (SPEC §3), world frame:
///   own [0, 13): goal - P_i (2), v_i (2), coordination input (1), latched (1),
///     vector to parent (2), vector to target parent (2), target parent within d (1),
///     parent is target parent (1), at target (1);
///   then K neighbour slots of 8, nearest first: relative position (2), relative
///     velocity (2), is my parent, is my child, is my target parent, present.
/// The vector to the target parent is zero unless it is within the sensing radius d.
namespace obs {
inline constexpr int kGoal = 0;
inline constexpr int kVelocity = 2;
inline constexpr int kCoordination = 4;
inline constexpr int kLatched = 5;
inline constexpr int kParent = 6;
inline constexpr int kTargetParent = 8;
inline constexpr int kTargetParentNear = 10;
inline constexpr int kParentIsTarget = 11;
inline constexpr int kAtTarget = 12;
inline constexpr int kOwnSize = 13;
inline constexpr int kNeighbourSize = 8;
}  // namespace obs

inline int observation_size(const ObservationSettings& s) {
  return obs::kOwnSize + obs::kNeighbourSize * s.neighbours;
}

/// What the observation function reads: sensed positions (possibly noisy), velocities,
/// topology and goals. All spans have one entry per module.
struct SensedState {
  std::span<const Vec2> positions;
  std::span<const Vec2> velocities;
  std::span<const int> parents;
  std::span<const Vec2> goals;
  std::span<const int> target_parents;
  std::span<const float> coordination;
};

/// Writes all N observations, row-major N x observation_size, into `out`.
void write_observations(const SensedState& state, const ObservationSettings& settings, double tau,
                        std::span<float> out);

}  // namespace ffr

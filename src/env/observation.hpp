#pragma once
#include <span>

#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "env/settings.hpp"
#include "deploy/observation_layout.hpp"

namespace ffr {

// The layout of an observation is in deploy/observation_layout.hpp (namespace obs).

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

#pragma once
#include <span>
#include <vector>

#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "env/settings.hpp"
#include "deploy/observation_layout.hpp"

namespace ffr {

// The layout of an observation is in deploy/observation_layout.hpp (namespace obs).

/// Where the optional strain entries start.
inline int strain_offset(const ObservationSettings& s) { return obs::kOwnSize + obs::kNeighbourSize * s.neighbours; }

inline int observation_size(const ObservationSettings& s) {
  return strain_offset(s) + (s.latch_strain ? obs::kStrainSize : 0);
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
  /// F / F_break of each module's latch in the last step, read only with
  /// observation.latch_strain; empty reads as 0 everywhere.
  std::span<const double> latch_strain = {};
};

/// The interval of each observation entry where write_observations guarantees one, and
/// ±infinity elsewhere. Bounded: the flags, in [0, 1]; the coordination input, in
/// [−π/2, π/2] (APPO's α lies in [−1, 1], CoPO's ψ in [−π/2, π/2]); the vector to the target
/// parent and the neighbours' relative positions, in [−d, d] (they are written only within the
/// sensing radius d); the strains, in [0, 1]. Unbounded: the goal vector, the velocities and
/// the parent vector.
struct ObservationBounds {
  std::vector<float> low;
  std::vector<float> high;
};
ObservationBounds observation_bounds(const ObservationSettings& s);

/// Writes all N observations, row-major N x observation_size, into `out`.
void write_observations(const SensedState& state, const ObservationSettings& settings, double tau,
                        std::span<float> out);

}  // namespace ffr

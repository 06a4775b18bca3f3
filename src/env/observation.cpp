#include "env/observation.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numbers>

namespace ffr {
namespace {

void put(std::span<float> row, int at, const Vec2& v) {
  row[at] = static_cast<float>(v.x());
  row[at + 1] = static_cast<float>(v.y());
}

float flag(bool b) { return b ? 1.0f : 0.0f; }

// A latch read above its break force has given way in the same step, so a sensor saturates
// at 1 and a free module reads 0.
void write_strains(const SensedState& state, int offset, int size, std::span<float> out) {
  const int n = static_cast<int>(state.positions.size());
  for (int i = 0; i < n; ++i) {
    const int parent = state.parents[i];
    if (parent < 0) continue;
    const float strain = static_cast<float>(std::clamp(state.latch_strain[i], 0.0, 1.0));
    out[static_cast<std::size_t>(i) * size + offset + obs::kStrainOwn] = strain;
    float& held = out[static_cast<std::size_t>(parent) * size + offset + obs::kStrainChildren];
    held = std::max(held, strain);
  }
}

}  // namespace

ObservationBounds observation_bounds(const ObservationSettings& s) {
  const int size = observation_size(s);
  const float inf = std::numeric_limits<float>::infinity();
  ObservationBounds b{std::vector<float>(size, -inf), std::vector<float>(size, inf)};
  const auto bound = [&](int at, int count, float low, float high) {
    std::fill(b.low.begin() + at, b.low.begin() + at + count, low);
    std::fill(b.high.begin() + at, b.high.begin() + at + count, high);
  };
  // The comparisons run in double and d casts to float monotonically, so a written entry
  // never exceeds float(d).
  const float d = static_cast<float>(s.sensing_radius);
  const float half_pi = static_cast<float>(std::numbers::pi / 2);
  bound(obs::kCoordination, 1, -half_pi, half_pi);
  bound(obs::kTargetParent, 2, -d, d);
  for (const int flag_at : {obs::kLatched, obs::kTargetParentNear, obs::kParentIsTarget, obs::kAtTarget}) {
    bound(flag_at, 1, 0.0f, 1.0f);
  }
  for (int slot = 0; slot < s.neighbours; ++slot) {
    const int at = obs::kOwnSize + slot * obs::kNeighbourSize;
    bound(at + obs::kSlotPosition, 2, -d, d);
    for (const int flag_at : {obs::kSlotIsParent, obs::kSlotIsChild, obs::kSlotIsTargetParent, obs::kSlotPresent}) {
      bound(at + flag_at, 1, 0.0f, 1.0f);
    }
  }
  if (s.latch_strain) bound(strain_offset(s), obs::kStrainSize, 0.0f, 1.0f);
  return b;
}

void write_observations(const SensedState& state, const ObservationSettings& settings, double tau,
                        std::span<float> out) {
  const int n = static_cast<int>(state.positions.size());
  const int size = observation_size(settings);
  const int k_max = settings.neighbours;
  const double d2 = settings.sensing_radius * settings.sensing_radius;
  std::array<int, kMaxModules> nearest{};
  std::array<double, kMaxModules> nearest_d2{};
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n) * size, 0.0f);

  for (int i = 0; i < n; ++i) {
    const std::span<float> row = out.subspan(static_cast<std::size_t>(i) * size, size);
    const Vec2& p = state.positions[i];
    const int parent = state.parents[i];
    const int target_parent = state.target_parents[i];
    put(row, obs::kGoal, state.goals[i] - p);
    put(row, obs::kVelocity, state.velocities[i]);
    row[obs::kCoordination] = state.coordination[i];
    row[obs::kLatched] = flag(parent >= 0);
    if (parent >= 0) put(row, obs::kParent, state.positions[parent] - p);
    if (target_parent >= 0) {
      const Vec2 to_target_parent = state.positions[target_parent] - p;
      if (to_target_parent.squaredNorm() <= d2) {
        put(row, obs::kTargetParent, to_target_parent);
        row[obs::kTargetParentNear] = 1.0f;
      }
    }
    // A module whose slot is a root is right to be free, as in local_ok (SPEC §7).
    row[obs::kParentIsTarget] = flag(parent == target_parent);
    row[obs::kAtTarget] = flag((state.goals[i] - p).norm() <= tau);

    // Insertion into a short sorted list: K is small and N <= 64.
    int found = 0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dist2 = (state.positions[j] - p).squaredNorm();
      if (dist2 > d2 || k_max == 0 || (found == k_max && dist2 >= nearest_d2[found - 1])) continue;
      int at = std::min(found, k_max - 1);
      while (at > 0 && nearest_d2[at - 1] > dist2) {
        nearest[at] = nearest[at - 1];
        nearest_d2[at] = nearest_d2[at - 1];
        --at;
      }
      nearest[at] = j;
      nearest_d2[at] = dist2;
      found = std::min(found + 1, k_max);
    }
    for (int slot = 0; slot < found; ++slot) {
      const int j = nearest[slot];
      const int base = obs::kOwnSize + slot * obs::kNeighbourSize;
      put(row, base + obs::kSlotPosition, state.positions[j] - p);
      put(row, base + obs::kSlotVelocity, state.velocities[j] - state.velocities[i]);
      row[base + obs::kSlotIsParent] = flag(parent == j);
      row[base + obs::kSlotIsChild] = flag(state.parents[j] == i);
      row[base + obs::kSlotIsTargetParent] = flag(target_parent == j);
      row[base + obs::kSlotPresent] = 1.0f;
    }
  }
  if (settings.latch_strain && !state.latch_strain.empty()) write_strains(state, strain_offset(settings), size, out);
}

}  // namespace ffr

#pragma once
// The greedy law: the scripted controller's action for one module, computed from that
// module's own observation alone. It is the one copy of the law: the simulator's
// GreedyController, the learner's residual base (learn.base = greedy, SPEC §8), the Python
// policy and the exported on-board policy all call it, so a residual policy runs on-board
// with nothing else. Header-only C++17, standard library only.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "observation_layout.hpp"

namespace ffr::deploy {

/// 1/s: the greedy law's desired speed falls linearly inside v_max / kGreedyGain of the goal,
/// so it stops there.
inline constexpr double kGreedyGain = 2.0;
/// 1/s: feedback on the velocity error.
inline constexpr double kGreedyTracking = 4.0;

/// The constants the law needs: the physical ones (SPEC §1), as the world settings give
/// them, then how a residual base departs from the law (the defaults are the law itself).
struct GreedyParameters {
  float v_max = 1.0f;            ///< speed cap
  float mass = 1.0f;             ///< module mass
  float linear_damping = 2.0f;   ///< ground friction as linear damping, 1/s
  float f_max = 6.07f;           ///< motor force cap
  float touch_distance = 1.05f;  ///< centre distance that counts as touching: 2r + c_tol
  /// The drive of a module that holds children, as a fraction of the law's, in (0, 1]
  /// (learn.base_loaded_gain; 1 is the greedy law itself). Below 1 such a module pulls its
  /// subtree less hard against its own latch, which the first pull from rest breaks.
  float loaded_gain = 1.0f;
  /// m/s, >= 0; 0 is the greedy law itself. Above 0 the desired speed leads the module's own
  /// speed by at most this (learn.base_speed_lead), so every module starts from rest with a
  /// softer pull, which the latches of the start shape then survive more often.
  float speed_lead = 0.0f;
  /// 1/s, > 0; kGreedyGain is the greedy law itself. The desired speed inside
  /// v_max / approach_gain of the goal is approach_gain x the distance
  /// (learn.base_approach_gain): above the law's, a module keeps its speed closer to the
  /// goal and settles there sooner.
  float approach_gain = static_cast<float>(kGreedyGain);
  /// m/s, >= 0; 0 is the greedy law itself. Above 0 the desired velocity closes on each
  /// sensed module it is not linked to at most this fast at the touching distance, plus
  /// kClosingCapSlope x the gap beyond it (learn.base_closing_cap), so a module slows down
  /// before it hits: a collision is a contact closing faster than 0.5 v_max (SPEC §5).
  float closing_cap = 0.0f;
  /// In [0, 1]; 0 is the greedy law itself. A module that holds children takes this fraction
  /// off the difference between its desired velocity and each linked neighbour's, along the
  /// line between them (learn.base_loaded_hold), so it neither pulls its latches apart nor
  /// pushes them in: a latch breaks under either, and a loaded module's break splits the
  /// shape (SPEC §5). The start shape then comes apart more from its leaves inwards.
  float loaded_hold = 0.0f;
  /// In [0, 1]; 1 keeps the whole hold. The share of p.loaded_hold that a loaded module keeps
  /// while it sits on its target parent (learn.base_loaded_hold_seated): such a module stays
  /// where it is and its latch is a target link, and below 1 it moves more freely with its
  /// subtree.
  float loaded_hold_seated = 1.0f;
};

/// The line from a module to a sensed neighbour: its unit vector n, the centre distance, and
/// how fast the neighbour moves along n, its relative velocity and `velocity` (the module's
/// own) summed.
struct LineToNeighbour {
  double nx = 0.0, ny = 0.0, centres = 0.0, neighbour_along = 0.0;
};

/// The line to the neighbour in `slot`; false for an empty slot or one at the own centre.
inline bool line_to(const float* slot, const double* velocity, LineToNeighbour& line) {
  if (slot[obs::kSlotPresent] < 0.5f) return false;
  const double rx = slot[obs::kSlotPosition], ry = slot[obs::kSlotPosition + 1];
  line.centres = std::sqrt(rx * rx + ry * ry);
  if (line.centres < 1e-9) return false;
  line.nx = rx / line.centres;
  line.ny = ry / line.centres;
  line.neighbour_along =
      (velocity[0] + slot[obs::kSlotVelocity]) * line.nx + (velocity[1] + slot[obs::kSlotVelocity + 1]) * line.ny;
  return true;
}

/// 1/s: how fast the closing-speed cap rises with the gap to the other module.
inline constexpr double kClosingCapSlope = 3.0;

/// Takes from `desired` (m/s, the module's own frame) the part that would close on a
/// sensed, unlinked neighbour faster than p.closing_cap + kClosingCapSlope x the gap beyond the
/// touching distance, the neighbour's own velocity (as sensed) counted, one neighbour after
/// another, nearest first.
inline void cap_closing_speeds(const float* observation, std::size_t neighbours, const GreedyParameters& p,
                               const double* velocity, double* desired) {
  for (std::size_t s = 0; s < neighbours; ++s) {
    const float* slot = observation + obs::kOwnSize + s * obs::kNeighbourSize;
    LineToNeighbour line;
    if (slot[obs::kSlotIsParent] > 0.5f || slot[obs::kSlotIsChild] > 0.5f || !line_to(slot, velocity, line)) continue;
    const double allowed = static_cast<double>(p.closing_cap) +
                           kClosingCapSlope * std::max(0.0, line.centres - static_cast<double>(p.touch_distance));
    const double excess = desired[0] * line.nx + desired[1] * line.ny - line.neighbour_along - allowed;
    if (excess > 0.0) {
      desired[0] -= excess * line.nx;
      desired[1] -= excess * line.ny;
    }
  }
}

/// Takes from `desired` (m/s, the module's own frame) `hold` of its difference from each
/// linked neighbour's sensed velocity along the line between them, one link after another,
/// nearest first: a module that holds children moves with its parent and its children along
/// their latches, so it neither pulls a latch apart nor pushes it in.
inline void hold_links(const float* observation, std::size_t neighbours, double hold, const double* velocity,
                       double* desired) {
  for (std::size_t s = 0; s < neighbours; ++s) {
    const float* slot = observation + obs::kOwnSize + s * obs::kNeighbourSize;
    LineToNeighbour line;
    if ((slot[obs::kSlotIsParent] < 0.5f && slot[obs::kSlotIsChild] < 0.5f) || !line_to(slot, velocity, line)) continue;
    const double held = hold * (desired[0] * line.nx + desired[1] * line.ny - line.neighbour_along);
    desired[0] -= held * line.nx;
    desired[1] -= held * line.ny;
  }
}

/// Writes the greedy action (sigma_1, sigma_2, delta_link) for one observation with
/// `neighbours` slots: drive towards the goal with a speed profile that stops on it (feed-
/// forward against the ground damping plus velocity feedback); latch, or switch, onto the
/// target parent when touching it, unless the target parent is its own child; a leaf
/// latched to another module lets go (a leaf's release is no disintegration). Children are
/// seen through the neighbour slots' flags; a module that holds any drives with
/// p.loaded_gain of the force. With p.speed_lead > 0 the desired speed is at most the
/// module's own speed plus p.speed_lead; near the goal it is p.approach_gain x the distance.
/// With p.loaded_hold > 0 a module that holds children moves more with its links along
/// them (hold_links), by p.loaded_hold_seated of it on its target parent; with
/// p.closing_cap > 0 the desired velocity is capped towards unlinked neighbours
/// (cap_closing_speeds).
inline void greedy_action(const float* observation, std::size_t neighbours, const GreedyParameters& p, float* action) {
  bool has_children = false;
  bool target_parent_is_child = false;
  for (std::size_t s = 0; s < neighbours; ++s) {
    const float* slot = observation + obs::kOwnSize + s * obs::kNeighbourSize;
    const bool is_child = slot[obs::kSlotIsChild] > 0.5f;
    has_children = has_children || is_child;
    target_parent_is_child = target_parent_is_child || (is_child && slot[obs::kSlotIsTargetParent] > 0.5f);
  }
  const double gain = has_children ? static_cast<double>(p.loaded_gain) : 1.0;
  const double gx = observation[obs::kGoal], gy = observation[obs::kGoal + 1];
  const double distance = std::sqrt(gx * gx + gy * gy);
  const double velocity[2] = {observation[obs::kVelocity], observation[obs::kVelocity + 1]};
  double desired_speed = std::min(static_cast<double>(p.v_max), static_cast<double>(p.approach_gain) * distance);
  if (p.speed_lead > 0.0f) {
    desired_speed = std::min(desired_speed, std::hypot(velocity[0], velocity[1]) + static_cast<double>(p.speed_lead));
  }
  const double speed = distance > 1e-9 ? desired_speed / distance : 0.0;
  double desired[2] = {gx * speed, gy * speed};
  const bool parent_is_target = observation[obs::kParentIsTarget] > 0.5f;
  const double hold = static_cast<double>(p.loaded_hold) * (parent_is_target ? p.loaded_hold_seated : 1.0f);
  if (hold > 0.0 && has_children) hold_links(observation, neighbours, hold, velocity, desired);
  if (p.closing_cap > 0.0f) cap_closing_speeds(observation, neighbours, p, velocity, desired);
  for (int c = 0; c < 2; ++c) {
    const double force = p.mass * (p.linear_damping * desired[c] + kGreedyTracking * (desired[c] - velocity[c]));
    action[c] = static_cast<float>(gain * std::clamp(force / p.f_max, -1.0, 1.0));
  }

  const bool latched = observation[obs::kLatched] > 0.5f;
  const double tx = observation[obs::kTargetParent], ty = observation[obs::kTargetParent + 1];
  const bool touches_target_parent = observation[obs::kTargetParentNear] > 0.5f &&
                                     std::sqrt(tx * tx + ty * ty) <= static_cast<double>(p.touch_distance);
  // A latch request onto one's own child cannot be granted (children are no candidates),
  // so the environment would latch another touching module, maybe a descendant, closing
  // a cycle at every step. Such a module waits for that child to move on, which may never
  // come: a child holding children lets go only to switch onto its own target parent, and
  // the target's root has none (docs/formulas.md).
  float link = 0.0f;
  if (touches_target_parent && !parent_is_target && !target_parent_is_child) {
    link = 1.0f;
  } else if (latched && !parent_is_target && !has_children) {
    link = -1.0f;
  }
  action[2] = link;
}

/// The action a residual policy sends: clip(greedy(observation) + correction, -1, 1),
/// component by component, for the three action components.
inline void residual_action(const float* observation, std::size_t neighbours, const GreedyParameters& p,
                            const float* correction, float* action) {
  float base[3];
  greedy_action(observation, neighbours, p, base);
  for (int c = 0; c < 3; ++c) action[c] = std::clamp(base[c] + correction[c], -1.0f, 1.0f);
}

}  // namespace ffr::deploy

#pragma once
// Where each value sits in a module's observation (SPEC §3). Shared by the simulator that
// writes observations and by everything that reads one: the greedy law, the exported
// policy and the learner. Header-only C++17, standard library only.
//
//   own [0, 13): goal - P_i (2), v_i (2), coordination input (1), latched (1),
//     vector to parent (2), vector to target parent (2), target parent within d (1),
//     parent is target parent (1), at target (1);
//   then K neighbour slots of 8, nearest first: relative position (2), relative
//     velocity (2), is my parent, is my child, is my target parent, present;
//   then, with observation.latch_strain only, 2 entries: the strain of my latch and the
//     largest strain among the latches that hold onto me.
// The vector to the target parent is zero unless it is within the sensing radius d.

namespace ffr::obs {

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

/// Offsets inside one neighbour slot.
inline constexpr int kSlotPosition = 0;
inline constexpr int kSlotVelocity = 2;
inline constexpr int kSlotIsParent = 4;
inline constexpr int kSlotIsChild = 5;
inline constexpr int kSlotIsTargetParent = 6;
inline constexpr int kSlotPresent = 7;
inline constexpr int kNeighbourSize = 8;

/// The optional strain entries, at own + K x slot.
inline constexpr int kStrainOwn = 0;
inline constexpr int kStrainChildren = 1;
inline constexpr int kStrainSize = 2;

}  // namespace ffr::obs

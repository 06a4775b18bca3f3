#pragma once
#include <span>
#include <vector>

#include "plan/ordering.hpp"

namespace ffr {

/// One move with its time law: cruise along the path, then the last `arrival_length` at
/// the arrival speed, the whole profile stretched by duration / nominal_duration.
struct Leg {
  Move move;
  std::vector<double> arc;     ///< cumulative path length at each vertex
  double cruise_speed = 0;     ///< absolute speeds of the unstretched profile
  double arrival_speed = 0;
  double arrival_length = 0;
  double nominal_duration = 0; ///< duration of the unstretched profile
  double start = 0;            ///< seconds from the start of the episode
  double duration = 0;         ///< >= nominal_duration

  double end() const { return start + duration; }
  double length() const { return arc.back(); }
};

/// Builds a leg of `move` with the speed law, starting at 0 with its nominal duration, which
/// is at least `minimum_duration` (one control step, so that a leg without length still has
/// a step in which its module acts on its connector).
Leg make_leg(Move move, double cruise_speed, double arrival_speed, double arrival_length, double minimum_duration);

/// Position and velocity on the leg at time t (clamped to its ends outside [start, end]).
Vec2 leg_position(const Leg& leg, double t);
Vec2 leg_velocity(const Leg& leg, double t);

/// Timed legs of all modules. Legs keep the sequential plan's order; a module's legs do
/// not overlap in time. An optional prelude first translates the whole start structure by
/// `shift` over `shift_duration` seconds (all modules together, links held); no leg starts
/// before it ends. Before its first leg a module stands at its start (shifted); between
/// legs and after its last leg it stands where the previous leg ended.
struct Schedule {
  std::vector<Leg> legs;
  std::vector<std::vector<int>> legs_of_module;  ///< indices into legs, by start time
  std::vector<Vec2> starts;                      ///< the task's start positions
  Vec2 shift = Vec2::Zero();
  double shift_duration = 0;

  double makespan() const;
  double path_length() const;
  /// Index of the leg module m is in at time t (its start <= t < its end), or -1.
  int active_leg(int m, double t) const;
  /// The active leg when it has a length (the module drives), else -1.
  int moving_leg(int m, double t) const;
  Vec2 position(int m, double t) const;
  /// The planned velocity: along the leg being driven, or of the prelude.
  Vec2 velocity(int m, double t) const;
  /// Where module m stands when the legs begin: its start after the prelude.
  Vec2 origin(int m) const { return starts[m] + shift; }
  /// Re-sorts legs_of_module after start times changed.
  void index_modules(int modules);
};
}  // namespace ffr

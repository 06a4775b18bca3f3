#pragma once
#include <cstdint>
#include <string_view>

#include "env/graph.hpp"

namespace ffr {

/// The three conflicts of SPEC §5.
enum class ConflictKind : std::uint8_t { collision, disintegration, closure };
std::string_view to_string(ConflictKind kind);
/// Throws Error on an unknown name.
ConflictKind conflict_kind_from_string(std::string_view name);

/// One logged conflict: at control step `step`, module `cause` caused it with `other`
/// (the module hit, the parent let go of, or the module latched to).
struct ConflictEvent {
  int step = 0;
  ConflictKind kind = ConflictKind::collision;
  int cause = 0;
  int other = 0;
  bool operator==(const ConflictEvent&) const = default;
};

/// The rule for disintegration (SPEC §5): a change of i's connector that took `before` to
/// `after` disintegrates when the modules other than i that were connected to i before
/// are no longer all connected to each other. A leaf letting go is not one.
bool is_disintegration(const LinkGraph& before, const LinkGraph& after, int i);

/// The rule for closure (SPEC §5): a new edge {i, j} added to `graph` (which does not yet
/// contain it) closes a cycle through an edge that is not a target edge.
bool is_closure(const LinkGraph& graph, const LinkGraph& target, int i, int j);

/// Which of two touching modules causes a collision: the one with the larger velocity
/// component towards the other. `closing_speed` is (v_a - v_b) along the a->b normal.
struct CollisionJudgement {
  double closing_speed;
  int cause;
  int other;
};
CollisionJudgement judge_collision(int a, int b, double ax, double ay, double bx, double by,
                                   double vax, double vay, double vbx, double vby);

}  // namespace ffr

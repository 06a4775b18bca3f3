#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "env/graph.hpp"
#include "env/task.hpp"
#include "plan/path_planner.hpp"
#include "plan/plan_settings.hpp"

namespace ffr {

enum class MoveKind : std::uint8_t {
  to_slot,  ///< ends at the module's target slot, latched to its target parent when it is there
  to_park,  ///< ends at a parking spot outside the shapes, free, until its slot can be filled
  release,  ///< stands and lets go of its parent: opens the loop of a start structure
};

/// One straight-line-piecewise move of one module in the sequential plan, with the modules
/// that stood still while it was planned (the snapshot the path avoids).
struct Move {
  int module = 0;
  MoveKind kind = MoveKind::to_slot;
  bool departs = false;  ///< the module lets go of its start parent as the move begins
  std::vector<Vec2> path;
  std::vector<Obstacle> obstacles;
};

/// The sequential plan: moves in the order they were committed. Executed one at a time it
/// never disintegrates the structure or closes a non-target loop.
struct Ordering {
  Vec2 shift = Vec2::Zero();  ///< prelude translation of the whole start structure (prelude_shift)
  std::vector<Move> moves;
  bool complete = false;  ///< every module ends at its slot
  std::string failure;    ///< why not, when incomplete
  int path_queries = 0;   ///< OMPL queries made, failed ones included
};

/// Modules whose slot fills without a target parent already in place: target roots and,
/// on the target's loop, its lowest-index module (it latches last, closing the loop).
ModuleMask anchor_modules(const Task& task);

/// The distributed termination (SPEC §7) stops a root that is within tau of its slot as
/// soon as its whole subtree is, and a stopped module never moves again. The start root
/// is the last module of the start structure to leave, so when it is also a target root
/// within tau (+ a margin for the jitter) of its slot it would be stopped before its own
/// moves. The plan then begins by translating the whole start structure rigidly away from
/// that slot, to tau + margin; the shift is zero otherwise.
Vec2 prelude_shift(const Task& task, double tau);

/// Plans a move for one request; nullopt when there is none.
using PathQuery = std::function<std::optional<std::vector<Vec2>>(const PathRequest&)>;

/// Builds the sequential plan greedily, one commit at a time:
///  * a module leaves only when nothing hangs on it (no children: then it is a leaf of the
///    link graph, never a cut vertex), checked with is_disintegration;
///  * a slot fills only after its target parent's slot (anchors excepted), when no
///    other module is in the way, and only if no unfilled slot and no module still to
///    move gets enclosed by the modules in place (the flood-fill test of the Phi loop);
///    the latch is checked with is_closure;
///  * when no slot can be filled, the leaving module nearest to the slots that can be
///    filled next goes to a parking spot;
///  * when nobody can leave because the start structure is a loop, its lowest-index module
///    lets go of its parent where it stands (the rest stays connected along the loop).
/// Starts from the start positions moved by prelude_shift(task, tau). Stops with
/// complete = false when neither is possible; never retries forever.
Ordering order_moves(const Task& task, const PlanSettings& settings, double tau, const PathQuery& query);

/// The box every query of a task plans in: start, target and parking spots with room to pass.
void workspace_bounds(const Task& task, const OrderingSettings& settings, Vec2& lower, Vec2& upper);

}  // namespace ffr

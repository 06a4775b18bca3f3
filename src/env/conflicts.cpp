#include "env/conflicts.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace ffr {

std::string_view to_string(ConflictKind kind) {
  switch (kind) {
    case ConflictKind::collision: return "collision";
    case ConflictKind::disintegration: return "disintegration";
    case ConflictKind::closure: return "closure";
  }
  return "unknown";
}

ConflictKind conflict_kind_from_string(std::string_view name) {
  for (ConflictKind kind : {ConflictKind::collision, ConflictKind::disintegration, ConflictKind::closure}) {
    if (to_string(kind) == name) return kind;
  }
  throw Error("unknown conflict kind '" + std::string(name) + "'");
}

bool is_disintegration(const LinkGraph& before, const LinkGraph& after, int i) {
  const ModuleMask rest = before.component(i) & ~module_bit(i);
  // Connectivity after the change may run through i itself: a switch that keeps i's
  // children joined to the structure through i's new parent is no disintegration.
  return !after.connects(rest);
}

bool is_closure(const LinkGraph& graph, const LinkGraph& target, int i, int j) {
  return graph.would_close_cycle(i, j) && !target.linked(i, j);
}

CollisionJudgement judge_collision(int a, int b, double ax, double ay, double bx, double by,
                                   double vax, double vay, double vbx, double vby) {
  double nx = bx - ax, ny = by - ay;
  const double length = std::hypot(nx, ny);
  if (length > 0) { nx /= length; ny /= length; }
  const double towards_b = vax * nx + vay * ny;     // a's speed towards b
  const double towards_a = -(vbx * nx + vby * ny);  // b's speed towards a
  const bool a_causes = towards_b >= towards_a;
  return {towards_b + towards_a, a_causes ? a : b, a_causes ? b : a};
}

}  // namespace ffr

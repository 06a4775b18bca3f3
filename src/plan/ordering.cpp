#include "plan/ordering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "env/conflicts.hpp"
#include "env/termination.hpp"
#include "plan/free_space.hpp"
#include "plan/segment_disk.hpp"

namespace ffr {
namespace {

/// Centres closer than 2r - kTouchSlack overlap; the planner lets a path graze the modules
/// its own ends touch down to this distance.
constexpr double kTouchSlack = 0.01;
/// Clearance of the reachability grid below 2r: a lane exactly one module wide stays open,
/// a gap between two touching modules stays shut.
constexpr double kGridSlack = 0.05;

enum class Phase : std::uint8_t { unmoved, parked, placed };

double extent_around(const Task& task, const Vec2& centre) {
  double extent = 0;
  for (int i = 0; i < task.size(); ++i) {
    extent = std::max({extent, (task.start.positions[i] - centre).norm(), (task.goal[i] - centre).norm()});
  }
  return extent;
}

/// Hexagonal lattice spots around the shapes, far enough from every start and target
/// position that a parked module blocks no slot and leaves a lane to everything.
std::vector<Vec2> parking_spots(const Task& task, const OrderingSettings& settings) {
  const Vec2 centre = task.start.centroid();
  const double s = settings.park_spacing;
  const double reach = extent_around(task, centre) + settings.park_clearance + 2 * s;
  const int rows = static_cast<int>(std::ceil(reach / (s * std::sqrt(3.0) / 2)));
  const int cols = static_cast<int>(std::ceil(reach / s)) + 1;
  std::vector<Vec2> spots;
  for (int row = -rows; row <= rows; ++row) {
    for (int col = -cols; col <= cols; ++col) {
      const Vec2 p = centre + Vec2((col + 0.5 * (row & 1)) * s, row * s * std::sqrt(3.0) / 2);
      if ((p - centre).norm() > reach) continue;
      bool clear = true;
      for (int i = 0; i < task.size() && clear; ++i) {
        clear = (p - task.start.positions[i]).norm() >= settings.park_clearance &&
                (p - task.goal[i]).norm() >= settings.park_clearance;
      }
      if (clear) spots.push_back(p);
    }
  }
  return spots;
}

/// Steps from each slot to an anchor along target parents (the fill order's depth).
std::vector<int> target_depths(const Task& task, ModuleMask anchors) {
  std::vector<int> depth(task.size(), 0);
  for (int i = 0; i < task.size(); ++i) {
    for (int j = i; !(anchors & module_bit(j)) && task.target_parent[j] >= 0 && depth[i] <= task.size();
         j = task.target_parent[j]) {
      ++depth[i];
    }
  }
  return depth;
}

class Sequencer {
 public:
  Sequencer(const Task& task, const PlanSettings& settings, const Vec2& shift, const PathQuery& query)
      : task_(task),
        settings_(settings),
        query_(query),
        n_(task.size()),
        radius_(task.start.radius),
        anchors_(anchor_modules(task)),
        depth_(target_depths(task, anchors_)),
        spots_(parking_spots(task, settings.ordering)),
        spot_taken_(spots_.size(), -1),
        position_(task.start.positions),
        parents_(task.start.parents),
        phase_(n_, Phase::unmoved),
        graph_(LinkGraph::from_parents(task.start.parents)) {
    workspace_bounds(task, settings.ordering, lower_, upper_);
    for (Vec2& p : position_) p += shift;
    result_.shift = shift;
  }

  Ordering run() {
    while (std::any_of(phase_.begin(), phase_.end(), [](Phase p) { return p != Phase::placed; })) {
      if (fill_a_slot() || park_a_module() || open_a_loop()) continue;
      result_.failure = "no module can fill a slot or leave for a parking spot after " +
                        std::to_string(result_.moves.size()) + " moves";
      return std::move(result_);
    }
    result_.complete = true;
    return std::move(result_);
  }

 private:
  bool leavable(int i) const {
    return phase_[i] == Phase::unmoved && (graph_.neighbours(i) & ~parent_bit(i)) == 0;
  }
  ModuleMask parent_bit(int i) const { return parents_[i] >= 0 ? module_bit(parents_[i]) : 0; }
  bool movable(int i) const { return phase_[i] == Phase::parked || leavable(i); }

  /// The slot's target parent is in place and no module still to move stands in the way.
  bool slot_open(int i) const {
    const int tp = task_.target_parent[i];
    if (!(anchors_ & module_bit(i)) && (tp < 0 || phase_[tp] != Phase::placed)) return false;
    for (int j = 0; j < n_; ++j) {
      if (j == i) continue;
      const double d = (position_[j] - task_.goal[i]).norm();
      const double needed = phase_[j] == Phase::placed ? 2 * radius_ - kTouchSlack
                                                       : 2 * radius_ + settings_.schedule.static_margin;
      if (d < needed) return false;
    }
    return true;
  }

  /// True when placing i at its slot leaves every unfilled slot and every module still
  /// to move connected to the outside through the space around the modules in place.
  bool keeps_everything_reachable(int i) {
    std::vector<Vec2> placed = {task_.goal[i]};
    for (int j = 0; j < n_; ++j) {
      if (phase_[j] == Phase::placed) placed.push_back(position_[j]);
    }
    grid().set_obstacles(placed, 2 * radius_ - kGridSlack);
    grid().flood_from_border();
    for (int j = 0; j < n_; ++j) {
      if (j == i || phase_[j] == Phase::placed) continue;
      if (!grid().reached(task_.goal[j]) || !grid().reached(position_[j])) return false;
    }
    return true;
  }

  /// Floods the space around every module but i from i's position.
  void flood_around(int i) {
    std::vector<Vec2> standing;
    for (int j = 0; j < n_; ++j) {
      if (j != i) standing.push_back(position_[j]);
    }
    grid().set_obstacles(standing, 2 * radius_ - kGridSlack);
    grid().flood_from(position_[i]);
  }

  /// The modules standing while i moves from `from` to `to`. Those touching either end are
  /// kept at 2r - slack (the path starts or ends against them); the rest with the margin.
  std::vector<Obstacle> obstacles_for(int i, const Vec2& from, const Vec2& to) const {
    std::vector<Obstacle> obstacles;
    const double low = 2 * radius_ - kTouchSlack, high = 2 * radius_ + settings_.schedule.static_margin;
    for (int j = 0; j < n_; ++j) {
      if (j == i) continue;
      const double nearest = std::min((position_[j] - from).norm(), (position_[j] - to).norm());
      obstacles.push_back({j, position_[j], std::clamp(nearest - kTouchSlack, low, high)});
    }
    return obstacles;
  }

  std::optional<Move> plan_move(int i, const Vec2& to, MoveKind kind) {
    Move move{i, kind, parents_[i] >= 0, {}, obstacles_for(i, position_[i], to)};
    if ((to - position_[i]).norm() < 1e-9) {
      move.path = {position_[i], to};
      return move;
    }
    // A slot among placed modules is entered along its most open straight approach, so
    // the planner aims at a point in the open instead of the mouth of a funnel.
    const std::optional<Vec2> staging = kind == MoveKind::to_slot ? approach_point(to, move.obstacles) : std::nullopt;
    const Vec2 aim = staging.value_or(to);
    const PathRequest request{position_[i], aim, move.obstacles, lower_, upper_,
                              static_cast<std::uint64_t>(result_.path_queries)};
    ++result_.path_queries;
    auto path = (aim - position_[i]).norm() < 1e-9 ? std::vector<Vec2>{aim} : query_(request);
    if (!path) return std::nullopt;
    if (staging) path->push_back(to);
    if (path->size() < 2) path->insert(path->begin(), position_[i]);
    move.path = std::move(*path);
    return move;
  }

  /// The end of the straight approach to `slot` whose far part stays farthest from every
  /// obstacle, among those whose whole segment keeps every clearance; nullopt when none does.
  std::optional<Vec2> approach_point(const Vec2& slot, const std::vector<Obstacle>& obstacles) const {
    constexpr int kDirections = 72;
    constexpr double kLength = 1.2;
    std::optional<Vec2> best;
    double best_score = -1;
    for (int d = 0; d < kDirections; ++d) {
      const double angle = 2 * std::numbers::pi * d / kDirections;
      const Vec2 direction(std::cos(angle), std::sin(angle));
      const Vec2 end = slot + kLength * direction;
      if ((end.array() < lower_.array()).any() || (end.array() > upper_.array()).any()) continue;
      double score = std::numeric_limits<double>::infinity();
      bool valid = true;
      for (const Obstacle& o : obstacles) {
        valid = valid && segment_clears_disk(slot, end, o.centre, o.clearance);
        score = std::min(score, segment_point_distance(slot + 0.3 * direction, end, o.centre) - o.clearance);
      }
      if (valid && score > best_score) best = end, best_score = score;
    }
    return best;
  }

  void release(int i) {
    if (parents_[i] < 0) return;
    const LinkGraph before = graph_;
    graph_.unlink(i, parents_[i]);
    parents_[i] = kNoParent;
    // The leaving rule makes i a leaf, and a loop stays connected when opened; a
    // violation here is a bug in this file.
    if (is_disintegration(before, graph_, i)) throw std::logic_error("ordering: a departure disintegrates");
  }

  void latch(int i, int j) {
    if (is_closure(graph_, task_.target_links, i, j)) throw std::logic_error("ordering: a latch closes a loop");
    graph_.link(i, j);
    parents_[i] = j;
  }

  void commit(Move move, const Vec2& to) {
    const int i = move.module;
    release(i);
    for (std::size_t s = 0; s < spots_.size(); ++s) {
      if (spot_taken_[s] == i) spot_taken_[s] = -1;
    }
    position_[i] = to;
    if (move.kind == MoveKind::to_slot) {
      phase_[i] = Phase::placed;
      const int tp = task_.target_parent[i];
      if (tp >= 0 && phase_[tp] == Phase::placed) latch(i, tp);
      // An anchor on the loop latches once its target parent is in place.
      for (int a = 0; a < n_; ++a) {
        if (phase_[a] == Phase::placed && a != i && task_.target_parent[a] == i && parents_[a] != i) latch(a, i);
      }
    } else {
      phase_[i] = Phase::parked;
    }
    result_.moves.push_back(std::move(move));
  }

  bool fill_a_slot() {
    std::vector<int> candidates;
    for (int i = 0; i < n_; ++i) {
      if (movable(i) && slot_open(i)) candidates.push_back(i);
    }
    std::sort(candidates.begin(), candidates.end(), [&](int a, int b) {
      const double da = (task_.goal[a] - position_[a]).norm(), db = (task_.goal[b] - position_[b]).norm();
      return std::tie(depth_[a], da, a) < std::tie(depth_[b], db, b);
    });
    for (const int i : candidates) {
      if (!keeps_everything_reachable(i)) continue;
      flood_around(i);
      if (!grid().reached(task_.goal[i])) continue;
      if (auto move = plan_move(i, task_.goal[i], MoveKind::to_slot)) {
        commit(std::move(*move), task_.goal[i]);
        return true;
      }
    }
    return false;
  }

  bool park_a_module() {
    std::vector<Vec2> frontier;
    for (int u = 0; u < n_; ++u) {
      const int tp = task_.target_parent[u];
      if (phase_[u] != Phase::placed && ((anchors_ & module_bit(u)) || (tp >= 0 && phase_[tp] == Phase::placed))) {
        frontier.push_back(task_.goal[u]);
      }
    }
    std::vector<std::pair<double, int>> candidates;
    for (int i = 0; i < n_; ++i) {
      if (!leavable(i)) continue;
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec2& f : frontier) nearest = std::min(nearest, (f - position_[i]).norm());
      candidates.emplace_back(nearest, i);
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [distance, i] : candidates) {
      flood_around(i);
      int best = -1;
      double best_cost = 0;
      for (std::size_t s = 0; s < spots_.size(); ++s) {
        if (spot_taken_[s] >= 0 || !grid().reached(spots_[s])) continue;
        const double cost = (spots_[s] - position_[i]).norm() + (spots_[s] - task_.goal[i]).norm();
        if (best < 0 || cost < best_cost) best = static_cast<int>(s), best_cost = cost;
      }
      if (best < 0) continue;
      if (auto move = plan_move(i, spots_[best], MoveKind::to_park)) {
        commit(std::move(*move), spots_[best]);
        spot_taken_[best] = i;
        return true;
      }
    }
    return false;
  }

  bool open_a_loop() {
    ModuleMask unmoved = 0;
    for (int i = 0; i < n_; ++i) unmoved |= phase_[i] == Phase::unmoved ? module_bit(i) : 0;
    const ModuleMask on_loops = cycle_virtual_roots(parents_) & unmoved;
    if (on_loops == 0) return false;
    const int i = std::countr_zero(on_loops);
    Move move{i, MoveKind::release, true, {position_[i], position_[i]}, {}};
    release(i);
    result_.moves.push_back(std::move(move));
    return true;
  }

  FreeSpaceGrid& grid() {
    if (!grid_) grid_.emplace(lower_, upper_, settings_.ordering.grid_cell);
    return *grid_;
  }

  const Task& task_;
  const PlanSettings& settings_;
  const PathQuery& query_;
  int n_;
  double radius_;
  ModuleMask anchors_;
  std::vector<int> depth_;
  std::vector<Vec2> spots_;
  std::vector<int> spot_taken_;
  std::vector<Vec2> position_;
  std::vector<int> parents_;
  std::vector<Phase> phase_;
  LinkGraph graph_;
  Vec2 lower_, upper_;
  std::optional<FreeSpaceGrid> grid_;
  Ordering result_;
};

}  // namespace

ModuleMask anchor_modules(const Task& task) {
  ModuleMask anchors = cycle_virtual_roots(task.target_parent);
  for (int i = 0; i < task.size(); ++i) {
    if (task.target_parent[i] == kNoParent) anchors |= module_bit(i);
  }
  return anchors;
}

void workspace_bounds(const Task& task, const OrderingSettings& settings, Vec2& lower, Vec2& upper) {
  const Vec2 centre = task.start.centroid();
  const double reach = extent_around(task, centre) + settings.park_clearance + 2 * settings.park_spacing + 2.0;
  lower = centre - Vec2(reach, reach);
  upper = centre + Vec2(reach, reach);
}

Vec2 prelude_shift(const Task& task, double tau) {
  constexpr double kMargin = 0.15;
  for (int r = 0; r < task.size(); ++r) {
    if (task.start.parents[r] != kNoParent || task.target_parent[r] != kNoParent) continue;
    const Vec2 away = task.start.positions[r] - task.goal[r];
    const double distance = away.norm();
    if (distance > tau + kMargin) continue;
    const Vec2 direction = distance > 1e-9 ? Vec2(away / distance) : Vec2(1, 0);
    return direction * (tau + kMargin - distance);
  }
  return Vec2::Zero();
}

Ordering order_moves(const Task& task, const PlanSettings& settings, double tau, const PathQuery& query) {
  return Sequencer(task, settings, prelude_shift(task, tau), query).run();
}

}  // namespace ffr

#include "plan/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ffr {
namespace {

/// Both standing: centres may touch but not overlap (SPEC §2 validity, with its 0.01).
constexpr double kOverlapSlack = 0.02;

double event_time(const Leg& leg, bool end) { return end ? leg.end() : leg.start; }

struct Box {
  Vec2 lower = Vec2::Constant(1e300), upper = Vec2::Constant(-1e300);
  void add(const Vec2& p) { lower = lower.cwiseMin(p), upper = upper.cwiseMax(p); }
  double gap(const Box& o) const {
    const Vec2 d = (o.lower - upper).cwiseMax(lower - o.upper).cwiseMax(Vec2::Zero());
    return d.norm();
  }
};

/// Every place module m occupies over the whole plan.
Box module_box(const Schedule& schedule, int m) {
  Box box;
  box.add(schedule.starts[m]);
  box.add(schedule.origin(m));
  for (const int k : schedule.legs_of_module[m]) {
    for (const Vec2& p : schedule.legs[k].move.path) box.add(p);
  }
  return box;
}

}  // namespace

std::vector<Precedence> precedences(const Schedule& schedule, const Task& task, const ScheduleSettings& settings) {
  std::vector<Precedence> result;
  const int legs = static_cast<int>(schedule.legs.size());
  const ModuleMask anchors = anchor_modules(task);
  std::vector<int> released(task.size(), -1), first_motion(task.size(), -1), arrival(task.size(), -1),
      previous(task.size(), -1);
  for (int k = 0; k < legs; ++k) {
    const Move& move = schedule.legs[k].move;
    if (previous[move.module] >= 0) result.push_back({previous[move.module], true, k, false, settings.start_step});
    previous[move.module] = k;
    if (move.departs) released[move.module] = k;
    if (move.kind != MoveKind::release && first_motion[move.module] < 0) first_motion[move.module] = k;
    if (move.kind == MoveKind::to_slot) arrival[move.module] = k;
  }
  for (int c = 0; c < task.size(); ++c) {
    const int p = task.start.parents[c];
    if (p >= 0 && released[c] >= 0 && first_motion[p] >= 0) {
      result.push_back({released[c], false, first_motion[p], false, settings.release_delay});
    }
    const int tp = task.target_parent[c];
    if (tp >= 0 && !(anchors & module_bit(c)) && arrival[c] >= 0 && arrival[tp] >= 0) {
      result.push_back({arrival[tp], true, arrival[c], true, settings.latch_delay});
    }
  }
  return result;
}

double required_separation(const Schedule& schedule, int a, int b, double t, const Vec2& pa, const Vec2& pb,
                           double radius, const ScheduleSettings& settings) {
  const int la = schedule.moving_leg(a, t), lb = schedule.moving_leg(b, t);
  if (la >= 0 && lb >= 0) return 2 * radius + settings.pair_margin;
  if (la < 0 && lb < 0) return 2 * radius - kOverlapSlack;
  const int leg = la >= 0 ? la : lb;
  const int standing = la >= 0 ? b : a;
  const Vec2& where = la >= 0 ? pb : pa;
  for (const Obstacle& o : schedule.legs[leg].move.obstacles) {
    if (o.module == standing && (o.centre - where).norm() < 1e-9) return o.clearance;
  }
  return 2 * radius + settings.static_margin;
}

std::optional<std::string> find_violation(const Schedule& schedule, const Task& task, const ScheduleSettings& settings) {
  for (const Leg& leg : schedule.legs) {
    if (leg.start < schedule.shift_duration - 1e-9) {
      return "module " + std::to_string(leg.move.module) + " leaves before the prelude ends";
    }
  }
  for (const Precedence& p : precedences(schedule, task, settings)) {
    const double before = event_time(schedule.legs[p.before], p.before_end);
    const double after = event_time(schedule.legs[p.after], p.after_end);
    if (after < before + p.gap - 1e-6) {
      return "leg " + std::to_string(p.after) + " (module " + std::to_string(schedule.legs[p.after].move.module) +
             ") breaks its precedence on leg " + std::to_string(p.before);
    }
  }
  const int n = task.size();
  const double radius = task.start.radius;
  std::vector<Box> boxes;
  for (int m = 0; m < n; ++m) boxes.push_back(module_box(schedule, m));
  const double reach = 2 * radius + std::max(settings.pair_margin, settings.static_margin);
  const double end = schedule.makespan();
  const int samples = static_cast<int>(std::ceil(end / settings.check_dt));
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (boxes[a].gap(boxes[b]) > reach) continue;
      for (int q = 0; q <= samples; ++q) {
        const double t = std::min(end, q * settings.check_dt);
        const Vec2 pa = schedule.position(a, t), pb = schedule.position(b, t);
        const double needed = required_separation(schedule, a, b, t, pa, pb, radius, settings);
        if ((pa - pb).norm() < needed - 1e-9) {
          return "modules " + std::to_string(a) + " and " + std::to_string(b) + " are " +
                 std::to_string((pa - pb).norm()) + " apart at t = " + std::to_string(t) + " s (need " +
                 std::to_string(needed) + ")";
        }
      }
    }
  }
  return std::nullopt;
}

namespace {

class ListScheduler {
 public:
  ListScheduler(const Task& task, const ScheduleSettings& settings, Schedule& schedule)
      : task_(task), settings_(settings), schedule_(schedule), n_(task.size()), radius_(task.start.radius) {}

  /// Places leg k (its precedences on earlier legs only) at its earliest valid start.
  void place(int k, const std::vector<Precedence>& constraints) {
    Leg& leg = schedule_.legs[k];
    const int m = leg.move.module;
    double earliest = schedule_.shift_duration;
    for (const Precedence& p : constraints) {
      if (p.after != k) continue;
      const double offset = p.after_end ? leg.duration : 0.0;
      earliest = std::max(earliest, event_time(schedule_.legs[p.before], p.before_end) + p.gap - offset);
    }
    const double horizon = scheduled_end();
    const double sequential = std::max(earliest, horizon);
    schedule_.legs_of_module[m].push_back(k);
    leg.start = sequential;
    const double latest_conflict_at_end = last_conflict_standing_at_end(k, horizon);
    double start = std::max(earliest, latest_conflict_at_end - leg.duration + settings_.check_dt);
    start = earliest + std::ceil(std::max(0.0, start - earliest) / settings_.start_step - 1e-9) * settings_.start_step;
    for (; start < sequential; start += settings_.start_step) {
      leg.start = start;
      if (motion_is_clear(k)) return;
    }
    leg.start = sequential;
    if (!motion_is_clear(k)) throw std::logic_error("scheduler: the sequential start of a leg is not clear");
  }

 private:
  double scheduled_end() const {
    double end = 0;
    for (const auto& list : schedule_.legs_of_module) {
      for (const int k : list) end = std::max(end, schedule_.legs[k].end());
    }
    return end;
  }

  bool clear_at(int m, int j, double t) const {
    const Vec2 pm = schedule_.position(m, t), pj = schedule_.position(j, t);
    return (pm - pj).norm() >= required_separation(schedule_, m, j, t, pm, pj, radius_, settings_) - 1e-9;
  }

  /// The last time up to the horizon at which module m, standing at leg k's end, would be
  /// too close to a module placed so far (the leg must end after it).
  double last_conflict_standing_at_end(int k, double horizon) {
    Leg& leg = schedule_.legs[k];
    const int m = leg.move.module;
    const double saved = leg.start;
    leg.start = -leg.duration - 1.0;  // already arrived at every sampled time
    double last = -1e300;
    const int samples = static_cast<int>(std::ceil(horizon / settings_.check_dt));
    for (int j = 0; j < n_; ++j) {
      if (j == m) continue;
      for (int q = 0; q <= samples; ++q) {
        const double t = std::min(horizon, q * settings_.check_dt);
        if (!clear_at(m, j, t)) last = std::max(last, t);
      }
    }
    leg.start = saved;
    return last;
  }

  /// Leg k at its current start keeps every separation while it drives.
  bool motion_is_clear(int k) const {
    const Leg& leg = schedule_.legs[k];
    const int m = leg.move.module;
    const int samples = std::max(1, static_cast<int>(std::ceil(leg.duration / settings_.check_dt)));
    for (int j = 0; j < n_; ++j) {
      if (j == m) continue;
      for (int q = 0; q <= samples; ++q) {
        if (!clear_at(m, j, leg.start + leg.duration * q / samples)) return false;
      }
    }
    return true;
  }

  const Task& task_;
  const ScheduleSettings& settings_;
  Schedule& schedule_;
  int n_;
  double radius_;
};

}  // namespace

Schedule schedule_moves(const Ordering& ordering, const Task& task, const WorldSettings& world,
                        const ScheduleSettings& settings) {
  Schedule schedule;
  schedule.starts = task.start.positions;
  schedule.shift = ordering.shift;
  schedule.shift_duration = ordering.shift.norm() / (settings.arrival_speed * world.v_max);
  for (const Move& move : ordering.moves) {
    schedule.legs.push_back(make_leg(move, settings.cruise_speed * world.v_max, settings.arrival_speed * world.v_max,
                                     settings.arrival_length, world.dt));
  }
  const std::vector<Precedence> constraints = precedences(schedule, task, settings);
  schedule.legs_of_module.assign(task.size(), {});
  ListScheduler scheduler(task, settings, schedule);
  for (int k = 0; k < static_cast<int>(schedule.legs.size()); ++k) scheduler.place(k, constraints);
  schedule.index_modules(task.size());
  return schedule;
}

}  // namespace ffr

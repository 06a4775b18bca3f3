#pragma once
#include <optional>
#include <string>
#include <vector>

#include "env/settings.hpp"
#include "env/task.hpp"
#include "plan/ordering.hpp"
#include "plan/trajectory.hpp"

namespace ffr {

/// time(event of `after`) >= time(event of `before`) + gap, an event being a leg's start
/// or end: a module's legs in order, a parent leaving after its children left, a child
/// arriving after its target parent arrived.
struct Precedence {
  int before = 0;
  bool before_end = false;
  int after = 0;
  bool after_end = false;
  double gap = 0;
};
std::vector<Precedence> precedences(const Schedule& schedule, const Task& task, const ScheduleSettings& settings);

/// The least centre distance allowed between modules a and b at time t, given where they
/// are: 2r + pair_margin when both drive; when one drives, the clearance its planned path
/// kept from the other if the other stands where the plan saw it, else 2r + static_margin;
/// when both stand, no overlap.
double required_separation(const Schedule& schedule, int a, int b, double t, const Vec2& pa, const Vec2& pb,
                           double radius, const ScheduleSettings& settings);

/// The first broken precedence or separation of a schedule, sampled every check_dt; nullopt
/// when it is valid. The one acceptance test of the scheduler and the refinement.
std::optional<std::string> find_violation(const Schedule& schedule, const Task& task, const ScheduleSettings& settings);

/// List scheduling of the sequential plan: legs in plan order, each at the earliest start
/// (on a start_step grid above its precedences) that keeps every separation against the
/// legs placed before it. Executing the plan one leg at a time always qualifies, so the
/// result is at worst sequential.
Schedule schedule_moves(const Ordering& ordering, const Task& task, const WorldSettings& world,
                        const ScheduleSettings& settings);

}  // namespace ffr

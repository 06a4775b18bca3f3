#pragma once
#include <string>

#include "env/task.hpp"
#include "plan/plan_settings.hpp"
#include "plan/trajectory.hpp"

namespace ffr {

/// The refinement's verdict: the schedule to execute and how it came about.
struct Refinement {
  Schedule schedule;          ///< NLopt's when accepted, else the scheduler's unchanged
  bool accepted = false;      ///< NLopt's trajectories passed find_violation and were shorter
  std::string status;         ///< NLopt's result name (e.g. XTOL_REACHED, ROUNDOFF_LIMITED)
  std::string reason;         ///< why it was accepted or kept
  int evaluations = 0;
};

/// NLopt refinement of all trajectories together, on the paths the scheduler timed
/// (path-velocity decomposition): variables are every leg's start and duration and the
/// makespan T; minimise T subject to every leg ending by T, the precedences, durations
/// between the nominal one (the speed cap, |v| <= cruise_speed v_max) and twice it, and for
/// every pair of modules that come near, the separation the scheduler's rule requires at
/// each sample time (frozen from the scheduler's timing), aggregated over time with a
/// Kreisselmeier-Steinhauser soft maximum. Whatever NLopt returns, or throws (roundoff
/// limited, forced stop, failure), goes through accept_or_keep.
Refinement refine_schedule(const Schedule& scheduled, const Task& task, const PlanSettings& settings);

/// The acceptance rule: NLopt's candidate replaces the scheduler's trajectories only when
/// it is finite, passes find_violation (the same check the scheduler meets) and has a
/// shorter makespan; otherwise the scheduler's are kept and the reason says why.
/// MAXEVAL_REACHED and friends count as successes to NLopt, so nothing is trusted unchecked.
Refinement accept_or_keep(const Schedule& scheduled, Schedule candidate, const std::string& status,
                          const Task& task, const ScheduleSettings& settings);

}  // namespace ffr

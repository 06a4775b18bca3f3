#pragma once
// The comparison of the paper's Table 1: MC, AT, CR per method and task, with the
// centralised planner's row (its compute time and makespan beside its scores).
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/rollout.hpp"
#include "plan/plan_settings.hpp"

namespace ffr {

struct CompareOptions {
  std::vector<std::string> methods;  ///< learning methods (learn.algo names); may be empty
  std::string policies;              ///< folder holding <method>-<task>-s<seed>/checkpoint.pt
  std::vector<std::uint64_t> seeds = {1};
  int episodes = 20;                 ///< test episodes per policy seed (deterministic actions)
  std::uint64_t eval_seed = 1000;
  bool train_missing = false;        ///< train absent policies with the default settings
  bool planner = true;               ///< add the planner's row
  int planner_episodes = 10;
  PlanSettings plan;
};

struct CompareRow {
  std::string task;
  std::string method;  ///< a learn.algo name, or "planner:<name>"
  MetricsSummary summary;
  /// Planner rows only: mean planning CPU seconds and makespan (after refinement), plans solved.
  double planning_cpu_seconds = 0;
  double makespan = 0;
  int solved = 0;
};

/// `<policies>/<method>-<task>-s<seed>`: where a method's policy for a task is looked for.
std::string policy_dir(const std::string& policies, const std::string& method, const std::string& task,
                       std::uint64_t seed);

/// One row per (task, method) and one planner row per task. `tasks` holds each task's
/// environment settings. Throws Error listing every missing policy unless train_missing.
/// Under MPI the ranks share the trainings and only the root returns rows (the others none).
std::vector<CompareRow> run_compare(const std::vector<EnvSettings>& tasks, const CompareOptions& options,
                                    bool show_progress);

/// The table as Markdown (mean ± SEM, episode and seed counts) and as CSV.
std::string compare_markdown(const std::vector<CompareRow>& rows);
std::string compare_csv(const std::vector<CompareRow>& rows);

}  // namespace ffr

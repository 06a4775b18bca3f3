#pragma once
// MC against the termination step (SPEC §10, the paper's Fig. 8): a method's policies under
// `episode.termination = fixed` for each step count, and the distributed criterion's point
// (its MC at its mean episode length); the planner's MC is the reference line.
// docs/analysis.md.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"

namespace ffr {

struct TerminationOptions {
  EnvSettings env;     ///< the task; termination and fixed_steps are set per point
  PolicySource policy;  ///< <policies>/<method>-<task>-s<seed>
  /// Fixed episode lengths in control steps; episode.t_max is raised to the length when shorter.
  std::vector<int> fixed_steps = {25, 50, 75, 100, 150, 200, 250, 300};
  TestEpisodes test;  ///< per policy seed and point, deterministic actions
  PlannerReference planner;
  std::string out = "runs/termination";
  std::string invocation;  ///< recorded in the manifest
};

struct TerminationRow {
  std::string termination;  ///< "fixed" or "distributed"
  MetricsSummary summary;   ///< summary.steps: the episode length (exactly the fixed count for "fixed")
};

struct TerminationResult : AnalysisOutcome {
  std::vector<TerminationRow> rows;  ///< the fixed counts in order, then the distributed criterion
  std::optional<MetricsSummary> planner;
};

/// Finds (or trains, with policy.train_missing) the policies, evaluates every point, writes
/// <out>/termination.csv, termination.{gp,png,svg} and manifest.json. Throws Error on an
/// empty, repeated or non-positive step count.
TerminationResult run_termination(const TerminationOptions& options, const std::atomic<bool>& stop,
                                  bool show_progress);

/// termination,steps,steps_sem,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds.
std::string termination_csv(const std::vector<TerminationRow>& rows);

}  // namespace ffr

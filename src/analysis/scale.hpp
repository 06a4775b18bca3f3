#pragma once
// Scale (SPEC §10, the paper's Fig. 7): a method's policies, trained at one number of
// modules, tested with more and fewer modules, and with modules failing or joining in the
// middle of an episode; the planner at every module count is the reference. docs/analysis.md.
#include <atomic>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"

namespace ffr {

struct ScaleOptions {
  EnvSettings env;      ///< the task; env.task.modules is the policies' training size
  PolicySource policy;  ///< <policies>/<method>-<task>-s<seed>, trained at env.task.modules
  std::vector<int> modules = {8, 12, 16, 20};  ///< module counts at the start of the test episodes
  int remove = 0;       ///< modules that fail mid-episode (0: no such scenario)
  int add = 0;          ///< modules that join mid-episode (0: no such scenario)
  int at_step = 100;    ///< the control step of the failure or joining
  TestEpisodes test;    ///< per policy seed, module count and scenario, deterministic actions
  PlannerReference planner;
  std::string out = "runs/scale";
  std::string invocation;  ///< recorded in the manifest
};

struct ScaleRow {
  int modules = 0;         ///< at the start of the episode
  std::string scenario;    ///< "steady", or change_label (e.g. "remove2-at100")
  std::string controller;  ///< the method, or "planner:<name>"
  bool planner = false;    ///< the planner's row
  MetricsSummary summary;  ///< pooled over the policy seeds
};

struct ScaleResult : AnalysisOutcome {
  std::vector<ScaleRow> rows;  ///< per module count and scenario: the method, then the planner
};

/// Finds (or trains, with policy.train_missing) the policies, evaluates every module count
/// and scenario, writes <out>/scale.csv, scale.{gp,png,svg} and manifest.json. Throws Error
/// before any work on an empty or repeated module count, or a change that cannot apply.
ScaleResult run_scale(const ScaleOptions& options, const std::atomic<bool>& stop, bool show_progress);

/// modules,scenario,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds.
std::string scale_csv(const std::vector<ScaleRow>& rows);

}  // namespace ffr

#pragma once
// Generalisation (SPEC §10, the paper's Fig. 6): a method's policies trained on one task,
// tested on other tasks with the same number of modules, beside their on-task result and
// the planner on every task. docs/analysis.md.
#include <atomic>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"

namespace ffr {

struct GeneralizeOptions {
  EnvSettings train;               ///< the task the policies were trained on
  std::vector<EnvSettings> tests;  ///< the tasks they are tested on (the training task is left out)
  PolicySource policy;             ///< <policies>/<method>-<train task>-s<seed>
  TestEpisodes test;               ///< per policy seed and task, deterministic actions
  PlannerReference planner;
  std::string out = "runs/generalize";
  std::string invocation;  ///< recorded in the manifest
};

struct GeneralizeRow {
  std::string task;        ///< the test task
  bool on_task = false;    ///< the training task itself
  std::string controller;  ///< the method, or "planner:<name>"
  bool planner = false;    ///< the planner's row
  MetricsSummary summary;  ///< pooled over the policy seeds
};

struct GeneralizeResult : AnalysisOutcome {
  std::vector<GeneralizeRow> rows;  ///< per task (training task first): the method, then the planner
};

/// Finds (or trains, with policy.train_missing) the policies, evaluates them on every task,
/// writes <out>/generalize.csv, generalize.{gp,png,svg} and manifest.json. Throws Error
/// before any work when a test task has another number of modules than the training task.
GeneralizeResult run_generalize(const GeneralizeOptions& options, const std::atomic<bool>& stop, bool show_progress);

/// train_task,test_task,on_task,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds.
std::string generalize_csv(const std::string& train_task, const std::vector<GeneralizeRow>& rows);

}  // namespace ffr

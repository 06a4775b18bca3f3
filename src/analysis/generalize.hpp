#pragma once
// Generalisation, two ways (docs/analysis.md):
// - SPEC §10, the paper's Fig. 6: a method's policies trained on one task, tested on other
//   tasks with the same number of modules, beside their on-task result and the planner;
// - a given policy (the generalist, say) tested as it is on named tasks at several N and on
//   the held-out random pairs, beside greedy on the same episodes.
#include <atomic>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"

namespace ffr {

/// One group of test episodes, one row per controller: a task at one N, or the held-out pairs
/// with one N (or all of them).
struct TestSet {
  std::string task;               ///< "r2a", "holdout"
  std::string modules;            ///< "20"; "8-32" for held-out pairs of several N together
  std::vector<EnvSettings> envs;  ///< one per pair; the test episodes run on each
};

/// The test set of one task on `env`: its name and N, the one environment.
TestSet single_test_set(const EnvSettings& env);

/// The held-out benchmark in `folder` (holdout.json and its shape files) on `base`'s settings:
/// one test set per number of modules, in increasing order, then one of every pair. Throws
/// Error naming the file when the manifest is missing or malformed.
std::vector<TestSet> holdout_test_sets(const EnvSettings& base, const std::string& folder);

struct GeneralizeOptions {
  EnvSettings train;            ///< the task the policies were trained on
  std::vector<TestSet> tests;   ///< the tasks they are tested on (the training task is left out)
  PolicySource policy;          ///< <policies>/<method>-<train task>-s<seed>
  /// Run folders tested as they are, instead of `policy`'s: they may run on any number of
  /// modules, `tests` is all they are tested on, and greedy on the same episodes is the
  /// reference (the planner is not run). `train` is then unused.
  std::vector<std::string> given;
  TestEpisodes test;  ///< per policy seed and task, deterministic actions
  PlannerReference planner;
  std::string out = "runs/generalize";
  std::string invocation;  ///< recorded in the manifest
};

struct GeneralizeRow {
  std::string task;        ///< the test task
  std::string modules;     ///< its number of modules, as in TestSet
  bool on_task = false;    ///< the training task itself
  std::string controller;  ///< the method (or "policy"), "planner:<name>" or "greedy"
  bool reference = false;  ///< the planner's or greedy's row
  MetricsSummary summary;  ///< pooled over the policy seeds
};

struct GeneralizeResult : AnalysisOutcome {
  std::string train_task;           ///< the policies' training task
  std::vector<GeneralizeRow> rows;  ///< per task (training task first): the policies, then the reference
};

/// Finds (or trains, with policy.train_missing) the policies, evaluates them on every task,
/// writes <out>/generalize.csv, generalize.{gp,png,svg} and manifest.json. Throws Error
/// before any work when a test task has another number of modules than the training task
/// (unless the policies are given).
GeneralizeResult run_generalize(const GeneralizeOptions& options, const std::atomic<bool>& stop, bool show_progress);

/// train_task,test_task,modules,on_task,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,
/// seeds,MC_seed_sem,CR_seed_sem.
std::string generalize_csv(const GeneralizeResult& result);

}  // namespace ffr

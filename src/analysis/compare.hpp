#pragma once
// The comparison of the paper's Table 1: MC, AT, CR per method and task, pooled over
// policy seeds, with the greedy controller's and the centralised planner's rows (the
// planner's compute time and makespan beside its scores). An analysis on Experiment like
// the others: policies trained where missing (--train-missing), evaluations cached in the
// output folder, both shared among MPI ranks, and a rerun reuses everything finished.
#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"

namespace ffr {

struct CompareOptions {
  std::vector<EnvSettings> tasks;    ///< each task's environment; a policy must have been trained in it
  std::vector<Algorithm> methods;    ///< learning methods; may be empty
  PolicySource policies;             ///< folder, seeds, --train-missing and learner; .method is set per method
  TestEpisodes test;                 ///< per policy seed, deterministic actions
  bool greedy = true;                ///< add the scripted greedy controller's row
  PlannerReference planner;          ///< the planner's row (its first planner.episodes test episodes)
  std::string out = "runs/compare";  ///< table.{md,csv,gp,png,svg}, manifest.json, evaluations/
  std::string invocation;            ///< recorded in the manifest
};

struct CompareRow {
  std::string task;
  std::string method;  ///< a learn.algo name, "greedy", or "planner:<name>"
  MetricsSummary summary;
  /// Learned coordination at the end of training, mean over seeds: APPO's mean |α| over
  /// modules, CoPO's mean LCF (z, in [-1, 1]); empty for the other rows.
  std::optional<double> coordination;
  std::optional<PlannerEvaluation> planner;  ///< planner rows: compute time, makespan, plans solved
};

struct CompareResult : AnalysisOutcome {
  std::vector<CompareRow> rows;  ///< per task: each method in order, then greedy, then the planner
};

/// Trains (with policies.train_missing) or checks every policy, evaluates each seed's policy
/// and the references, then writes <out>/table.md, table.csv, table.{gp,png,svg} and
/// manifest.json. Throws Error naming every missing policy (without train_missing) and any
/// policy trained under other environment settings than its task's.
CompareResult run_compare(const CompareOptions& options, const std::atomic<bool>& stop, bool show_progress);

/// The table as Markdown (mean ± SEM, episode and seed counts) and as CSV.
std::string compare_markdown(const std::vector<CompareRow>& rows);
std::string compare_csv(const std::vector<CompareRow>& rows);

}  // namespace ffr

#pragma once
// The alpha sweep (SPEC §10): for each alpha of a grid, fixed-alpha runs (APPO with alpha
// frozen for all modules, no meta step) over several seeds, evaluated for MC, AT and CR;
// learned APPO on the same seeds, the greedy controller and the planner are the reference
// lines. docs/analysis.md.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"

namespace ffr {

struct SweepOptions {
  RunSettings base;  ///< environment and learner of every run; learn.algo and learn.alpha are set per run
  std::vector<double> alphas = {-1, -0.5, 0, 0.25, 0.5, 0.75, 1};
  std::vector<std::uint64_t> seeds = {1, 2, 3};
  TestEpisodes test;     ///< per run, deterministic actions
  bool learned = false;  ///< also train APPO with a learned alpha on the same seeds (<out>/runs/appo-<task>-s<seed>)
  bool greedy = true;    ///< the scripted greedy controller as a reference
  PlannerReference planner;
  std::string out = "runs/sweep";  ///< runs go to <out>/runs/fixed-alpha<alpha>-<task>-s<seed>
  std::string invocation;          ///< recorded in the manifest
};

struct SweepPoint {
  double alpha = 0;
  MetricsSummary summary;  ///< test episodes pooled over the seeds
};

/// A reference row beside the grid: learned APPO, greedy or the planner.
struct SweepReference {
  std::string policy;        ///< appo | greedy | planner (planner rrtstar ...)
  MetricsSummary summary;
  std::optional<double> alpha;  ///< learned APPO: the final alpha, mean over modules and seeds
  std::optional<double> abs_alpha;  ///< learned APPO: the final |alpha|, mean over modules and seeds
};

struct SweepResult : AnalysisOutcome {
  std::vector<SweepPoint> points;  ///< in the order of options.alphas
  std::vector<SweepReference> references;  ///< appo (when learned), greedy, planner, as enabled
};

/// Trains (or reuses, or resumes) every run, evaluates it (its evaluation.json is reused),
/// then writes <out>/sweep.csv, sweep.{gp,png,svg} and manifest.json. Throws Error on an
/// alpha outside [-1, 1] or twice in the grid.
SweepResult run_sweep_alpha(const SweepOptions& options, const std::atomic<bool>& stop, bool show_progress);

/// policy,alpha,abs_alpha,seeds,episodes,MC,MC_sem,AT,AT_sem,CR,CR_sem: a fixed-alpha row per
/// alpha, then the references (alpha and abs_alpha empty where they do not apply);
/// episodes pooled over the seeds.
std::string sweep_csv(const SweepResult& result);

}  // namespace ffr

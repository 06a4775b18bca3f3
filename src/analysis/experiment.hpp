#pragma once
// What the analyses (sweep-alpha, schelling, generalize, termination; docs/analysis.md)
// share: training runs that are reused when finished and resumed when interrupted,
// evaluations cached in files keyed by everything they depend on, and the output folder's
// CSV, figure and manifest. A rerun after an interruption therefore redoes nothing finished.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/outcome.hpp"
#include "analysis/plot.hpp"
#include "analysis/run_folders.hpp"
#include "core/output_folder.hpp"
#include "env/rollout.hpp"
#include "env/module_change.hpp"
#include "learn/learn_settings.hpp"
#include "plan/plan_settings.hpp"

namespace ffr {

/// Test episodes of an evaluation: episode e uses episode_seed(seed, 0, e) (run_rollout).
struct TestEpisodes {
  int episodes = 20;
  std::uint64_t seed = 1000;
};

/// Test episodes beyond the conditions a policy was trained in (the scale analysis); the
/// default plays the task as it is.
struct EpisodeVariant {
  bool any_module_count = false;  ///< a policy may run on another number of modules than it was trained for
  ModuleChange change;            ///< modules failing or joining mid-episode; none when change.modules == 0
};

/// The planner as an analysis' reference line.
struct PlannerReference {
  bool enabled = true;
  int episodes = 10;
  PlanSettings settings;
};

/// The planner's test episodes, pooled, and what its plans cost.
struct PlannerEvaluation {
  MetricsSummary summary;
  double planning_cpu_seconds = 0;  ///< mean over the plans made
  double makespan = 0;              ///< mean over the plans made, after refinement (s)
  int solved = 0;                   ///< plans that reached the target
};

/// The book-keeping of one analysis writing into one output folder.
class Experiment {
 public:
  /// Claims `out` (locked while the analysis runs; refused with Error when it holds another
  /// analysis' results, a training run or a rollout's records; its own earlier results are
  /// reused). `analysis` (its name) and `invocation` (the command and its options) go into
  /// the manifest; `stop` interrupts training between iterations, and the analyses check
  /// it between units of work.
  Experiment(std::string out, std::string analysis, std::string invocation, const std::atomic<bool>& stop,
             bool show_progress);

  /// Under MPI with more than one rank: `work(k)` for this rank's items k of `items` (dealt
  /// round-robin), then a wait for every rank. The analysis then goes on at the root alone,
  /// as it would in one process, and finds every run and evaluation the ranks finished in
  /// their files (the ranks share the output folder's file system), so its results are
  /// those of one process. Alone, it does nothing and returns true. Returns false on the
  /// other ranks, and everywhere when any rank was stopped (`work` returned false); throws
  /// Error on every rank when a rank's work failed, naming that rank.
  bool share(std::size_t items, const std::function<bool(std::size_t)>& work);

  /// share() with nothing to share: under MPI the root alone goes on.
  bool root_only() { return share(0, [](std::size_t) { return true; }); }

  /// The outcome so far of an analysis that share() or `stop` ended early.
  AnalysisOutcome unfinished() const;

  /// Makes `run` spend its budget: a finished run is reused, an interrupted one resumed from
  /// its checkpoint, a missing one trained. Throws Error when the folder holds a run with
  /// other settings or another seed. Returns false when `stop` ended the training first.
  bool ensure_trained(const RunRequest& run);

  /// Records the policy in run folder `dir`, used as it is (not trained here), for the
  /// manifest; throws Error when it has no checkpoint.
  void use_policy(const std::string& dir);

  /// The run folders of `source` for the task of `env`, one per seed. An existing policy is
  /// used as it is (resumed first when unfinished and source.train_missing); a missing one
  /// is trained with source.learn when source.train_missing, else Error lists every missing
  /// one. Returns an empty list when `stop` ended a training.
  std::vector<std::string> method_policies(const PolicySource& source, const EnvSettings& env);

  /// `compute()`'s result, kept in `file` under `key`: read back instead of recomputed when
  /// the file holds the same key (a key holds everything the result depends on).
  nlohmann::json cached(const std::string& file, const nlohmann::json& key,
                        const std::function<nlohmann::json()>& compute);

  /// Deterministic test episodes of the policy in run folder `policy` on `env`, cached in
  /// `file`. Throws Error when the policy was trained for another number of modules.
  std::vector<EpisodeMetrics> evaluate_policy(const std::string& policy, const EnvSettings& env,
                                              const TestEpisodes& test, const std::string& file,
                                              const EpisodeVariant& variant = {});
  /// evaluate_policy for every run folder of `policies`, pooled into one summary; folder D's
  /// episodes are cached in <out>/evaluations/<D's name>-<label>.json.
  MetricsSummary evaluate_policies(const std::vector<std::string>& policies, const EnvSettings& env,
                                   const TestEpisodes& test, const std::string& label,
                                   const EpisodeVariant& variant = {});
  /// The planner's test episodes on `env` (its first `planner.episodes`), pooled; cached in
  /// <out>/evaluations/planner-<task>-n<modules>[-<change>].json. With a module change the
  /// planner plans again from the state the change leaves.
  PlannerEvaluation evaluate_planner(const PlannerReference& planner, const EnvSettings& env, std::uint64_t seed,
                                     const EpisodeVariant& variant = {});
  /// The test episodes of a scripted controller (make_controller's names) on `env`, cached
  /// in <out>/evaluations/<name>-<task>-n<modules>.json.
  std::vector<EpisodeMetrics> controller_episodes(const std::string& name, const EnvSettings& env,
                                                  const TestEpisodes& test);
  /// controller_episodes, pooled.
  MetricsSummary evaluate_controller(const std::string& name, const EnvSettings& env, const TestEpisodes& test) {
    return summarize(controller_episodes(name, env, test), 1);
  }

  /// <out>/evaluations/<label>.json, each character awkward in a file name replaced by '_'.
  std::string evaluation_file(const std::string& label) const;

  /// The closing of every analysis: writes `<out>/<name>.csv`, then the figure
  /// `<out>/<name>.{gp,png,svg}`, then `<out>/manifest.json` (`details` plus the invocation,
  /// the runs used, the work counts, the figure's status, versions and time), and marks
  /// `outcome` complete with the figure's status and the work counts.
  void finish(AnalysisOutcome& outcome, const std::string& name, const std::string& csv, const PlotSpec& plot,
              nlohmann::json details) const;

  /// A line on stderr saying what the analysis is doing (when showing progress).
  void note(const std::string& line) const;

  bool stopped() const { return halted_ || stop_.load(); }
  bool show_progress() const { return show_progress_; }
  const std::string& out() const { return out_; }
  /// What the analysis did. Under MPI, the ranks' shares summed: the root's pass after the
  /// share reads their results back, so its reuse of them is not counted again.
  WorkCounts counts() const;

 private:
  /// <out>/evaluations/<name>-<task>-n<modules>[-<change>].json: a reference's cache file.
  std::string reference_file(const std::string& name, const Task& task, const ModuleChange& change = {}) const;
  /// Trains the run in `dir`: a new one with `settings`, or (null) the one saved there.
  bool train(const std::string& dir, std::uint64_t seed, const RunSettings* settings);
  void record_run(const std::string& dir, std::uint64_t seed, const std::string& status);

  std::string out_, analysis_, invocation_;
  std::optional<OutputLock> lock_;  ///< held by the root for the whole analysis
  const std::atomic<bool>& stop_;
  bool show_progress_;
  WorkCounts counts_;          ///< this process' work since the share (all of it without MPI)
  WorkCounts shared_counts_;   ///< every rank's work in the share, summed
  nlohmann::json runs_ = nlohmann::json::array();
  nlohmann::json ranks_ = nlohmann::json::array();  ///< each rank's shared work, for the manifest
  bool halted_ = false;                             ///< a rank was stopped during share()
};

/// An analysis' result when share() or a stop ended it early: the outcome, no numbers.
template <class Result>
Result ended_early(const Experiment& ex) {
  Result result;
  static_cast<AnalysisOutcome&>(result) = ex.unfinished();
  return result;
}

/// "remove4-at100", "add4-at100": a module change in file names and tables; "" for none.
std::string change_label(const ModuleChange& change);

}  // namespace ffr

#pragma once
// Episodes of a controller on a task, the way every command scores one: episode e of a
// rollout plays episode_seed(seed, 0, e), so any single episode can be re-run alone, and
// the metrics are pooled as mean ± SEM.
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <span>
#include <vector>

#include "env/controller.hpp"
#include "env/metrics.hpp"
#include "env/record.hpp"
#include "env/settings.hpp"
#include "env/task.hpp"

namespace ffr {

/// Mean +- SEM of the reported metrics over episodes (and seeds).
struct MetricsSummary {
  MeanSem congruence, average_time, conflict_rate, steps;
  int episodes = 0;
  int seeds = 0;
  /// Where the summary pools the episodes of several trained policies: the SEM of the
  /// policies' own mean MC, CR and AT (one value per training seed), NaN otherwise. A policy's
  /// episodes share its training run, so the episode SEM above understates how much a
  /// mean would move with other seeds; compare methods with these.
  double congruence_seed_sem = std::numeric_limits<double>::quiet_NaN();
  double conflict_rate_seed_sem = std::numeric_limits<double>::quiet_NaN();
  double average_time_seed_sem = std::numeric_limits<double>::quiet_NaN();
};
MetricsSummary summarize(const std::vector<EpisodeMetrics>& episodes, int seeds);
/// The episodes of several trained policies (one list per training seed) pooled, with the
/// seed SEMs filled when there is more than one policy.
MetricsSummary summarize_seeds(const std::vector<std::vector<EpisodeMetrics>>& per_seed);
nlohmann::json summary_to_json(const MetricsSummary& s);
/// A small fixed-width table of MC, AT and CR as mean +- SEM.
std::string summary_table(const MetricsSummary& s);
/// The same table with one mean +- SEM column pair per summary, headed by its name (the
/// summaries of several controllers on the same episodes, side by side).
std::string summary_table(std::span<const MetricsSummary> summaries, std::span<const std::string> names);

struct RolloutOptions {
  int episodes = 10;
  std::uint64_t seed = 1;
  bool record = true;        ///< keep every episode's record (positions, links, events)
  std::string controller{};  ///< written into each record: who played it
};

struct RolloutResult {
  std::vector<std::uint64_t> seeds;  ///< per episode
  std::vector<EpisodeMetrics> metrics;
  std::vector<EpisodeRecord> records;
  MetricsSummary summary;
};

/// Runs `options.episodes` episodes of `controller` on `task`; episode e uses
/// episode_seed(seed, 0, e).
RolloutResult run_rollout(std::shared_ptr<const Task> task, const EnvSettings& settings, Controller& controller,
                          const RolloutOptions& options, bool show_progress);

}  // namespace ffr

#pragma once
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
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
};
MetricsSummary summarize(const std::vector<EpisodeMetrics>& episodes, int seeds);
nlohmann::json summary_to_json(const MetricsSummary& s);
/// A small fixed-width table of MC, AT and CR as mean +- SEM.
std::string summary_table(const MetricsSummary& s);

struct RolloutOptions {
  int episodes = 10;
  std::uint64_t seed = 1;
  bool record = true;  ///< keep every episode's record (positions, links, events)
};

struct RolloutResult {
  std::vector<std::uint64_t> seeds;  ///< per episode
  std::vector<EpisodeMetrics> metrics;
  std::vector<EpisodeRecord> records;
  MetricsSummary summary;
};

/// Runs `options.episodes` episodes of `controller` on `task`; episode e uses
/// episode_seed(seed, 0, e), so any single episode can be re-run alone.
RolloutResult run_rollout(std::shared_ptr<const Task> task, const EnvSettings& settings, Controller& controller,
                          const RolloutOptions& options, bool show_progress);

/// Writes a rollout's folder atomically file by file: settings.json (resolved settings,
/// seed, controller, versions), metrics.csv (one row per episode), summary.json and
/// episodes/episode_NNN.json.
void write_rollout(const std::string& dir, const RolloutResult& result, const nlohmann::json& manifest);

/// Draws every recorded episode as `dir`/episode_E.png (film strip) and .gif.
void render_rollout(const std::string& dir, const RolloutResult& result);

}  // namespace ffr

#include "env/rollout.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "env/env.hpp"
#include "core/progress.hpp"

namespace ffr {
namespace {

MeanSem field_mean_sem(const std::vector<EpisodeMetrics>& episodes, double EpisodeMetrics::*field) {
  std::vector<double> values;
  values.reserve(episodes.size());
  for (const EpisodeMetrics& m : episodes) values.push_back(m.*field);
  return mean_sem(values);
}

nlohmann::json mean_sem_json(const MeanSem& m) { return {{"mean", m.mean}, {"sem", m.sem}, {"n", m.n}}; }

}  // namespace

MetricsSummary summarize(const std::vector<EpisodeMetrics>& episodes, int seeds) {
  MetricsSummary s;
  s.congruence = field_mean_sem(episodes, &EpisodeMetrics::congruence);
  s.average_time = field_mean_sem(episodes, &EpisodeMetrics::average_time);
  s.conflict_rate = field_mean_sem(episodes, &EpisodeMetrics::conflict_rate);
  std::vector<double> steps;
  for (const EpisodeMetrics& m : episodes) steps.push_back(m.steps);
  s.steps = mean_sem(steps);
  s.episodes = static_cast<int>(episodes.size());
  s.seeds = seeds;
  return s;
}

MetricsSummary summarize_seeds(const std::vector<std::vector<EpisodeMetrics>>& per_seed) {
  std::vector<EpisodeMetrics> episodes;
  std::vector<double> seed_congruence, seed_conflict_rate, seed_average_time;
  for (const std::vector<EpisodeMetrics>& own : per_seed) {
    seed_congruence.push_back(field_mean_sem(own, &EpisodeMetrics::congruence).mean);
    seed_conflict_rate.push_back(field_mean_sem(own, &EpisodeMetrics::conflict_rate).mean);
    seed_average_time.push_back(field_mean_sem(own, &EpisodeMetrics::average_time).mean);
    episodes.insert(episodes.end(), own.begin(), own.end());
  }
  MetricsSummary s = summarize(episodes, static_cast<int>(per_seed.size()));
  s.congruence_seed_sem = seed_sem(seed_congruence);
  s.conflict_rate_seed_sem = seed_sem(seed_conflict_rate);
  s.average_time_seed_sem = seed_sem(seed_average_time);
  return s;
}

nlohmann::json summary_to_json(const MetricsSummary& s) {
  nlohmann::json j = {{"MC", mean_sem_json(s.congruence)}, {"AT", mean_sem_json(s.average_time)},
          {"CR", mean_sem_json(s.conflict_rate)}, {"steps", mean_sem_json(s.steps)},
          {"episodes", s.episodes}, {"seeds", s.seeds}};
  if (!std::isnan(s.congruence_seed_sem)) {
    j["MC_seed_sem"] = s.congruence_seed_sem;
    j["CR_seed_sem"] = s.conflict_rate_seed_sem;
    j["AT_seed_sem"] = s.average_time_seed_sem;
  }
  return j;
}

std::string summary_table(const MetricsSummary& s) {
  const std::string mean = "mean";
  return summary_table(std::span(&s, 1), std::span(&mean, 1));
}

std::string summary_table(std::span<const MetricsSummary> summaries, std::span<const std::string> names) {
  std::ostringstream out;
  char cell[64];
  const auto put = [&](const char* format, auto... values) {
    std::snprintf(cell, sizeof cell, format, values...);
    out << cell;
  };
  put("%-22s", "metric");
  for (const std::string& name : names) put(" %10s %9s", name.c_str(), "± SEM");
  out << '\n';
  const auto row = [&](const char* label, MeanSem MetricsSummary::*metric) {
    put("%-22s", label);
    for (const MetricsSummary& s : summaries) put(" %10.2f %9.2f", (s.*metric).mean, (s.*metric).sem);
    out << '\n';
  };
  row("MC  congruence (%)", &MetricsSummary::congruence);
  row("AT  completion (s)", &MetricsSummary::average_time);
  row("CR  conflict rate (%)", &MetricsSummary::conflict_rate);
  row("episode length (steps)", &MetricsSummary::steps);
  const MetricsSummary& first = summaries.front();
  out << first.episodes << " episodes, " << first.seeds << " seed" << (first.seeds == 1 ? "" : "s") << "\n";
  return out.str();
}

RolloutResult run_rollout(std::shared_ptr<const Task> task, const EnvSettings& settings, Controller& controller,
                          const RolloutOptions& options, bool show_progress) {
  Env env(task, settings);
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  RolloutResult result;
  Progress progress("rollout", options.episodes, "episodes");
  for (int e = 0; e < options.episodes; ++e) {
    const std::uint64_t seed = episode_seed(options.seed, 0, static_cast<std::uint64_t>(e));
    EpisodeRecord record;
    record.controller = options.controller;
    env.record_into(options.record ? &record : nullptr);
    run_episode(env, controller, seed, actions);
    result.seeds.push_back(seed);
    result.metrics.push_back(env.metrics());
    if (options.record) result.records.push_back(std::move(record));
    if (show_progress) progress.update(e + 1);
  }
  env.record_into(nullptr);
  result.summary = summarize(result.metrics, 1);
  if (show_progress) progress.finish(options.episodes);
  return result;
}

}  // namespace ffr

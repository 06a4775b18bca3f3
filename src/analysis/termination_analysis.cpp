#include "analysis/termination_analysis.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "analysis/csv_fields.hpp"
#include "core/error.hpp"

namespace ffr {
namespace {

void check_steps(const std::vector<int>& steps) {
  if (steps.empty()) throw Error("the termination analysis needs at least one fixed step count");
  std::set<int> seen;
  for (const int s : steps) {
    if (s < 1) throw Error("fixed step count " + std::to_string(s) + " must be >= 1");
    if (!seen.insert(s).second) throw Error("fixed step count " + std::to_string(s) + " is in the list twice");
  }
}

/// The task's settings with the episode ended after exactly `steps` control steps.
EnvSettings fixed_termination(EnvSettings env, int steps) {
  env.episode.termination = TerminationMode::fixed;
  env.episode.fixed_steps = steps;
  env.episode.t_max = std::max(env.episode.t_max, steps);
  return env;
}

PlotSpec termination_plot(const TerminationOptions& o, const TerminationResult& r) {
  PlotSpec plot;
  plot.title = name_of(o.policy.method) + " on " + o.env.task.name + ": MC against the termination step (" +
               count_of(o.policy.seeds.size(), "seed") + " × " +
               count_of(static_cast<std::size_t>(o.test.episodes), "episode") + ")";
  plot.y_from_zero = true;
  char unit[64];
  std::snprintf(unit, sizeof unit, "episode length (control steps of %g s)", o.env.world.dt);
  plot.x_label = unit;
  plot.y_label = "MC: shape congruence (%)";
  PlotSeries fixed{name_of(o.policy.method) + ", fixed termination step", SeriesStyle::band, {}, {}, {}, {}, 0};
  PlotSeries distributed{name_of(o.policy.method) + ", distributed termination (at its mean episode length)",
                         SeriesStyle::points, {}, {}, {}, {}, 1};
  for (const TerminationRow& row : r.rows) {
    PlotSeries& s = row.termination == "fixed" ? fixed : distributed;
    s.x.push_back(row.summary.steps.mean);
    s.y.push_back(row.summary.congruence.mean);
    s.y_err.push_back(row.summary.congruence.sem);
    if (&s == &distributed) s.x_err.push_back(row.summary.steps.sem);
  }
  plot.series = {fixed, distributed};
  if (r.planner) {
    plot.references.push_back({"planner " + o.planner.settings.planner.name + " MC (" + name_of(o.env.episode.termination) +
                                   " termination)",
                               r.planner->congruence.mean, 6, 3});
  }
  return plot;
}

}  // namespace

TerminationResult run_termination(const TerminationOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  check_steps(o.fixed_steps);
  Experiment ex(o.out, "termination", o.invocation, stop, show_progress);
  TerminationResult result;
  if (!ex.root_only()) return ended_early<TerminationResult>(ex);  // under MPI the root does all of it
  std::vector<std::string> policies;
  // Finds or trains the policies, then evaluates point after point; false when stopped.
  const auto collect = [&] {
    policies = ex.method_policies(o.policy, o.env);
    if (policies.empty()) return false;
    for (const int steps : o.fixed_steps) {
      if (ex.stopped()) return false;
      ex.note("termination: fixed after " + std::to_string(steps) + " steps");
      result.rows.push_back({"fixed", ex.evaluate_policies(policies, fixed_termination(o.env, steps), o.test,
                                                           "fixed" + std::to_string(steps))});
    }
    EnvSettings distributed = o.env;
    distributed.episode.termination = TerminationMode::distributed;
    ex.note("termination: distributed");
    result.rows.push_back({"distributed", ex.evaluate_policies(policies, distributed, o.test, "distributed")});
    return true;
  };
  const bool collected = collect();
  result.work = ex.counts();
  if (!collected) return result;
  if (o.planner.enabled) result.planner = ex.evaluate_planner(o.planner, o.env, o.test.seed).summary;
  const nlohmann::json details = {
      {"method", name_of(o.policy.method)},
      {"policies", policies},
      {"seeds", o.policy.seeds},
      {"settings", o.env},
      {"fixed_steps", o.fixed_steps},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"planner", result.planner ? nlohmann::json{{"settings", o.planner.settings},
                                                  {"episodes", o.planner.episodes},
                                                  {"summary", summary_to_json(*result.planner)}}
                                 : nlohmann::json()}};
  ex.finish(result, "termination", termination_csv(result.rows), termination_plot(o, result), details);
  return result;
}

std::string termination_csv(const std::vector<TerminationRow>& rows) {
  std::ostringstream out;
  out << "termination,steps,steps_sem,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds," << kSeedSemColumns << '\n';
  for (const TerminationRow& r : rows) {
    const MetricsSummary& s = r.summary;
    out << r.termination << ',' << csv_pair(s.steps) << ',' << csv_pair(s.congruence) << ',' << csv_pair(s.average_time)
        << ',' << csv_pair(s.conflict_rate) << ',' << s.episodes << ',' << s.seeds << ',' << csv_seed_sems(s) << '\n';
  }
  return out.str();
}

}  // namespace ffr

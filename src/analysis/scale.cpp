#include "analysis/scale.hpp"

#include <set>
#include <sstream>

#include "analysis/csv_fields.hpp"
#include "core/error.hpp"

namespace ffr {
namespace {

/// The task of `env` with `modules` modules; throws Error when its shapes have a fixed count.
EnvSettings with_modules(EnvSettings env, int modules) {
  env.task.modules = modules;
  const int built = make_task(env.task, env.world.radius).size();
  if (built != modules) {
    throw Error("task '" + env.task.name + "' has " + std::to_string(built) +
                " modules whatever the count asked (shape files); the scale analysis needs built-in shapes");
  }
  return env;
}

/// The steady scenario, then removal and addition when asked.
std::vector<ModuleChange> scenarios(const ScaleOptions& o) {
  std::vector<ModuleChange> all = {{}};
  if (o.remove > 0) all.push_back({-o.remove, o.at_step});
  if (o.add > 0) all.push_back({o.add, o.at_step});
  return all;
}

void check_options(const ScaleOptions& o) {
  if (o.modules.empty()) throw Error("the scale analysis needs at least one module count");
  if (o.remove < 0 || o.add < 0) throw Error("the numbers of modules to remove and add must be >= 0");
  std::set<int> seen;
  for (const int n : o.modules) {
    if (!seen.insert(n).second) throw Error("module count " + std::to_string(n) + " is in the list twice");
    const EnvSettings env = with_modules(o.env, n);
    for (const ModuleChange& change : scenarios(o)) {
      if (change.modules != 0) check_module_change(change, env, n);
    }
  }
}

std::string scenario_name(const ModuleChange& change) {
  return change.modules == 0 ? "steady" : change_label(change);
}

/// "2 removed at step 100": a scenario in the figure's legend.
std::string scenario_title(const ModuleChange& change) {
  if (change.modules == 0) return "";
  const int k = change.modules < 0 ? -change.modules : change.modules;
  return ", " + std::to_string(k) + (change.modules < 0 ? " removed" : " added") + " at step " +
         std::to_string(change.at_step);
}

PlotSpec scale_plot(const ScaleOptions& o, const ScaleResult& r) {
  PlotSpec plot;
  plot.title = name_of(o.policy.method) + " on " + o.env.task.name + ", trained at N = " + std::to_string(o.env.task.modules) +
               " (" + count_of(o.policy.seeds.size(), "seed") + " × " +
               count_of(static_cast<std::size_t>(o.test.episodes), "episode") + ")";
  plot.y_from_zero = true;
  plot.x_label = "modules at the start of the episode (N)";
  plot.y_label = "MC: shape congruence (%)";
  const std::vector<ModuleChange> all = scenarios(o);
  for (std::size_t s = 0; s < all.size(); ++s) {
    const std::string name = scenario_name(all[s]);
    for (const bool planner : {false, true}) {
      if (planner && !o.planner.enabled) continue;
      PlotSeries series{(planner ? "planner " + o.planner.settings.planner.name : name_of(o.policy.method)) + scenario_title(all[s]),
                        planner ? SeriesStyle::points : SeriesStyle::band,
                        {}, {}, {}, {},
                        static_cast<int>(s)};  // a scenario's colour for both controllers
      for (const ScaleRow& row : r.rows) {
        if (row.scenario != name || row.planner != planner) continue;
        series.x.push_back(row.modules);
        series.y.push_back(row.summary.congruence.mean);
        series.y_err.push_back(row.summary.congruence.sem);
      }
      plot.series.push_back(series);
    }
  }
  return plot;
}

}  // namespace

ScaleResult run_scale(const ScaleOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  check_options(o);
  Experiment ex(o.out, "scale", o.invocation, stop, show_progress);
  ScaleResult result;
  if (!ex.root_only()) return ended_early<ScaleResult>(ex);  // under MPI the root does all of it
  std::vector<std::string> policies;
  const std::string planner_name = "planner:" + o.planner.settings.planner.name;
  // Finds or trains the policies, then evaluates count after count; false when stopped.
  const auto collect = [&] {
    policies = ex.method_policies(o.policy, o.env);
    if (policies.empty()) return false;
    for (const int n : o.modules) {
      const EnvSettings env = with_modules(o.env, n);
      for (const ModuleChange& change : scenarios(o)) {
        if (ex.stopped()) return false;
        const std::string name = scenario_name(change);
        ex.note("scale: " + std::to_string(n) + " modules, " + name);
        const EpisodeVariant variant{true, change};
        result.rows.push_back({n, name, name_of(o.policy.method), false,
                               ex.evaluate_policies(policies, env, o.test, "n" + std::to_string(n) + "-" + name, variant)});
        if (o.planner.enabled) {
          result.rows.push_back({n, name, planner_name, true, ex.evaluate_planner(o.planner, env, o.test.seed, variant).summary});
        }
      }
    }
    return true;
  };
  const bool collected = collect();
  result.work = ex.counts();
  if (!collected) return result;
  const nlohmann::json details = {
      {"method", name_of(o.policy.method)},
      {"policies", policies},
      {"seeds", o.policy.seeds},
      {"settings", o.env},
      {"modules", o.modules},
      {"remove", o.remove},
      {"add", o.add},
      {"at_step", o.at_step},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"planner", o.planner.enabled ? nlohmann::json{{"settings", o.planner.settings}, {"episodes", o.planner.episodes}}
                                    : nlohmann::json()}};
  ex.finish(result, "scale", scale_csv(result.rows), scale_plot(o, result), details);
  return result;
}

std::string scale_csv(const std::vector<ScaleRow>& rows) {
  std::ostringstream out;
  out << "modules,scenario,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds," << kSeedSemColumns << '\n';
  for (const ScaleRow& r : rows) {
    const MetricsSummary& s = r.summary;
    out << r.modules << ',' << r.scenario << ',' << r.controller << ',' << csv_pair(s.congruence) << ','
        << csv_pair(s.average_time) << ',' << csv_pair(s.conflict_rate) << ',' << s.episodes << ',' << s.seeds << ','
        << csv_seed_sems(s) << '\n';
  }
  return out.str();
}

}  // namespace ffr

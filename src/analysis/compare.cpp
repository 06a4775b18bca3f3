#include "analysis/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/csv_fields.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "core/text.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;

/// The manifest's list of methods.
std::vector<std::string> method_names(const std::vector<Algorithm>& methods) {
  std::vector<std::string> names;
  for (const Algorithm method : methods) names.push_back(name_of(method));
  return names;
}

/// The final-iteration statistic that says how much a method coordinates, or "" for none.
std::string coordination_stat(Algorithm method) {
  if (method == Algorithm::appo) return "alpha_abs_mean";
  if (method == Algorithm::copo) return "lcf_mean";
  return "";
}

std::optional<double> mean_final(const std::vector<std::string>& dirs, const std::string& stat) {
  if (stat.empty() || dirs.empty()) return std::nullopt;
  double sum = 0;
  for (const std::string& dir : dirs) {
    const nlohmann::json last = final_metrics_row(dir);
    if (!last.contains(stat)) return std::nullopt;  // trained before the statistic was logged
    sum += last[stat].get<double>();
  }
  return sum / static_cast<double>(dirs.size());
}

/// MC and CR bars per method, two categories per task.
PlotSpec compare_plot(const CompareOptions& o, const std::vector<CompareRow>& rows) {
  PlotSpec plot;
  plot.title = "Methods × tasks (" + count_of(o.policies.seeds.size(), "seed") + " × " +
               count_of(static_cast<std::size_t>(o.test.episodes), "test episode") + ")";
  plot.y_from_zero = true;
  plot.y_label = "MC: shape congruence (%) · CR: conflict rate (% of modules)";
  std::vector<std::string> methods;
  for (const CompareRow& r : rows) {
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  for (const EnvSettings& env : o.tasks) {
    plot.categories.push_back(env.task.name + " MC");
    plot.categories.push_back(env.task.name + " CR");
  }
  for (std::size_t m = 0; m < methods.size(); ++m) {
    PlotSeries bars{methods[m], SeriesStyle::bars, {}, {}, {}, {}, static_cast<int>(m)};
    for (std::size_t t = 0; t < o.tasks.size(); ++t) {
      for (const CompareRow& r : rows) {
        if (r.method != methods[m] || r.task != o.tasks[t].task.name) continue;
        bars.x.insert(bars.x.end(), {2.0 * static_cast<double>(t), 2.0 * static_cast<double>(t) + 1});
        bars.y.insert(bars.y.end(), {r.summary.congruence.mean, r.summary.conflict_rate.mean});
        bars.y_err.insert(bars.y_err.end(), {r.summary.congruence.sem, r.summary.conflict_rate.sem});
      }
    }
    plot.series.push_back(bars);
  }
  return plot;
}

nlohmann::json row_json(const CompareRow& r) {
  nlohmann::json j = {{"task", r.task}, {"method", r.method}, {"summary", summary_to_json(r.summary)}};
  if (r.coordination) j["coordination"] = *r.coordination;
  if (r.planner) {
    j["planning_cpu_seconds"] = r.planner->planning_cpu_seconds;
    j["makespan"] = r.planner->makespan;
    j["solved"] = r.planner->solved;
  }
  return j;
}

}  // namespace

CompareResult run_compare(const CompareOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  if (o.tasks.empty()) throw Error("the comparison needs at least one task");
  if (o.policies.seeds.empty() && !o.methods.empty()) throw Error("the comparison needs at least one policy seed");
  const auto source = [&](Algorithm method, std::vector<std::uint64_t> seeds) {
    PolicySource s = o.policies;
    s.method = method;
    s.seeds = std::move(seeds);
    return s;
  };
  std::vector<std::string> missing;
  for (const EnvSettings& env : o.tasks) {
    for (const Algorithm method : o.methods) {
      RunSettings check{env, o.policies.learn};
      check.learn.algo = method;
      validate(check.learn);
      for (const std::string& name : missing_policies(source(method, o.policies.seeds), env)) missing.push_back(name);
    }
  }
  if (!missing.empty() && !o.policies.train_missing) {
    throw Error("no trained policy for " + joined(missing) + " in " + o.policies.policies +
                " (train them with ffr train, or pass --train-missing)");
  }
  Experiment ex(o.out, "compare", o.invocation, stop, show_progress);
  // The policies of `method` with these seeds on task `env`, trained where missing and
  // evaluated; nullopt when stopped.
  const auto policy_row = [&](const EnvSettings& env, Algorithm method,
                              std::vector<std::uint64_t> seeds) -> std::optional<CompareRow> {
    const std::vector<std::string> dirs = ex.method_policies(source(method, std::move(seeds)), env);
    if (dirs.empty()) return std::nullopt;
    for (const std::string& dir : dirs) check_trained_in(dir, env);
    return CompareRow{env.task.name, name_of(method), ex.evaluate_policies(dirs, env, o.test, "compare"),
                      mean_final(dirs, coordination_stat(method)), std::nullopt};
  };
  const auto greedy_row = [&](const EnvSettings& env) {
    return CompareRow{env.task.name, "greedy", ex.evaluate_controller("greedy", env, o.test), std::nullopt, std::nullopt};
  };
  const auto planner_row = [&](const EnvSettings& env) {
    const PlannerEvaluation p = ex.evaluate_planner(o.planner, env, o.test.seed);
    return CompareRow{env.task.name, "planner:" + o.planner.settings.planner.name, p.summary, std::nullopt, p};
  };
  // MPI items: each (task, method, seed) policy, then each task's references.
  const std::size_t per_task = o.methods.size() * o.policies.seeds.size();
  const std::size_t policy_items = o.tasks.size() * per_task;
  const bool shared = ex.share(policy_items + o.tasks.size(), [&](std::size_t k) {
    if (k >= policy_items) {
      const EnvSettings& env = o.tasks[k - policy_items];
      if (o.greedy) greedy_row(env);
      if (o.planner.enabled) planner_row(env);
      return true;
    }
    const std::size_t in_task = k % per_task;
    return policy_row(o.tasks[k / per_task], o.methods[in_task / o.policies.seeds.size()],
                      {o.policies.seeds[in_task % o.policies.seeds.size()]})
        .has_value();
  });
  if (!shared) return ended_early<CompareResult>(ex);
  CompareResult result;
  for (const EnvSettings& env : o.tasks) {
    for (const Algorithm method : o.methods) {
      std::optional<CompareRow> row = policy_row(env, method, o.policies.seeds);
      if (!row) {
        result.work = ex.counts();
        return result;
      }
      result.rows.push_back(*row);
    }
    if (o.greedy) result.rows.push_back(greedy_row(env));
    if (o.planner.enabled) result.rows.push_back(planner_row(env));
  }
  nlohmann::json rows = nlohmann::json::array(), tasks = nlohmann::json::array();
  for (const CompareRow& r : result.rows) rows.push_back(row_json(r));
  for (const EnvSettings& env : o.tasks) tasks.push_back(env);
  const nlohmann::json details = {
      {"tasks", tasks},
      {"methods", method_names(o.methods)},
      {"policies", o.policies.policies},
      {"seeds", o.policies.seeds},
      {"learn", run_settings_to_json({o.tasks.front(), o.policies.learn}).at("learn")},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"greedy", o.greedy},
      {"planner", o.planner.enabled ? nlohmann::json{{"settings", o.planner.settings}, {"episodes", o.planner.episodes}}
                                    : nlohmann::json()},
      {"rows", rows}};
  write_file_atomic((fs::path(o.out) / "table.md").string(), compare_markdown(result.rows));
  ex.finish(result, "table", compare_csv(result.rows), compare_plot(o, result.rows), details);
  return result;
}

std::string compare_markdown(const std::vector<CompareRow>& rows) {
  std::ostringstream out;
  out << "| task | method | MC (%) | AT (s) | CR (%) | episodes | seeds | final \\|α\\| or LCF | planning CPU (s) | "
         "makespan (s) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const CompareRow& r : rows) {
    const MetricsSummary& s = r.summary;
    char coordination[32] = "—";
    if (r.coordination) std::snprintf(coordination, sizeof coordination, "%.3f", *r.coordination);
    char plan[96] = "| — | — |";
    if (r.planner) std::snprintf(plan, sizeof plan, "| %.2f | %.2f |", r.planner->planning_cpu_seconds, r.planner->makespan);
    std::snprintf(line, sizeof line, "| %s | %s | %.1f ± %.1f | %.2f ± %.2f | %.1f ± %.1f | %d | %d | %s %s\n",
                  r.task.c_str(), r.method.c_str(), s.congruence.mean, s.congruence.sem, s.average_time.mean,
                  s.average_time.sem, s.conflict_rate.mean, s.conflict_rate.sem, s.episodes, s.seeds, coordination, plan);
    out << line;
  }
  return out.str();
}

std::string compare_csv(const std::vector<CompareRow>& rows) {
  std::ostringstream out;
  out << "task,method,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,coordination,planning_cpu_seconds,makespan,solved,"
      << kSeedSemColumns << '\n';
  for (const CompareRow& r : rows) {
    const MetricsSummary& s = r.summary;
    out << r.task << ',' << r.method << ',' << csv_pair(s.congruence) << ',' << csv_pair(s.average_time) << ','
        << csv_pair(s.conflict_rate) << ',' << s.episodes << ',' << s.seeds << ',';
    if (r.coordination) out << *r.coordination;
    out << ',';
    if (r.planner) out << r.planner->planning_cpu_seconds << ',' << r.planner->makespan << ',' << r.planner->solved;
    else out << ",,";
    out << ',' << csv_seed_sems(s) << '\n';
  }
  return out.str();
}

}  // namespace ffr

#include "analysis/generalize.hpp"

#include <sstream>
#include <utility>

#include "analysis/csv_fields.hpp"
#include "core/error.hpp"

namespace ffr {
namespace {

/// Policies run only with the number of modules they were trained for: checked before any work.
void check_module_counts(const GeneralizeOptions& o) {
  const int modules = make_task(o.train.task, o.train.world.radius).size();
  for (const EnvSettings& test : o.tests) {
    const Task task = make_task(test.task, test.world.radius);
    if (task.size() != modules) {
      throw Error("generalisation needs the training task's number of modules: " + o.train.task.name + " has " +
                  std::to_string(modules) + " but test task " + task.name + " has " + std::to_string(task.size()) +
                  " (give both the same --modules)");
    }
  }
}

PlotSpec generalize_plot(const GeneralizeOptions& o, const GeneralizeResult& r) {
  PlotSpec plot;
  plot.title = name_of(o.policy.method) + " trained on " + o.train.task.name + ", tested on other tasks (" +
               count_of(o.policy.seeds.size(), "seed") + " × " +
               count_of(static_cast<std::size_t>(o.test.episodes), "episode") + ")";
  plot.y_from_zero = true;
  plot.x_label = "test task";
  plot.y_label = "MC: shape congruence (%) · CR: conflict rate (% of modules)";
  // Policy bars in the MC and CR colours of the other figures, the planner's in lighter ones.
  PlotSeries mc{name_of(o.policy.method) + " MC", SeriesStyle::bars, {}, {}, {}, {}, 0};
  PlotSeries cr{name_of(o.policy.method) + " CR", SeriesStyle::bars, {}, {}, {}, {}, 1};
  PlotSeries planner_mc{"planner MC", SeriesStyle::bars, {}, {}, {}, {}, 5};
  PlotSeries planner_cr{"planner CR", SeriesStyle::bars, {}, {}, {}, {}, 4};
  for (const GeneralizeRow& row : r.rows) {
    const bool planner = row.planner;
    if (!planner) plot.categories.push_back(row.on_task ? row.task + " (trained on)" : row.task);
    const double x = static_cast<double>(plot.categories.size() - 1);
    PlotSeries& m = planner ? planner_mc : mc;
    PlotSeries& c = planner ? planner_cr : cr;
    m.x.push_back(x);
    m.y.push_back(row.summary.congruence.mean);
    m.y_err.push_back(row.summary.congruence.sem);
    c.x.push_back(x);
    c.y.push_back(row.summary.conflict_rate.mean);
    c.y_err.push_back(row.summary.conflict_rate.sem);
  }
  plot.series = {mc, cr};
  if (o.planner.enabled) {
    plot.series.push_back(planner_mc);
    plot.series.push_back(planner_cr);
  }
  return plot;
}

}  // namespace

GeneralizeResult run_generalize(const GeneralizeOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  check_module_counts(o);
  Experiment ex(o.out, "generalize", o.invocation, stop, show_progress);
  GeneralizeResult result;
  if (!ex.root_only()) return ended_early<GeneralizeResult>(ex);  // under MPI the root does all of it
  const std::string train_name = make_task(o.train.task, o.train.world.radius).name;
  std::vector<std::pair<std::string, EnvSettings>> tasks = {{train_name, o.train}};
  for (const EnvSettings& test : o.tests) {
    const std::string name = make_task(test.task, test.world.radius).name;
    if (name != train_name) tasks.emplace_back(name, test);
  }
  std::vector<std::string> policies;
  // Finds or trains the policies, then evaluates task after task; false when stopped.
  const auto collect = [&] {
    policies = ex.method_policies(o.policy, o.train);
    if (policies.empty()) return false;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      if (ex.stopped()) return false;
      const auto& [name, env] = tasks[t];
      ex.note("generalize: task " + std::to_string(t + 1) + "/" + std::to_string(tasks.size()) + " " + name);
      result.rows.push_back(
          {name, t == 0, name_of(o.policy.method), false, ex.evaluate_policies(policies, env, o.test, "on-" + name)});
      if (o.planner.enabled) {
        result.rows.push_back(
            {name, t == 0, "planner:" + o.planner.settings.planner.name, true,
             ex.evaluate_planner(o.planner, env, o.test.seed).summary});
      }
    }
    return true;
  };
  const bool collected = collect();
  result.work = ex.counts();
  if (!collected) return result;
  nlohmann::json tasks_json = nlohmann::json::array();
  for (const auto& [name, env] : tasks) tasks_json.push_back({{"task", name}, {"settings", env}});
  const nlohmann::json details = {
      {"method", name_of(o.policy.method)},
      {"policies", policies},
      {"seeds", o.policy.seeds},
      {"train", {{"task", train_name}, {"settings", o.train}}},
      {"tasks", tasks_json},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"planner", o.planner.enabled ? nlohmann::json{{"settings", o.planner.settings}, {"episodes", o.planner.episodes}}
                                    : nlohmann::json()}};
  ex.finish(result, "generalize", generalize_csv(train_name, result.rows), generalize_plot(o, result), details);
  return result;
}

std::string generalize_csv(const std::string& train_task, const std::vector<GeneralizeRow>& rows) {
  std::ostringstream out;
  out << "train_task,test_task,on_task,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,"
         "MC_seed_sem,CR_seed_sem\n";
  for (const GeneralizeRow& r : rows) {
    const MetricsSummary& s = r.summary;
    out << train_task << ',' << r.task << ',' << (r.on_task ? 1 : 0) << ',' << r.controller << ','
        << csv_pair(s.congruence) << ',' << csv_pair(s.average_time) << ',' << csv_pair(s.conflict_rate) << ','
        << s.episodes << ',' << s.seeds << ',' << csv_seed_sems(s) << '\n';
  }
  return out.str();
}

}  // namespace ffr

#include "analysis/generalize.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <utility>

#include "analysis/csv_fields.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "learn/policy.hpp"

namespace ffr {
namespace fs = std::filesystem;
namespace {

/// Policies run only with the number of modules they were trained for: checked before any work.
void check_module_counts(const GeneralizeOptions& o) {
  const int modules = make_task(o.train.task, o.train.world.radius).size();
  for (const TestSet& set : o.tests) {
    for (const EnvSettings& test : set.envs) {
      const Task task = make_task(test.task, test.world.radius);
      if (task.size() != modules) {
        throw Error("generalisation needs the training task's number of modules: " + o.train.task.name + " has " +
                    std::to_string(modules) + " but test task " + task.name + " has " + std::to_string(task.size()) +
                    " (give both the same --modules, or test a given --policy)");
      }
    }
  }
}

/// "r2a N=20": a test set's name in the figure and in progress lines.
std::string set_label(const GeneralizeRow& row) {
  return row.task + " N=" + row.modules + (row.on_task ? " (trained on)" : "");
}

PlotSpec generalize_plot(const GeneralizeOptions& o, const GeneralizeResult& r, const std::string& controller) {
  PlotSpec plot;
  plot.title = o.given.empty() ? controller + " trained on " + r.train_task + ", tested on other tasks (" +
                                     count_of(o.policy.seeds.size(), "seed") + " × " +
                                     count_of(static_cast<std::size_t>(o.test.episodes), "episode") + ")"
                               : count_of(o.given.size(), "run") + " trained on " + r.train_task +
                                     ", beside greedy (" + count_of(static_cast<std::size_t>(o.test.episodes), "episode") +
                                     " per task and pair)";
  plot.y_from_zero = true;
  plot.x_label = "test task";
  plot.y_label = "MC: shape congruence (%) · CR: conflict rate (% of modules)";
  const std::string reference = o.given.empty() ? "planner" : "greedy";
  // Policy bars in the MC and CR colours of the other figures, the reference's in lighter ones.
  PlotSeries mc{controller + " MC", SeriesStyle::bars, {}, {}, {}, {}, 0};
  PlotSeries cr{controller + " CR", SeriesStyle::bars, {}, {}, {}, {}, 1};
  PlotSeries reference_mc{reference + " MC", SeriesStyle::bars, {}, {}, {}, {}, 5};
  PlotSeries reference_cr{reference + " CR", SeriesStyle::bars, {}, {}, {}, {}, 4};
  for (const GeneralizeRow& row : r.rows) {
    if (!row.reference) plot.categories.push_back(set_label(row));
    const double x = static_cast<double>(plot.categories.size() - 1);
    PlotSeries& m = row.reference ? reference_mc : mc;
    PlotSeries& c = row.reference ? reference_cr : cr;
    m.x.push_back(x);
    m.y.push_back(row.summary.congruence.mean);
    m.y_err.push_back(row.summary.congruence.sem);
    c.x.push_back(x);
    c.y.push_back(row.summary.conflict_rate.mean);
    c.y_err.push_back(row.summary.conflict_rate.sem);
  }
  plot.series = {mc, cr};
  if (!reference_mc.x.empty()) {
    plot.series.push_back(reference_mc);
    plot.series.push_back(reference_cr);
  }
  return plot;
}

/// The episodes that `episodes_on(env)` gives on every environment of `set`, pooled.
template <class EpisodesOn>
std::vector<EpisodeMetrics> pooled_over(const TestSet& set, EpisodesOn episodes_on) {
  std::vector<EpisodeMetrics> pooled;
  for (const EnvSettings& env : set.envs) {
    const std::vector<EpisodeMetrics> more = episodes_on(env);
    pooled.insert(pooled.end(), more.begin(), more.end());
  }
  return pooled;
}

/// The policies' test episodes on every environment of `set`, pooled per policy and then
/// over the policies; each policy's episodes of one environment are cached in
/// <out>/evaluations/<policy folder>-<task>-n<modules>.json.
MetricsSummary evaluate_set(Experiment& ex, const std::vector<std::string>& policies, const TestSet& set,
                            const TestEpisodes& test, const EpisodeVariant& variant) {
  std::vector<std::vector<EpisodeMetrics>> per_policy;
  for (const std::string& dir : policies) {
    per_policy.push_back(pooled_over(set, [&](const EnvSettings& env) {
      const Task task = make_task(env.task, env.world.radius);
      const std::string label = fs::path(dir).filename().string() + "-" + task.name + "-n" + std::to_string(task.size());
      return ex.evaluate_policy(dir, env, test, ex.evaluation_file(label), variant);
    }));
  }
  return summarize_seeds(per_policy);
}

/// Greedy's test episodes on every environment of `set`, pooled.
MetricsSummary greedy_on_set(Experiment& ex, const TestSet& set, const TestEpisodes& test) {
  return summarize(pooled_over(set, [&](const EnvSettings& env) { return ex.controller_episodes("greedy", env, test); }), 1);
}

/// The training task's name and N as its policies' settings give them.
std::pair<std::string, int> trained_on(const std::string& dir) {
  const nlohmann::json env = PolicyController(checkpoint_path(dir), true, 0).settings().env;
  return {env.at("task").at("name").get<std::string>(), env.at("task").at("modules").get<int>()};
}

}  // namespace

TestSet single_test_set(const EnvSettings& env) {
  const Task task = make_task(env.task, env.world.radius);
  return {task.name, std::to_string(task.size()), {env}};
}

std::vector<TestSet> holdout_test_sets(const EnvSettings& base, const std::string& folder) {
  const std::string manifest = (fs::path(folder) / "holdout.json").string();
  std::map<int, TestSet> by_modules;
  TestSet all{"holdout", "", {}};
  try {
    const nlohmann::json pairs = read_json(manifest).at("pairs");
    for (const nlohmann::json& pair : pairs) {
      EnvSettings env = base;
      env.task.name = "custom";
      env.task.start = (fs::path(folder) / pair.at("start").at("file").get<std::string>()).string();
      env.task.target = (fs::path(folder) / pair.at("target").at("file").get<std::string>()).string();
      const int modules = pair.at("modules").get<int>();
      env.task.modules = modules;
      TestSet& set = by_modules.try_emplace(modules, TestSet{"holdout", std::to_string(modules), {}}).first->second;
      set.envs.push_back(env);
      all.envs.push_back(env);
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error("held-out benchmark " + manifest + " is malformed: " + e.what());
  }
  if (all.envs.empty()) throw Error("held-out benchmark " + manifest + " lists no pairs");
  std::vector<TestSet> sets;
  for (auto& [modules, set] : by_modules) sets.push_back(std::move(set));
  all.modules = sets.size() == 1 ? sets.front().modules : sets.front().modules + "-" + sets.back().modules;
  sets.push_back(std::move(all));
  return sets;
}

GeneralizeResult run_generalize(const GeneralizeOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  const bool given = !o.given.empty();
  if (!given) check_module_counts(o);
  Experiment ex(o.out, "generalize", o.invocation, stop, show_progress);
  GeneralizeResult result;
  if (!ex.root_only()) return ended_early<GeneralizeResult>(ex);  // under MPI the root does all of it
  TestSet trained;
  std::vector<TestSet> sets;
  if (given) {
    const auto [task, modules] = trained_on(o.given.front());
    result.train_task = task;
    trained = {task, std::to_string(modules), {}};
    sets = o.tests;
  } else {
    trained = single_test_set(o.train);
    result.train_task = trained.task;
    sets = {trained};
    for (const TestSet& set : o.tests) {
      if (set.task != trained.task || set.modules != trained.modules) sets.push_back(set);
    }
  }
  const std::string controller = given ? "policy" : name_of(o.policy.method);
  const EpisodeVariant variant{given, {}};
  std::vector<std::string> policies;
  // Finds or trains the policies, then evaluates set after set; false when stopped.
  const auto collect = [&] {
    if (given) {
      for (const std::string& dir : o.given) ex.use_policy(dir);
      policies = o.given;
    } else {
      policies = ex.method_policies(o.policy, o.train);
    }
    if (policies.empty()) return false;
    for (std::size_t t = 0; t < sets.size(); ++t) {
      if (ex.stopped()) return false;
      const TestSet& set = sets[t];
      const bool on_task = set.task == trained.task && set.modules == trained.modules;
      ex.note("generalize: task " + std::to_string(t + 1) + "/" + std::to_string(sets.size()) + " " + set.task +
              " N=" + set.modules);
      result.rows.push_back({set.task, set.modules, on_task, controller, false, evaluate_set(ex, policies, set, o.test, variant)});
      if (given) {
        result.rows.push_back({set.task, set.modules, on_task, "greedy", true, greedy_on_set(ex, set, o.test)});
      } else if (o.planner.enabled) {
        result.rows.push_back({set.task, set.modules, on_task, "planner:" + o.planner.settings.planner.name, true,
                               ex.evaluate_planner(o.planner, set.envs.front(), o.test.seed).summary});
      }
    }
    return true;
  };
  const bool collected = collect();
  result.work = ex.counts();
  if (!collected) return result;
  nlohmann::json tasks_json = nlohmann::json::array();
  for (const TestSet& set : sets) {
    nlohmann::json envs = nlohmann::json::array();
    for (const EnvSettings& env : set.envs) envs.push_back(env);
    tasks_json.push_back({{"task", set.task}, {"modules", set.modules}, {"settings", envs}});
  }
  const nlohmann::json details = {
      {"method", controller},
      {"policies", policies},
      {"seeds", given ? nlohmann::json() : nlohmann::json(o.policy.seeds)},
      {"train", given ? nlohmann::json{{"task", trained.task}, {"modules", trained.modules}}
                      : nlohmann::json{{"task", trained.task}, {"settings", o.train}}},
      {"tasks", tasks_json},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"reference", given ? nlohmann::json("greedy")
                          : o.planner.enabled
                                ? nlohmann::json{{"settings", o.planner.settings}, {"episodes", o.planner.episodes}}
                                : nlohmann::json()}};
  ex.finish(result, "generalize", generalize_csv(result), generalize_plot(o, result, controller), details);
  return result;
}

std::string generalize_csv(const GeneralizeResult& result) {
  std::ostringstream out;
  out << "train_task,test_task,modules,on_task,controller,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,"
      << kSeedSemColumns << '\n';
  for (const GeneralizeRow& r : result.rows) {
    const MetricsSummary& s = r.summary;
    out << result.train_task << ',' << r.task << ',' << r.modules << ',' << (r.on_task ? 1 : 0) << ',' << r.controller
        << ',' << csv_pair(s.congruence) << ',' << csv_pair(s.average_time) << ',' << csv_pair(s.conflict_rate) << ','
        << s.episodes << ',' << s.seeds << ',' << csv_seed_sems(s) << '\n';
  }
  return out.str();
}

}  // namespace ffr

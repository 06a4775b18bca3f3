#include "analysis/schelling.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <sstream>
#include <utility>

#include "analysis/csv_fields.hpp"
#include "analysis/planning_controller.hpp"
#include "env/env.hpp"
#include "plan/execution.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "learn/policy.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;

/// Every module's return, the sum over the episode's steps of its R_i,t (1).
std::vector<double> episode_returns(Env& env, Controller& controller, std::uint64_t seed) {
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize);
  std::vector<double> returns(static_cast<std::size_t>(env.size()), 0.0);
  EpisodeHooks hooks;
  hooks.after_step = [&](const Env& e) {
    for (std::size_t i = 0; i < returns.size(); ++i) returns[i] += e.rewards()[i];
  };
  run_episode(env, controller, seed, actions, hooks);
  return returns;
}

/// The focal module's returns in every test episode with k cooperators among the others,
/// each episode seed played with the focal module cooperating and defecting.
nlohmann::json play_cell(MixedPopulationController& mixed, Env& env, int k, const TestEpisodes& test,
                         bool show_progress) {
  nlohmann::json cooperate = nlohmann::json::array(), defect = nlohmann::json::array();
  Progress progress("schelling k=" + std::to_string(k), test.episodes, "episodes");
  for (int e = 0; e < test.episodes; ++e) {
    const std::uint64_t seed = episode_seed(test.seed, 0, static_cast<std::uint64_t>(e));
    for (const bool focal_cooperates : {true, false}) {
      const RoleDraw roles = draw_roles(env.size(), k, focal_cooperates, seed);
      mixed.set_roles(roles.cooperates);
      const double payoff = episode_returns(env, mixed, seed)[static_cast<std::size_t>(roles.focal)];
      (focal_cooperates ? cooperate : defect).push_back(payoff);
    }
    if (show_progress) progress.update(e + 1);
  }
  if (show_progress) progress.finish(test.episodes);
  return {{"cooperate", cooperate}, {"defect", defect}};
}

/// Per planned episode, the mean return over the modules (with the planner's longer T_max).
nlohmann::json planner_payoffs(const PlannerReference& planner, std::shared_ptr<const Task> task,
                               const EnvSettings& settings, std::uint64_t seed) {
  Env env(std::move(task), planner_episode_settings(settings));
  PlanningController controller(planner.settings);
  nlohmann::json payoffs = nlohmann::json::array();
  for (int e = 0; e < planner.episodes; ++e) {
    const std::vector<double> r = episode_returns(env, controller, episode_seed(seed, 0, static_cast<std::uint64_t>(e)));
    payoffs.push_back(std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size()));
  }
  return payoffs;
}

MeanSem mean_sem_of(const nlohmann::json& values) { return mean_sem(values.get<std::vector<double>>()); }

/// One payoff's values, one list per policy seed, pooled.
PooledPayoff pool_seeds(const std::vector<std::vector<double>>& per_seed) {
  std::vector<double> all, seed_means;
  for (const std::vector<double>& values : per_seed) {
    all.insert(all.end(), values.begin(), values.end());
    seed_means.push_back(mean_sem(values).mean);
  }
  return {mean_sem(all), seed_sem(seed_means), static_cast<int>(per_seed.size())};
}

/// The row of one k from each seed's cell, in seed order.
SchellingRow pool_cells(int k, const std::vector<nlohmann::json>& cells) {
  std::vector<std::vector<double>> cooperate, defect, gain;
  for (const nlohmann::json& cell : cells) {
    cooperate.push_back(cell.at("cooperate").get<std::vector<double>>());
    defect.push_back(cell.at("defect").get<std::vector<double>>());
    gain.emplace_back();
    for (std::size_t e = 0; e < cooperate.back().size(); ++e) gain.back().push_back(defect.back()[e] - cooperate.back()[e]);
  }
  return {k, pool_seeds(cooperate), pool_seeds(defect), pool_seeds(gain)};
}

/// The error a point is drawn with: the seed SEM when there are seeds to compare, else the episode SEM.
double plotted_error(const PooledPayoff& p) { return std::isnan(p.seed_sem) ? p.episodes.sem : p.seed_sem; }

PlotSpec schelling_plot(const SchellingOptions& o, const SchellingResult& r, int modules) {
  PlotSpec plot;
  const std::string seeds = o.seeds.size() > 1 ? count_of(o.seeds.size(), "policy seed") + " (band: seed SEM), " : "";
  plot.title = "Schelling diagram on " + o.base.env.task.name + " (N = " + std::to_string(modules) + ", " + seeds +
               count_of(static_cast<std::size_t>(o.test.episodes), "episode") + " per point, random roles)";
  plot.x_label = "k: cooperators (α = +1) among the other " + std::to_string(modules - 1) + " modules";
  plot.y_label = "focal module's return Σ_t R_i,t (reward units per episode)";
  PlotSeries cooperate{"focal module cooperates (α = +1)", SeriesStyle::band, {}, {}, {}, {}, 2};
  PlotSeries defect{"focal module defects (α = −1)", SeriesStyle::band, {}, {}, {}, {}, 1};
  // The paired gain shows a gap that the two curves' overlapping bands hide.
  PlotSeries gain{"its gain from defecting (defect − cooperate, paired by episode)", SeriesStyle::band, {}, {}, {}, {}, 3};
  for (const SchellingRow& row : r.rows) {
    for (auto [series, payoff] : {std::pair{&cooperate, &row.cooperate}, std::pair{&defect, &row.defect},
                                  std::pair{&gain, &row.defect_gain}}) {
      series->x.push_back(row.cooperators);
      series->y.push_back(payoff->episodes.mean);
      series->y_err.push_back(plotted_error(*payoff));
    }
  }
  plot.series = {cooperate, defect, gain};
  if (r.planner) {
    plot.references.push_back({"planner " + o.planner.settings.planner.name + " (mean return of a module)",
                               r.planner->mean, 6, 3});
  }
  return plot;
}

}  // namespace

RoleDraw draw_roles(int modules, int cooperators, bool focal_cooperates, std::uint64_t seed) {
  if (cooperators < 0 || cooperators >= modules) {
    throw Error(std::to_string(cooperators) + " cooperators do not fit among the " + std::to_string(modules - 1) +
                " modules beside the focal one");
  }
  // After a shuffle the first module is the focal one and the next k cooperate.
  Rng rng(mix_seed(seed ^ 0x5c4e11ULL));
  std::vector<int> order(static_cast<std::size_t>(modules));
  std::iota(order.begin(), order.end(), 0);
  shuffle(order, rng);
  RoleDraw roles{order[0], std::vector<bool>(static_cast<std::size_t>(modules), false)};
  roles.cooperates[static_cast<std::size_t>(roles.focal)] = focal_cooperates;
  for (int c = 1; c <= cooperators; ++c) roles.cooperates[static_cast<std::size_t>(order[static_cast<std::size_t>(c)])] = true;
  return roles;
}

MixedPopulationController::MixedPopulationController(std::unique_ptr<Controller> cooperator,
                                                     std::unique_ptr<Controller> defector)
    : cooperator_(std::move(cooperator)), defector_(std::move(defector)) {}

void MixedPopulationController::set_roles(std::vector<bool> cooperates) { cooperates_ = std::move(cooperates); }

void MixedPopulationController::begin_episode(Env& env, std::uint64_t seed) {
  if (static_cast<int>(cooperates_.size()) != env.size()) {
    throw Error("the mixed population has roles for " + std::to_string(cooperates_.size()) + " modules but the task has " +
                std::to_string(env.size()));
  }
  cooperator_->begin_episode(env, seed);
  defector_->begin_episode(env, seed);
  coordination_.resize(cooperates_.size());
  for (std::size_t i = 0; i < cooperates_.size(); ++i) coordination_[i] = cooperates_[i] ? 1.0f : -1.0f;
  env.set_coordination(coordination_);
}

void MixedPopulationController::act(const Env& env, std::span<float> actions) {
  defector_actions_.resize(actions.size());
  cooperator_->act(env, actions);
  defector_->act(env, defector_actions_);
  constexpr std::size_t width = Env::kActionSize;
  for (std::size_t i = 0; i < cooperates_.size(); ++i) {
    if (cooperates_[i]) continue;
    std::copy_n(defector_actions_.begin() + static_cast<std::ptrdiff_t>(i * width), width, actions.begin() + static_cast<std::ptrdiff_t>(i * width));
  }
}

SchellingResult run_schelling(const SchellingOptions& o, const std::atomic<bool>& stop, bool show_progress) {
  if (o.seeds.empty()) throw Error("the Schelling diagram needs at least one policy seed");
  for (auto seed = o.seeds.begin(); seed != o.seeds.end(); ++seed) {
    if (std::find(o.seeds.begin(), seed, *seed) != seed) {
      throw Error("policy seed " + std::to_string(*seed) + " is given twice: each seed's pair is pooled once");
    }
  }
  Experiment ex(o.out, "schelling", o.invocation, stop, show_progress);
  SchellingResult result;
  const EnvSettings& env_settings = o.base.env;
  auto task = std::make_shared<const Task>(make_task(env_settings.task, env_settings.world.radius));
  Env env(task, env_settings);
  const std::string runs = (fs::path(o.out) / "runs").string();
  std::vector<RunRequest> pairs;  // per seed: the cooperator, then the defector
  for (const std::uint64_t seed : o.seeds) {
    pairs.push_back(fixed_alpha_run(o.base, 1, runs, seed));
    pairs.push_back(fixed_alpha_run(o.base, -1, runs, seed));
  }
  // Under MPI the trainings are shared; policies taken --from leave the ranks nothing to share.
  if (!ex.share(o.from.empty() ? pairs.size() : 0, [&](std::size_t i) { return ex.ensure_trained(pairs[i]); })) {
    return ended_early<SchellingResult>(ex);
  }
  nlohmann::json policies = nlohmann::json::array();
  std::vector<std::vector<nlohmann::json>> cells(static_cast<std::size_t>(task->size()));  // per k, per seed
  // Trains or finds one seed's two policies, then plays k = 0..N-1; false when stopped.
  const auto collect = [&](std::size_t s) {
    const std::uint64_t seed = o.seeds[s];
    std::string cooperator = pairs[2 * s].dir, defector = pairs[2 * s + 1].dir;
    if (o.from.empty()) {
      for (const RunRequest* run : {&pairs[2 * s], &pairs[2 * s + 1]}) {
        if (ex.stopped() || !ex.ensure_trained(*run)) return false;
      }
    } else {
      cooperator = policy_dir(o.from, fixed_alpha_method(1), task->name, seed);
      defector = policy_dir(o.from, fixed_alpha_method(-1), task->name, seed);
      ex.use_policy(cooperator);
      ex.use_policy(defector);
    }
    policies.push_back({{"seed", seed}, {"cooperator", cooperator}, {"defector", defector}});
    std::unique_ptr<PolicyController> c = load_policy(cooperator, env_settings), d = load_policy(defector, env_settings);
    nlohmann::json key = {{"cooperator", policy_key(*c)}, {"defector", policy_key(*d)}, {"env", env_settings},
                          {"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}};
    MixedPopulationController mixed(std::move(c), std::move(d));
    const fs::path seed_cells = fs::path(o.out) / "cells" / ("s" + std::to_string(seed));
    for (int k = 0; k < task->size(); ++k) {
      if (ex.stopped()) return false;
      key["cooperators"] = k;
      cells[static_cast<std::size_t>(k)].push_back(
          ex.cached((seed_cells / ("k" + std::to_string(k) + ".json")).string(), key, [&] {
            ex.note("schelling: seed " + std::to_string(seed) + ", k = " + std::to_string(k) + " of 0.." +
                    std::to_string(task->size() - 1));
            return play_cell(mixed, env, k, o.test, show_progress);
          }));
    }
    return true;
  };
  for (std::size_t s = 0; s < o.seeds.size(); ++s) {
    if (!collect(s)) {
      result.work = ex.counts();
      return result;
    }
  }
  for (int k = 0; k < task->size(); ++k) result.rows.push_back(pool_cells(k, cells[static_cast<std::size_t>(k)]));
  if (o.planner.enabled) {
    const nlohmann::json key = {{"planner", o.planner.settings}, {"env", env_settings}, {"episodes", o.planner.episodes},
                                {"seed", o.test.seed}, {"payoff", "mean module return"}};
    result.planner = mean_sem_of(ex.cached((fs::path(o.out) / "evaluations" / "planner-returns.json").string(), key,
                                           [&] { return planner_payoffs(o.planner, task, env_settings, o.test.seed); }));
  }
  const nlohmann::json details = {
      {"settings", run_settings_to_json(o.base)},
      {"seeds", o.seeds},
      {"policies", policies},
      {"test", {{"episodes", o.test.episodes}, {"seed", o.test.seed}, {"deterministic", true}}},
      {"payoff", "the focal module's return: sum over the episode of R_i,t (SPEC §4)"},
      {"defect_gain", "defect - cooperate, paired by episode seed; seed SEMs over the policy seeds' own means"},
      {"roles", "per episode seed: a uniformly random focal module and k uniformly random cooperators among the others"},
      {"planner", result.planner ? nlohmann::json{{"settings", o.planner.settings},
                                                  {"episodes", o.planner.episodes},
                                                  {"mean_return", result.planner->mean},
                                                  {"sem", result.planner->sem}}
                                 : nlohmann::json()}};
  ex.finish(result, "schelling", schelling_csv(result.rows), schelling_plot(o, result, task->size()), details);
  return result;
}

std::string schelling_csv(const std::vector<SchellingRow>& rows) {
  std::ostringstream out;
  out << "k,cooperate_mean,cooperate_sem,defect_mean,defect_sem,defect_gain_mean,defect_gain_sem,"
         "cooperate_seed_sem,defect_seed_sem,defect_gain_seed_sem,episodes,seeds\n";
  for (const SchellingRow& r : rows) {
    out << r.cooperators << ',' << csv_pair(r.cooperate.episodes) << ',' << csv_pair(r.defect.episodes) << ','
        << csv_pair(r.defect_gain.episodes) << ',' << csv_seed_sem(r.cooperate.seed_sem) << ','
        << csv_seed_sem(r.defect.seed_sem) << ',' << csv_seed_sem(r.defect_gain.seed_sem) << ','
        << r.cooperate.episodes.n << ',' << r.cooperate.seeds << '\n';
  }
  return out.str();
}

}  // namespace ffr

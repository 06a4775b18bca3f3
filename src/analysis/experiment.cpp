#include "analysis/experiment.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "analysis/planning_controller.hpp"
#include "analysis/process_group.hpp"
#include "analysis/training_run.hpp"
#include "plan/execution.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "core/progress.hpp"
#include "core/run_info.hpp"
#include "core/text.hpp"
#include "learn/checkpoint.hpp"
#include "learn/policy.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;

nlohmann::json metrics_to_json(const std::vector<EpisodeMetrics>& episodes) {
  nlohmann::json all = nlohmann::json::array();
  for (const EpisodeMetrics& m : episodes) all.push_back(m);
  return all;
}

std::vector<EpisodeMetrics> metrics_from_json(const nlohmann::json& all) {
  std::vector<EpisodeMetrics> episodes;
  for (const nlohmann::json& j : all) {
    episodes.push_back({j.at("congruence").get<double>(), j.at("geometric").get<double>(),
                        j.at("topological").get<double>(), j.at("average_time").get<double>(),
                        j.at("conflict_rate").get<double>(), j.at("completed").get<int>(), j.at("conflicts").get<int>(),
                        j.at("steps").get<int>(), j.at("terminated").get<bool>()});
  }
  return episodes;
}

/// `name` with every character that is awkward in a file name replaced by '_'.
std::string file_stem(const std::string& name) {
  std::string stem = name;
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_') c = '_';
  }
  return stem;
}

nlohmann::json work_json(const WorkCounts& c) {
  return {{"trained", c.trained},
          {"resumed", c.resumed},
          {"reused", c.reused},
          {"evaluated", c.evaluated},
          {"evaluations_reused", c.evaluations_reused}};
}

/// The test episodes of `controller` on `task`: episode e uses episode_seed(seed, 0, e),
/// as run_rollout numbers them, with or without a module change.
std::vector<EpisodeMetrics> play(std::shared_ptr<const Task> task, const EnvSettings& env, Controller& controller,
                                 int episodes, std::uint64_t seed, const ModuleChange& change, bool show_progress) {
  if (change.modules == 0) {
    const RolloutOptions options{.episodes = episodes, .seed = seed, .record = false};
    return run_rollout(task, env, controller, options, show_progress).metrics;
  }
  check_module_change(change, env, task->size());
  std::optional<Progress> progress;
  if (show_progress) progress.emplace("rollout " + change_label(change), episodes, "episodes");
  std::vector<EpisodeMetrics> metrics;
  for (int e = 0; e < episodes; ++e) {
    metrics.push_back(run_changed_episode(task, env, controller, episode_seed(seed, 0, e), change));
    if (progress) progress->update(e + 1);
  }
  if (progress) progress->finish(episodes);
  return metrics;
}

/// What in `out` is not an earlier result of `analysis` ("" when nothing is): another
/// analysis' results, a training run or a rollout's records. Its own earlier results are
/// what a rerun reuses.
std::string foreign_results(const std::string& out, const std::string& analysis) {
  const fs::path dir(out);
  if (fs::exists(dir / "checkpoint.pt")) return "a training run (checkpoint.pt)";
  if (fs::exists(dir / "settings.json")) return "the records of a run (settings.json)";
  if (!fs::exists(dir / "manifest.json")) return "";
  std::string other;
  try {
    other = read_json((dir / "manifest.json").string()).value("analysis", "");
  } catch (const std::exception&) {
    // Unreadable, or not an object: no analysis wrote it, as when it names none.
  }
  if (other == analysis) return "";
  return other.empty() ? "a manifest.json that no analysis wrote" : "the results of the " + other + " analysis (manifest.json)";
}

/// What a variant adds to a cache key: nothing for the default, so older caches stay valid.
void add_variant(nlohmann::json& key, const EpisodeVariant& variant) {
  if (variant.change.modules != 0) key["change"] = {{"modules", variant.change.modules}, {"at_step", variant.change.at_step}};
}

}  // namespace

std::string change_label(const ModuleChange& change) {
  if (change.modules == 0) return "";
  return (change.modules < 0 ? "remove" : "add") + std::to_string(std::abs(change.modules)) + "-at" +
         std::to_string(change.at_step);
}

Experiment::Experiment(std::string out, std::string analysis, std::string invocation, const std::atomic<bool>& stop,
                       bool show_progress)
    : out_(std::move(out)),
      analysis_(std::move(analysis)),
      invocation_(std::move(invocation)),
      stop_(stop),
      show_progress_(show_progress) {
  // The root claims the folder for the whole job; every rank learns whether it could.
  const ProcessGroup& group = ProcessGroup::world();
  std::string refusal;
  if (group.is_root()) {
    try {
      lock_.emplace(claim_output_dir(out_, ExistingOutput::replace));
      if (const std::string held = foreign_results(out_, analysis_); !held.empty()) {
        refusal = "output folder '" + out_ + "' holds " + held + "; write the " + analysis_ +
                  " analysis into another --out";
      }
    } catch (const Error& e) {
      refusal = e.what();
    }
  }
  if (group.size() > 1) refusal = group.broadcast(refusal);
  if (!refusal.empty()) throw RankFailure(refusal);
}

bool Experiment::share(std::size_t items, const std::function<bool(std::size_t)>& work) {
  const ProcessGroup& group = ProcessGroup::world();
  if (group.size() == 1) return true;
  const ProcessGroup::Shared shared = group.share(
      items, [&](std::size_t k) { return !stopped() && work(k); },
      [&] { return nlohmann::json{{"rank", group.rank()}, {"work", work_json(counts_)}, {"runs", runs_}}.dump(); });
  if (!shared.failure.empty()) throw RankFailure(shared.failure);
  for (const std::string& report : shared.reports) {
    ranks_.push_back(nlohmann::json::parse(report));
    const nlohmann::json& done = ranks_.back().at("work");
    shared_counts_.trained += done.at("trained").get<int>();
    shared_counts_.resumed += done.at("resumed").get<int>();
    shared_counts_.reused += done.at("reused").get<int>();
    shared_counts_.evaluated += done.at("evaluated").get<int>();
    shared_counts_.evaluations_reused += done.at("evaluations_reused").get<int>();
  }
  halted_ = shared.stopped;
  // The root's own share is in ranks_; what follows at the root is counted afresh.
  counts_ = {};
  runs_ = nlohmann::json::array();
  return !halted_ && group.is_root();
}

WorkCounts Experiment::counts() const {
  if (ranks_.empty()) return counts_;
  WorkCounts w = shared_counts_;
  w.trained += counts_.trained;
  w.resumed += counts_.resumed;
  w.evaluated += counts_.evaluated;
  return w;
}

AnalysisOutcome Experiment::unfinished() const {
  AnalysisOutcome outcome;
  outcome.work = counts();
  outcome.worker = !stopped() && !ProcessGroup::world().is_root();
  return outcome;
}

bool Experiment::ensure_trained(const RunRequest& run) {
  if (!fs::exists(run_checkpoint(run.dir))) {
    return train(run.dir, run.seed, &run.settings);
  }
  const CheckpointInfo info = read_run_info(run.dir);
  // Read back through the settings reader, so that a run written before a setting existed
  // compares as having its default (which it had), and a retired setting is ignored.
  const nlohmann::json stored = run_settings_to_json(run_settings_from_json(info.settings));
  const nlohmann::json wanted = run_settings_to_json(run.settings);
  if (info.seed != run.seed || stored != wanted) {
    std::vector<std::string> differences;
    if (info.seed != run.seed) differences.push_back("its seed is " + std::to_string(info.seed));
    if (stored != wanted) differences.push_back(settings_differences(stored, wanted));
    throw Error("run folder '" + run.dir + "' holds a run with other settings (" + joined(differences) +
                "); delete it or write the analysis into another folder");
  }
  if (info.agent_steps >= run.settings.learn.steps) {
    ++counts_.reused;
    record_run(run.dir, run.seed, "reused");
    return true;
  }
  return train(run.dir, run.seed, nullptr);
}

std::vector<std::string> Experiment::method_policies(const PolicySource& source, const EnvSettings& env) {
  RunSettings settings{env, source.learn};
  settings.learn.algo = source.method;
  validate(settings.learn);
  const std::vector<std::string> missing = missing_policies(source, env);
  if (!missing.empty() && !source.train_missing) {
    throw Error("no trained policy for " + joined(missing) + " in " + source.policies +
                " (train them with ffr train, or pass --train-missing)");
  }
  if (!source.init_from.empty()) {
    // A run to be trained starts from the folder of the same name in init_from.
    std::vector<std::string> absent;
    for (const std::string& name : missing) {
      if (!fs::exists(run_checkpoint((fs::path(source.init_from) / name).string()))) absent.push_back(name);
    }
    if (!absent.empty()) throw Error("no run to start from for " + joined(absent) + " in " + source.init_from);
  }
  std::vector<std::string> dirs;
  for (const std::uint64_t seed : source.seeds) {
    if (stopped()) return {};
    const std::string dir = dirs.emplace_back(policy_dir(source.policies, name_of(source.method), env.task.name, seed));
    bool finished = true;
    if (!fs::exists(run_checkpoint(dir))) {
      if (!source.init_from.empty()) {
        settings.learn.init_from = policy_dir(source.init_from, name_of(source.method), env.task.name, seed);
      }
      finished = train(dir, seed, &settings);
    } else if (const CheckpointInfo info = read_run_info(dir);
               source.train_missing && info.agent_steps < run_settings_from_json(info.settings).learn.steps) {
      finished = train(dir, seed, nullptr);
    } else {
      use_policy(dir);
    }
    if (!finished) return {};
  }
  return dirs;
}

void Experiment::use_policy(const std::string& dir) {
  if (!fs::exists(run_checkpoint(dir))) throw Error("no trained policy in " + dir + " (no checkpoint.pt)");
  ++counts_.reused;
  record_run(dir, read_run_info(dir).seed, "used as it is");
}

nlohmann::json Experiment::cached(const std::string& file, const nlohmann::json& key,
                                  const std::function<nlohmann::json()>& compute) {
  if (fs::exists(file)) {
    const nlohmann::json stored = read_json(file);
    if (stored.contains("key") && stored.contains("result") && stored["key"] == key) {
      ++counts_.evaluations_reused;
      return stored["result"];
    }
  }
  nlohmann::json result = compute();
  write_json_atomic(file, {{"key", key}, {"result", result}, {"created", utc_timestamp()}});
  ++counts_.evaluated;
  return result;
}

std::vector<EpisodeMetrics> Experiment::evaluate_policy(const std::string& policy, const EnvSettings& env,
                                                        const TestEpisodes& test, const std::string& file,
                                                        const EpisodeVariant& variant) {
  const std::unique_ptr<PolicyController> controller = load_policy(policy, env, variant.any_module_count);
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  nlohmann::json key = {
      {"policy", policy_key(*controller)},
      {"env", env},
      {"episodes", test.episodes},
      {"seed", test.seed},
      {"deterministic", true}};
  add_variant(key, variant);
  return metrics_from_json(cached(file, key, [&] {
    note("evaluating " + policy + " on " + task->name + " (" + std::to_string(task->size()) + " modules, " +
         std::to_string(test.episodes) + " episodes)");
    return metrics_to_json(play(task, env, *controller, test.episodes, test.seed, variant.change, show_progress_));
  }));
}

MetricsSummary Experiment::evaluate_policies(const std::vector<std::string>& policies, const EnvSettings& env,
                                             const TestEpisodes& test, const std::string& label,
                                             const EpisodeVariant& variant) {
  std::vector<std::vector<EpisodeMetrics>> per_seed;
  for (const std::string& dir : policies) {
    const std::string name = fs::path(dir).filename().string() + "-" + label;
    per_seed.push_back(evaluate_policy(dir, env, test, evaluation_file(name), variant));
  }
  return summarize_seeds(per_seed);
}

PlannerEvaluation Experiment::evaluate_planner(const PlannerReference& planner, const EnvSettings& env,
                                               std::uint64_t seed, const EpisodeVariant& variant) {
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  // "plans": the result holds the plans' cost beside the episodes (older caches did not).
  nlohmann::json key = {{"planner", planner.settings}, {"env", env}, {"episodes", planner.episodes}, {"seed", seed},
                        {"result", "episodes and plans"}};
  add_variant(key, variant);
  const nlohmann::json result = cached(reference_file("planner", *task, variant.change), key, [&] {
    note("planning " + task->name + " (" + std::to_string(task->size()) + " modules, " +
         std::to_string(planner.episodes) + " episodes)");
    PlanningController controller(planner.settings);
    const EnvSettings planned = planner_episode_settings(env);
    const nlohmann::json episodes =
        metrics_to_json(play(task, planned, controller, planner.episodes, seed, variant.change, show_progress_));
    double cpu = 0, makespan = 0;
    int solved = 0;
    for (const PlanResult& p : controller.plans()) {
      cpu += p.stats.planning_cpu_seconds;
      makespan += p.stats.makespan_optimized;
      solved += p.status == PlanStatus::solved ? 1 : 0;
    }
    const double plans = std::max<double>(1, static_cast<double>(controller.plans().size()));
    return nlohmann::json{{"episodes", episodes},
                          {"planning_cpu_seconds", cpu / plans},
                          {"makespan", makespan / plans},
                          {"solved", solved}};
  });
  return {summarize(metrics_from_json(result.at("episodes")), 1), result.at("planning_cpu_seconds").get<double>(),
          result.at("makespan").get<double>(), result.at("solved").get<int>()};
}

std::vector<EpisodeMetrics> Experiment::controller_episodes(const std::string& name, const EnvSettings& env,
                                                            const TestEpisodes& test) {
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  const nlohmann::json key = {{"controller", name}, {"env", env}, {"episodes", test.episodes}, {"seed", test.seed}};
  return metrics_from_json(cached(reference_file(name, *task), key, [&] {
    note("evaluating " + name + " on " + task->name + " (" + std::to_string(task->size()) + " modules, " +
         std::to_string(test.episodes) + " episodes)");
    const std::unique_ptr<Controller> controller = make_controller(name);
    return metrics_to_json(play(task, env, *controller, test.episodes, test.seed, {}, show_progress_));
  }));
}

std::string Experiment::reference_file(const std::string& name, const Task& task, const ModuleChange& change) const {
  const std::string label = change_label(change);
  return evaluation_file(name + "-" + task.name + "-n" + std::to_string(task.size()) + (label.empty() ? "" : "-" + label));
}

std::string Experiment::evaluation_file(const std::string& label) const {
  return (fs::path(out_) / "evaluations" / (file_stem(label) + ".json")).string();
}

void Experiment::finish(AnalysisOutcome& outcome, const std::string& name, const std::string& csv, const PlotSpec& plot,
                        nlohmann::json details) const {
  const std::string stem = (fs::path(out_) / name).string();
  write_file_atomic(stem + ".csv", csv);
  const PlotStatus status = write_plot(plot, stem);
  details["analysis"] = analysis_;
  details["invocation"] = invocation_;
  details["runs"] = runs_;
  details["work"] = work_json(counts_);
  if (!ranks_.empty()) details["ranks"] = ranks_;
  details["results"] = {{"csv", name + ".csv"},
                        {"plot", {name + ".png", name + ".svg"}},
                        {"plot_script", name + ".gp"},
                        {"plot_status", to_string(status)}};
  details["versions"] = versions_json();
  details["created"] = utc_timestamp();
  write_json_atomic((fs::path(out_) / "manifest.json").string(), details);
  outcome.plot = status;
  outcome.work = counts();
  outcome.complete = true;
}

void Experiment::note(const std::string& line) const {
  if (!show_progress_) return;
  const ProcessGroup& group = ProcessGroup::world();
  if (group.size() > 1) std::fprintf(stderr, "[rank %d/%d] ", group.rank(), group.size());
  std::fprintf(stderr, "%s\n", line.c_str());
}

bool Experiment::train(const std::string& dir, std::uint64_t seed, const RunSettings* settings) {
  const bool resumed = settings == nullptr;
  if (!resumed) note("training " + dir);
  const bool finished = (resumed ? resume_run(dir, stop_, show_progress_)
                                 : train_new_run(*settings, seed, dir, ExistingOutput::replace, stop_, show_progress_))
                            .finished;
  ++(resumed ? counts_.resumed : counts_.trained);
  record_run(dir, seed, std::string(resumed ? "resumed" : "trained") + (finished ? "" : ", interrupted"));
  return finished;
}

void Experiment::record_run(const std::string& dir, std::uint64_t seed, const std::string& status) {
  runs_.push_back({{"dir", dir}, {"seed", seed}, {"status", status}});
}

}  // namespace ffr

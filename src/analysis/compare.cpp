#include "analysis/compare.hpp"

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/planning_controller.hpp"
#include "analysis/process_group.hpp"
#include "env/error.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"
#include "learn/trainer.hpp"
#include "plan/execution.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;

RunSettings default_run(const EnvSettings& env, const std::string& method) {
  RunSettings s;
  s.env = env;
  s.learn.algo = method;
  validate(s.learn);
  return s;
}

void train_policy(const EnvSettings& env, const std::string& method, std::uint64_t seed, const std::string& dir,
                  bool show_progress) {
  fs::create_directories(dir);
  std::unique_ptr<Trainer> trainer = fs::exists(checkpoint_path(dir)) ? Trainer::resume(dir)
                                                                       : std::make_unique<Trainer>(
                                                                             default_run(env, method), seed, dir);
  const std::atomic<bool> never{false};
  trainer->run(never, show_progress);
}

CompareRow evaluate_method(const EnvSettings& env, const std::string& method, const CompareOptions& o,
                           bool show_progress) {
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  std::vector<EpisodeMetrics> episodes;
  for (const std::uint64_t seed : o.seeds) {
    PolicyController policy(policy_dir(o.policies, method, env.task.name, seed), true,
                            observation_size(env.observation));
    const RolloutResult r = run_rollout(task, env, policy, {.episodes = o.episodes, .seed = o.eval_seed, .record = false},
                                        show_progress);
    episodes.insert(episodes.end(), r.metrics.begin(), r.metrics.end());
  }
  return {env.task.name, method, summarize(episodes, static_cast<int>(o.seeds.size()))};
}

CompareRow evaluate_planner(const EnvSettings& task_env, const CompareOptions& o, bool show_progress) {
  const EnvSettings env = planner_episode_settings(task_env);
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  PlanningController planner(o.plan);
  const RolloutResult r = run_rollout(
      task, env, planner, {.episodes = o.planner_episodes, .seed = o.eval_seed, .record = false}, show_progress);
  CompareRow row{env.task.name, "planner:" + o.plan.planner.name, r.summary};
  for (const PlanResult& p : planner.plans()) {
    row.planning_cpu_seconds += p.stats.planning_cpu_seconds / static_cast<double>(planner.plans().size());
    row.makespan += p.stats.makespan_optimized / static_cast<double>(planner.plans().size());
    row.solved += p.status == PlanStatus::solved ? 1 : 0;
  }
  return row;
}

}  // namespace

std::string policy_dir(const std::string& policies, const std::string& method, const std::string& task,
                       std::uint64_t seed) {
  return (fs::path(policies) / (method + "-" + task + "-s" + std::to_string(seed))).string();
}

std::vector<CompareRow> run_compare(const std::vector<EnvSettings>& tasks, const CompareOptions& o,
                                    bool show_progress) {
  std::string missing;
  for (const EnvSettings& env : tasks) {
    for (const std::string& method : o.methods) {
      validate(default_run(env, method).learn);
      for (const std::uint64_t seed : o.seeds) {
        const std::string dir = policy_dir(o.policies, method, env.task.name, seed);
        if (!fs::exists(checkpoint_path(dir))) missing += (missing.empty() ? "" : ", ") + fs::path(dir).filename().string();
      }
    }
  }
  if (!missing.empty() && !o.train_missing) {
    throw Error("no trained policy for " + missing + " in " + o.policies +
                " (train them with ffr train, or pass --train-missing)");
  }
  // Every policy first, trained where missing; under MPI the ranks share the trainings.
  struct Job {
    const EnvSettings* env;
    std::string method;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  for (const EnvSettings& env : tasks) {
    for (const std::string& method : o.methods) {
      for (const std::uint64_t seed : o.seeds) jobs.push_back({&env, method, seed});
    }
  }
  const ProcessGroup& group = ProcessGroup::world();
  const ProcessGroup::Shared shared = group.share(
      jobs.size(),
      [&](std::size_t k) {
        const Job& job = jobs[k];
        const std::string dir = policy_dir(o.policies, job.method, job.env->task.name, job.seed);
        if (!fs::exists(checkpoint_path(dir))) train_policy(*job.env, job.method, job.seed, dir, show_progress);
        return true;
      },
      {});
  if (!shared.failure.empty()) throw Error(shared.failure);
  if (!group.is_root()) return {};
  std::vector<CompareRow> rows;
  for (const EnvSettings& env : tasks) {
    for (const std::string& method : o.methods) {
      rows.push_back(evaluate_method(env, method, o, show_progress));
    }
    if (o.planner) rows.push_back(evaluate_planner(env, o, show_progress));
  }
  return rows;
}

std::string compare_markdown(const std::vector<CompareRow>& rows) {
  std::ostringstream out;
  out << "| task | method | MC (%) | AT (s) | CR (%) | episodes | seeds | planning CPU (s) | makespan (s) |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  char line[512];
  for (const CompareRow& r : rows) {
    const MetricsSummary& s = r.summary;
    const bool planner = r.method.starts_with("planner:");
    char extra[96] = "| — | — |";
    if (planner) std::snprintf(extra, sizeof extra, "| %.2f | %.2f |", r.planning_cpu_seconds, r.makespan);
    std::snprintf(line, sizeof line, "| %s | %s | %.1f ± %.1f | %.2f ± %.2f | %.1f ± %.1f | %d | %d %s\n",
                  r.task.c_str(), r.method.c_str(), s.congruence.mean, s.congruence.sem, s.average_time.mean,
                  s.average_time.sem, s.conflict_rate.mean, s.conflict_rate.sem, s.episodes, s.seeds, extra);
    out << line;
  }
  return out.str();
}

std::string compare_csv(const std::vector<CompareRow>& rows) {
  std::ostringstream out;
  out << "task,method,MC,MC_sem,AT,AT_sem,CR,CR_sem,episodes,seeds,planning_cpu_seconds,makespan,solved\n";
  for (const CompareRow& r : rows) {
    const MetricsSummary& s = r.summary;
    out << r.task << ',' << r.method << ',' << s.congruence.mean << ',' << s.congruence.sem << ','
        << s.average_time.mean << ',' << s.average_time.sem << ',' << s.conflict_rate.mean << ','
        << s.conflict_rate.sem << ',' << s.episodes << ',' << s.seeds << ',' << r.planning_cpu_seconds << ','
        << r.makespan << ',' << r.solved << '\n';
  }
  return out.str();
}

}  // namespace ffr

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/planning_controller.hpp"
#include "analysis/rollout_output.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "plan/execution.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr plan`, and the work it does with them.
struct PlanCommand {
  SettingsOptions options;
  PlanOptions plan_options;
  std::string out;
  RolloutOptions ro{.episodes = 1};
  bool render = false;
  OverwriteOption overwrite;

  void operator()() const;
};

void PlanCommand::operator()() const {
  const EnvSettings s = planner_episode_settings(options.resolve());
  const PlanSettings p = plan_options.resolve();
  if (render && out.empty()) throw Error("--render needs --out");
  std::optional<OutputLock> claim;
  if (!out.empty()) claim.emplace(claim_output_dir(out, overwrite.existing()));
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  PlanningController controller(p);
  RolloutOptions opts = ro;
  opts.record = !out.empty();
  opts.controller = "planner " + p.planner.name;
  const RolloutResult result = run_rollout(task, s, controller, opts, true);
  nlohmann::json plans = nlohmann::json::array();
  for (const PlanResult& r : controller.plans()) plans.push_back(plan_to_json(r));
  std::printf("task %s · planner %s · optimizer %s · seed %llu\n", task->name.c_str(), p.planner.name.c_str(),
              p.optimizer.name.c_str(), static_cast<unsigned long long>(ro.seed));
  for (std::size_t e = 0; e < controller.plans().size(); ++e) {
    const PlanResult& r = controller.plans()[e];
    std::printf("episode %zu: %s%s%s · %.2f s CPU · %d moves · path %.2f · makespan %.2f s -> %.2f s (%s)\n", e,
                std::string(to_string(r.status)).c_str(), r.reason.empty() ? "" : ": ", r.reason.c_str(),
                r.stats.planning_cpu_seconds, r.stats.moves, r.stats.path_length, r.stats.makespan_scheduled,
                r.stats.makespan_optimized, r.stats.refinement_outcome.c_str());
  }
  std::printf("%s", summary_table(result.summary).c_str());
  if (out.empty()) return;
  write_rollout(out, result, "plan", s, {{"plan_settings", p}, {"episodes", ro.episodes}, {"seed", ro.seed}});
  write_file_atomic(out + "/plans.json", plans.dump(2) + "\n");
  if (render) render_rollout(out, result);
  std::printf("wrote %s/{settings.json,plans.json,metrics.csv,summary.json,episodes/}\n", out.c_str());
}

}  // namespace

void add_plan(CLI::App& app, Run& run) {
  auto* plan = app.add_subcommand("plan", "Plan a task centrally (OMPL + NLopt), execute the plan and score it");
  const auto c = std::make_shared<PlanCommand>();
  c->options.add_to(*plan);
  c->plan_options.add_to(*plan);
  plan->add_option("--episodes", c->ro.episodes, "Episodes (each planned anew with its own seed)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  plan->add_option("--seed", c->ro.seed, "Run seed (episode e plans and runs with a seed derived from it)")
      ->capture_default_str();
  plan->add_option("--out", c->out, "Output folder: settings, plans, metrics, summary, episode records");
  plan->add_flag("--render", c->render, "Also write each episode's film strip and GIF, and view.html, the interactive viewer (needs --out)");
  c->overwrite.add_to(*plan);
  plan->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli

#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/planning_controller.hpp"
#include "analysis/rollout.hpp"
#include "commands.hpp"
#include "env/error.hpp"
#include "env/file_io.hpp"
#include "env/run_info.hpp"
#include "plan/execution.hpp"

namespace ffr::cli {

void add_plan(CLI::App& app, Run& run) {
  auto* plan = app.add_subcommand("plan", "Plan a task centrally (OMPL + NLopt), execute the plan and score it");
  static SettingsOptions options;
  static PlanOptions plan_options;
  static std::string out;
  static RolloutOptions ro{.episodes = 1};
  static bool render = false;
  options.add_to(*plan);
  plan_options.add_to(*plan);
  plan->add_option("--episodes", ro.episodes, "Episodes (each planned anew with its own seed)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  plan->add_option("--seed", ro.seed, "Run seed (episode e plans and runs with a seed derived from it)")
      ->capture_default_str();
  plan->add_option("--out", out, "Output folder: settings, plans, metrics, summary, episode records");
  plan->add_flag("--render", render, "Also write each episode's film strip and GIF (needs --out)");
  plan->callback([&run] {
    run = [] {
      const EnvSettings s = planner_episode_settings(options.resolve());
      const PlanSettings p = plan_options.resolve();
      if (render && out.empty()) throw Error("--render needs --out");
      if (!out.empty()) ensure_writable_dir(out);
      auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
      PlanningController controller(p);
      RolloutOptions opts = ro;
      opts.record = !out.empty();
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
      nlohmann::json manifest = {{"command", "plan"},   {"plan_settings", p}, {"episodes", ro.episodes},
                                 {"seed", ro.seed},     {"settings", s},      {"versions", versions_json()},
                                 {"created", utc_timestamp()}};
      write_rollout(out, result, manifest);
      write_file_atomic(out + "/plans.json", plans.dump(2) + "\n");
      if (render) render_rollout(out, result);
      std::printf("wrote %s/{settings.json,plans.json,metrics.csv,summary.json,episodes/}\n", out.c_str());
    };
  });
}

}  // namespace ffr::cli

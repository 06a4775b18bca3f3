#include <cstdio>

#include "analysis/sweep_alpha.hpp"
#include "commands.hpp"

namespace ffr::cli {

void add_sweep_alpha(CLI::App& app, Run& run) {
  auto* sweep = app.add_subcommand("sweep-alpha", "Train and evaluate fixed-alpha policies over a grid of alpha");
  static SettingsOptions options;
  static PlanOptions plan_options;
  static SweepOptions so;
  static int seeds = 3;
  static std::int64_t steps = 0;
  static bool no_planner = false;
  options.add_to(*sweep);
  plan_options.add_to(*sweep);
  sweep->add_option("--alphas", so.alphas, "Comma-separated alphas in [-1, 1] (write --alphas=-1,... when it starts with -)")
      ->delimiter(',')
      ->capture_default_str();
  sweep->add_option("--seeds", seeds, "Runs per alpha, seeds 1..S")->check(CLI::Range(1, 1000))->capture_default_str();
  sweep->add_option("--steps", steps, "Budget of each run in agent-steps (default learn.steps)")->check(CLI::PositiveNumber);
  sweep->add_option("--episodes", so.test.episodes, "Test episodes per run (deterministic actions)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sweep->add_option("--eval-seed", so.test.seed, "Seed of the test episodes")->capture_default_str();
  sweep->add_option("--appo", so.appo, "Run folder of a learned APPO policy, drawn as a reference")
      ->check(CLI::ExistingDirectory);
  sweep->add_flag("--no-planner", no_planner, "Leave out the planner's reference lines");
  sweep->add_option("--planner-episodes", so.planner.episodes, "Planned episodes for the reference")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sweep->add_option("--out", so.out, "Output folder: runs/, sweep.csv, sweep.{png,svg,gp}, manifest.json")->required();
  sweep->callback([&run, sweep] {
    run = [sweep] {
      SweepOptions o = so;
      std::vector<std::string> overrides = options.all_overrides();
      if (steps > 0) overrides.push_back("learn.steps=" + std::to_string(steps));
      o.base = load_run_settings(options.config, overrides);
      o.seeds.clear();
      for (int s = 1; s <= seeds; ++s) o.seeds.push_back(static_cast<std::uint64_t>(s));
      o.planner.enabled = !no_planner;
      o.planner.settings = plan_options.resolve();
      o.invocation = "ffr sweep-alpha\n" + sweep->config_to_str();
      const SweepResult result = run_sweep_alpha(o, stop_on_signal(), true);
      if (result.complete) std::printf("%s", sweep_csv(result.points).c_str());
      report_outcome(result, o.out, "sweep");
    };
  });
}

}  // namespace ffr::cli

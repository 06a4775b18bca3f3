#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/rollout.hpp"
#include "commands.hpp"
#include "env/file_io.hpp"
#include "env/observation.hpp"
#include "env/run_info.hpp"
#include "learn/policy.hpp"

namespace ffr::cli {

void add_eval(CLI::App& app, Run& run) {
  auto* eval = app.add_subcommand("eval", "Evaluate a trained policy: MC, AT, CR as mean ± SEM");
  static SettingsOptions options;
  static std::string policy, out;
  static RolloutOptions ro{20, 1, false};
  static bool deterministic = false, render = false;
  options.add_to(*eval);
  eval->add_option("--policy", policy, "Run folder or checkpoint file")->required();
  eval->add_option("--episodes", ro.episodes, "Episodes")->check(CLI::Range(1, 100000))->capture_default_str();
  eval->add_option("--seed", ro.seed, "Evaluation seed")->capture_default_str();
  eval->add_flag("--deterministic", deterministic, "Act with the policy's mean instead of sampling");
  eval->add_flag("--render", render, "Also write each episode's film strip and GIF");
  eval->add_option("--out", out, "Output folder (default: eval_<task>_seed<K> in the policy's run folder)");
  eval->callback([&run] {
    run = [] {
      const std::string file = checkpoint_path(policy);
      if (!out.empty()) ensure_writable_dir(out);
      // The policy's own settings are the base (or --config's, when given); the command
      // line changes the task or termination on top of them.
      EnvSettings s;
      if (options.config.empty()) {
        nlohmann::json base = PolicyController(file, deterministic, 0).settings().env;
        apply_overrides(base, options.all_overrides());
        from_json(base, s);
        validate(s);
      } else {
        s = options.resolve();
      }
      PolicyController controller(file, deterministic, observation_size(s.observation));
      auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
      RolloutOptions opts = ro;
      opts.record = render;
      const RolloutResult result = run_rollout(task, s, controller, opts, true);
      const std::string run_dir =
          std::filesystem::is_directory(policy) ? policy : std::filesystem::path(policy).parent_path().string();
      const std::string dir = out.empty() ? run_dir + "/eval_" + task->name + "_seed" + std::to_string(ro.seed) : out;
      std::printf("policy %s · task %s · %s · seed %llu\n%s", file.c_str(), task->name.c_str(),
                  deterministic ? "deterministic" : "stochastic", static_cast<unsigned long long>(ro.seed),
                  summary_table(result.summary).c_str());
      nlohmann::json manifest = {{"command", "eval"}, {"policy", file}, {"episodes", ro.episodes}, {"seed", ro.seed},
                                 {"deterministic", deterministic}, {"settings", s}, {"versions", versions_json()},
                                 {"created", utc_timestamp()}};
      write_rollout(dir, result, manifest);
      if (render) render_rollout(dir, result);
      std::printf("wrote %s/\n", dir.c_str());
    };
  });
}

}  // namespace ffr::cli

#include <cstdio>
#include <nlohmann/json.hpp>

#include "analysis/rollout_output.hpp"
#include "commands.hpp"
#include "core/file_io.hpp"
#include "env/controller.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr eval`, and the work it does with them.
struct EvalCommand {
  SettingsOptions options;
  std::string policy, out, beside;
  RolloutOptions ro{20, 1, false};
  bool deterministic = false, render = false;
  OverwriteOption overwrite;

  void operator()() const;
};

void EvalCommand::operator()() const {
  const std::string file = checkpoint_path(policy);
  const EnvSettings s = options.resolve_over_policy(file);
  PolicyController controller(file, deterministic, observation_size(s.observation));
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  const std::string run_dir =
      std::filesystem::is_directory(policy) ? policy : std::filesystem::path(policy).parent_path().string();
  const std::string dir = out.empty() ? run_dir + "/eval_" + task->name + "_seed" + std::to_string(ro.seed) : out;
  const OutputLock claim = claim_output_dir(dir, overwrite.existing());
  RolloutOptions opts = ro;
  opts.record = render;
  opts.controller = folder_name(run_dir);
  const std::unique_ptr<Controller> reference = beside.empty() ? nullptr : make_controller(beside);
  const RolloutResult result = run_rollout(task, s, controller, opts, true);
  std::printf("policy %s · task %s · %s · seed %llu\n", file.c_str(), task->name.c_str(),
              deterministic ? "deterministic" : "stochastic", static_cast<unsigned long long>(ro.seed));
  nlohmann::json extra = {{"policy", file}, {"episodes", ro.episodes}, {"seed", ro.seed}, {"deterministic", deterministic}};
  RolloutResult other;
  if (reference) {
    other = run_rollout(task, s, *reference, {ro.episodes, ro.seed, render, beside}, false);
    const MetricsSummary both[] = {result.summary, other.summary};
    const std::string names[] = {"policy", beside};
    std::printf("%s", summary_table(both, names).c_str());
    extra["beside"] = {{"controller", beside}, {"summary", summary_to_json(other.summary)}};
  } else {
    std::printf("%s", summary_table(result.summary).c_str());
  }
  write_rollout(dir, result, "eval", s, extra);
  if (render) render_rollout(dir, result, reference ? &other : nullptr);
  std::printf("wrote %s/\n", dir.c_str());
}

}  // namespace

void add_eval(CLI::App& app, Run& run) {
  auto* eval = app.add_subcommand("eval", "Evaluate a trained policy: MC, AT, CR as mean ± SEM");
  const auto c = std::make_shared<EvalCommand>();
  c->options.add_to(*eval);
  eval->add_option("--policy", c->policy, "Run folder or checkpoint file")->required();
  eval->add_option("--episodes", c->ro.episodes, "Episodes")->check(CLI::Range(1, 100000))->capture_default_str();
  eval->add_option("--seed", c->ro.seed, "Evaluation seed")->capture_default_str();
  eval->add_flag("--deterministic", c->deterministic, "Act with the policy's mean instead of sampling");
  eval->add_flag("--render", c->render, "Also write each episode's film strip and GIF, and view.html, the interactive viewer");
  eval->add_option("--beside", c->beside,
                   "Also play this scripted controller (greedy) on the same episodes and print it beside the policy");
  eval->add_option("--out", c->out, "Output folder (default: eval_<task>_seed<K> in the policy's run folder)");
  c->overwrite.add_to(*eval);
  eval->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli

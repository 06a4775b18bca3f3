#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/rollout_output.hpp"
#include "commands.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr rollout`, and the work it does with them.
struct RolloutCommand {
  SettingsOptions options;
  std::string controller = "greedy", out;
  RolloutOptions ro;
  bool render = false;
  OverwriteOption overwrite;

  void operator()() const;
};

void RolloutCommand::operator()() const {
  const EnvSettings s = options.resolve();
  if (render && out.empty()) throw Error("--render needs --out");
  auto c = make_controller(controller);
  std::optional<OutputLock> claim;
  if (!out.empty()) claim.emplace(claim_output_dir(out, overwrite.existing()));
  auto task = std::make_shared<const Task>(make_task(s.task, s.world.radius));
  RolloutOptions opts = ro;
  opts.record = !out.empty();
  opts.controller = controller;
  const RolloutResult result = run_rollout(task, s, *c, opts, true);
  std::printf("task %s · controller %s · seed %llu\n%s", task->name.c_str(), controller.c_str(),
              static_cast<unsigned long long>(ro.seed), summary_table(result.summary).c_str());
  if (out.empty()) return;
  write_rollout(out, result, "rollout", s,
                {{"controller", controller}, {"episodes", ro.episodes}, {"seed", ro.seed}});
  if (render) render_rollout(out, result);
  std::printf("wrote %s/{settings.json,metrics.csv,summary.json,episodes/%s}\n", out.c_str(),
              render ? ",episode_*.{png,gif},view.html" : "");
}

}  // namespace

void add_rollout(CLI::App& app, Run& run) {
  auto* rollout = app.add_subcommand("rollout", "Run episodes with a controller and score them");
  const auto c = std::make_shared<RolloutCommand>();
  c->options.add_to(*rollout);
  rollout->add_option("--controller", c->controller, "greedy, random or idle")->capture_default_str();
  rollout->add_option("--episodes", c->ro.episodes, "Episodes")->check(CLI::Range(1, 100000))->capture_default_str();
  rollout->add_option("--seed", c->ro.seed, "Run seed (episode e uses a seed derived from it)")->capture_default_str();
  rollout->add_option("--out", c->out, "Output folder for metrics, summary and episode records");
  rollout->add_flag("--render", c->render,
                    "Also write each episode's film strip and GIF, and view.html, the interactive viewer (needs --out)");
  c->overwrite.add_to(*rollout);
  rollout->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli

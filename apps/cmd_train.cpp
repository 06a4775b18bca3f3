#include <cstdio>

#include "analysis/process_group.hpp"
#include "analysis/training_run.hpp"
#include "commands.hpp"
#include "core/error.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr train`, and the work it does with them.
struct TrainCommand {
  SettingsOptions options;
  std::string algo, base, out, resume, warm_start, init_from;
  double alpha = 0;
  OverwriteOption overwrite;
  std::int64_t steps = 0;
  std::uint64_t seed = 1;
  CLI::App* command = nullptr;

  void operator()() const;
};

void TrainCommand::operator()() const {
  if (out.empty() && resume.empty()) throw Error("train needs --out (a new run) or --resume (a run folder)");
  // Under mpirun the ranks share this one training (data-parallel; docs/scaling.md).
  const ProcessGroup& group = ProcessGroup::world();
  TrainingOutcome outcome;
  if (!resume.empty()) {
    outcome = resume_run(resume, stop_on_signal(), true, group);
  } else {
    const RunSettings settings = options.resolve_run([this](LearnSettings& learn) {
      if (!algo.empty()) learn.algo = parse_name<Algorithm>("--algo:", algo);
      if (command->count("--alpha") > 0) learn.alpha = alpha;
      if (steps > 0) learn.steps = steps;
      if (!warm_start.empty()) learn.warm_start = warm_start;
      // Cloning fits absolute actions, so a warm start trains without a base unless told otherwise.
      if (!base.empty()) learn.base = parse_name<BaseController>("--base:", base);
      else if (!warm_start.empty()) learn.base = BaseController::none;
      if (!init_from.empty()) learn.init_from = init_from;
    });
    outcome = train_new_run(settings, seed, out, overwrite.existing(), stop_on_signal(), true, group);
  }
  if (!group.is_root()) return;
  const std::string dir = resume.empty() ? out : resume;
  if (!outcome.finished) {
    std::fprintf(stderr, "interrupted: checkpoint saved at iteration %d; continue with: ffr train --resume %s\n",
                 outcome.iteration, dir.c_str());
  }
  std::printf("wrote %s/{settings.json,metrics.csv,checkpoint.pt}\n", dir.c_str());
}

}  // namespace

void add_train(CLI::App& app, Run& run) {
  auto* train = app.add_subcommand("train", "Train a policy (APPO or a baseline) on a task");
  const auto c = std::make_shared<TrainCommand>();
  c->command = train;
  c->options.add_to(*train);
  train->add_option("--algo", c->algo, name_choices<Algorithm>())->check(names_of<Algorithm>());
  train->add_option("--alpha", c->alpha, "The frozen alpha of fixed-alpha")->check(CLI::Range(-1.0, 1.0));
  train->add_option("--base", c->base, "none, or greedy: the policy learns a correction to the greedy controller")
      ->check(names_of<BaseController>());
  train->add_option("--steps", c->steps, "Budget in agent-steps")->check(CLI::PositiveNumber);
  train->add_option("--seed", c->seed, "Run seed")->capture_default_str();
  auto* warm_opt = train->add_option("--warm-start", c->warm_start,
                                     "Clone these demonstrations (ffr dataset) into the actor before PPO (implies --base none)")
                       ->check(CLI::ExistingFile);
  auto* init_opt = train->add_option("--init-from", c->init_from,
                                     "Start from this trained run's networks (any N or task with the same observation layout)")
                       ->check(CLI::ExistingPath);
  auto* out_opt = train->add_option("--out", c->out, "Run folder (settings, metrics.csv, checkpoint.pt)");
  auto* resume_opt = train->add_option("--resume", c->resume, "Continue the run in this folder")->check(CLI::ExistingDirectory);
  auto* overwrite_opt = c->overwrite.add_to(*train);
  out_opt->excludes(resume_opt);
  overwrite_opt->excludes(resume_opt);
  warm_opt->excludes(resume_opt);
  init_opt->excludes(resume_opt);
  train->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli

#include <cstdio>

#include "analysis/sweep_alpha.hpp"
#include "commands.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr sweep-alpha`, and the work it does with them.
struct SweepAlphaCommand {
  SettingsOptions options;
  AnalysisOptions ao;
  SweepOptions so;
  int seeds = 3;
  std::int64_t steps = 0;
  bool no_greedy = false;
  CLI::App* command = nullptr;

  void operator()() const;
};

void SweepAlphaCommand::operator()() const {
  SweepOptions o = so;
  o.base = options.resolve_run([this](LearnSettings& learn) {
    if (steps > 0) learn.steps = steps;
  });
  o.seeds.clear();
  for (int s = 1; s <= seeds; ++s) o.seeds.push_back(static_cast<std::uint64_t>(s));
  o.test = ao.test;
  o.greedy = !no_greedy;
  o.planner = ao.planner();
  o.out = ao.out_or("sweep", o.base.env.task.name);
  o.invocation = "ffr sweep-alpha\n" + command->config_to_str();
  const SweepResult result = run_sweep_alpha(o, stop_on_signal(), true);
  if (result.complete) std::printf("%s", sweep_csv(result).c_str());
  report_outcome(result, o.out, "sweep");
}

}  // namespace

void add_sweep_alpha(CLI::App& app, Run& run) {
  auto* sweep = app.add_subcommand("sweep-alpha", "Train and evaluate fixed-alpha policies over a grid of alpha");
  const auto c = std::make_shared<SweepAlphaCommand>();
  c->command = sweep;
  c->options.add_to(*sweep);
  c->ao.add_to(*sweep);
  sweep->add_option("--alphas", c->so.alphas, "Comma-separated alphas in [-1, 1]")
      ->delimiter(',')
      ->capture_default_str();
  sweep->add_option("--seeds", c->seeds, "Runs per alpha, seeds 1..S")->check(CLI::Range(1, 1000))->capture_default_str();
  sweep->add_option("--steps", c->steps, "Budget of each run in agent-steps (default learn.steps)")->check(CLI::PositiveNumber);
  sweep->add_flag("--learned", c->so.learned, "Also train APPO with a learned alpha on the same seeds, as a reference row");
  sweep->add_flag("--no-greedy", c->no_greedy, "Leave out the greedy controller's reference row");
  sweep->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli

#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/experiment.hpp"
#include "analysis/stop_signal.hpp"
#include "core/output_folder.hpp"
#include "env/settings.hpp"
#include "plan/plan_settings.hpp"

namespace ffr::cli {

/// Each subcommand registers its options and sets `run` to the work it does once parsed.
using Run = std::function<void()>;

void add_shapes(CLI::App& app, Run& run);
void add_task(CLI::App& app, Run& run);
void add_rollout(CLI::App& app, Run& run);
void add_render(CLI::App& app, Run& run);
void add_view(CLI::App& app, Run& run);
void add_train(CLI::App& app, Run& run);
void add_eval(CLI::App& app, Run& run);
void add_plan(CLI::App& app, Run& run);
void add_dataset(CLI::App& app, Run& run);
void add_export(CLI::App& app, Run& run);
void add_compare(CLI::App& app, Run& run);
void add_sweep_alpha(CLI::App& app, Run& run);
void add_analyze(CLI::App& app, Run& run);

/// The settings options every simulating command shares: --config, --set, --task,
/// --modules, --termination. Call resolve() after parsing.
struct SettingsOptions {
  std::string config;
  std::vector<std::string> overrides;
  std::string task;
  int modules = 0;
  std::string termination;

  void add_to(CLI::App& command);
  /// The dedicated flags (--task, --modules, --termination) set on `env`.
  void apply(EnvSettings& env) const;
  /// The file's settings, then --set overrides, then the dedicated flags; validated.
  EnvSettings resolve() const;
  /// resolve(), with the settings of the policy in `checkpoint` as the base instead of the
  /// defaults when --config is not given: the command line changes the task on top of them.
  EnvSettings resolve_over_policy(const std::string& checkpoint) const;
  /// resolve() once per task of a comma-separated --task list (commands over several tasks).
  std::vector<EnvSettings> resolve_each_task() const;
  /// Environment and learner (learn.* overrides allowed), then `learn`: the command's own
  /// flags, typed, set on the learner last; validated.
  RunSettings resolve_run(const std::function<void(LearnSettings&)>& learn = {}) const;
  /// resolve_run() once per task of a comma-separated --task list.
  std::vector<RunSettings> resolve_each_run(const std::function<void(LearnSettings&)>& learn = {}) const;
};

/// A CLI11 check that `text` names a value of E (its message lists the names); convert
/// the checked text with parse_name.
template <NamedEnum E>
CLI::Validator names_of() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        return value_named<E>(text) ? "" : unknown_name<E>(text);
      },
      "");
}

/// The planner options of plan, dataset and compare: --planner, --optimizer, --param
/// key=value (an OMPL parameter of the planner), --plan-config FILE and --plan-set
/// section.key=value (any PlanSettings field, docs/planning.md). Call resolve() after parsing.
struct PlanOptions {
  std::string planner;
  std::string optimizer;
  std::vector<std::string> params;
  std::string config;
  std::vector<std::string> overrides;

  void add_to(CLI::App& command);
  /// Defaults, then the file, then --plan-set, then the dedicated flags; validated.
  PlanSettings resolve() const;
};

/// What every analysis command (sweep-alpha, analyze ...) shares: --episodes and --eval-seed
/// of the tests, the planner's reference line (--no-planner, --planner-episodes and the
/// planner options) and --out. Call the accessors after parsing.
struct AnalysisOptions {
  TestEpisodes test;
  bool no_planner = false;
  int planner_episodes = 10;
  PlanOptions plan;
  std::string out;

  void add_to(CLI::App& command);
  PlannerReference planner() const;
  /// --out, or runs/<analysis>-<task> when it is not given.
  std::string out_or(const std::string& analysis, const std::string& task) const;
};

/// --overwrite: without it a command refuses an output folder that already holds files (or
/// an output file that exists); with it, it replaces what it writes there.
struct OverwriteOption {
  bool overwrite = false;

  CLI::Option* add_to(CLI::App& command);
  ExistingOutput existing() const { return overwrite ? ExistingOutput::replace : ExistingOutput::refuse; }
};

/// Makes every integer option of `app` and its subcommands refuse a value beyond 64 bits,
/// and a negative value of an unsigned one: CLI11 would saturate or wrap them silently.
void refuse_integer_overflow(CLI::App& app);

/// Splits a comma-separated list ("r2t,r2a"); throws Error naming `flag` on an empty item.
std::vector<std::string> split_list(const std::string& list, const std::string& flag);

}  // namespace ffr::cli

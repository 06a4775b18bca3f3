#pragma once
// Modules failing or joining in the middle of an episode (SPEC §10 scale, the paper's
// Fig. 7). The episode is played in two parts: up to the change on the task as given, then
// from the state the change leaves towards the target shape regenerated for the new number
// of modules, placed where the old target was. docs/analysis.md gives the rules.
#include <cstdint>
#include <memory>
#include <vector>

#include "env/configuration.hpp"
#include "env/controller.hpp"
#include "env/metrics.hpp"
#include "env/settings.hpp"
#include "env/task.hpp"

namespace ffr {

/// `modules` > 0 join, `modules` < 0 fail and leave the world, after control step `at_step`.
struct ModuleChange {
  int modules = 0;
  int at_step = 0;
};

/// Throws Error naming the problem when `change` cannot apply to episodes of `settings` on
/// a task of `task_modules` modules: no change, a step outside the episode, a module count
/// outside the built-in shapes' range, or a target that is a shape file (a fixed count).
void check_module_change(const ModuleChange& change, const EnvSettings& settings, int task_modules);

/// A configuration after a change, with where each module came from.
struct ChangedConfiguration {
  Configuration config;
  std::vector<int> origin;  ///< per module: its index before the change, or -1 when it joined
};

/// The state of `env` with `change` applied. Failing modules, drawn by `rng`, leave with
/// every latch onto them (their children are left free). Joining modules appear touching a
/// module drawn by `rng`, at a free angle drawn by `rng`, latched onto it. Survivors keep
/// their order; joining modules come last. Throws Error when no free place is found.
ChangedConfiguration apply_module_change(const Env& env, const ModuleChange& change, Rng& rng);

/// The task from `state` to the target shape of `settings` regenerated for state's module
/// count, with its centroid on `task`'s target centroid.
Task continued_task(const Task& task, const TaskSettings& settings, double radius, Configuration state);

/// Plays one episode of `task` with `change`. The second part starts from rest, unjittered,
/// with a full episode.t_max, and the controller's begin_episode is called again. The
/// figures are those of the whole episode: MC and completion from the end state (AT counts
/// from the episode's start), conflicts from both parts, CR over every module that took
/// part (failed modules included, joined modules counted once).
EpisodeMetrics run_changed_episode(std::shared_ptr<const Task> task, const EnvSettings& settings,
                                   Controller& controller, std::uint64_t seed, const ModuleChange& change);

}  // namespace ffr

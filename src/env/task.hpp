#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "env/configuration.hpp"
#include "env/graph.hpp"
#include "env/settings.hpp"

namespace ffr {

/// A reconfiguration task (SPEC §2): start and target configurations and the assignment
/// of target slots to modules, with everything a module needs to know about its goal.
struct Task {
  std::string name;
  Configuration start;
  Configuration target;               ///< placed (centroid on the start's when asked)
  std::vector<int> slot_of_module;    ///< Hungarian assignment, minimum total squared distance
  std::vector<Vec2> goal;             ///< P_i^G: the position of module i's slot
  std::vector<int> target_parent;     ///< module i's target parent, kNoParent for a root slot
  LinkGraph target_links;             ///< l^G over module indices

  int size() const { return start.size(); }
};

/// The named tasks and the shapes they join: r2t, r2a, r2phi.
struct NamedTask {
  std::string_view name;
  std::string_view start;
  std::string_view target;
};
std::span<const NamedTask> named_tasks();

/// Builds a task from two configurations of equal size; throws Error on a size mismatch.
Task make_task(std::string name, Configuration start, Configuration target, bool center_target);

/// A task that starts from the state of a running episode, which may be disconnected (so
/// only the target is checked), towards `target` placed as it is.
Task make_task_from_state(std::string name, Configuration start, Configuration target);

/// The task that TaskSettings describe: a named task, custom start/target shapes, or for
/// the family "random" its draw for episode seed 0, named "random".
Task make_task(const TaskSettings& settings, double radius);

/// Whether the settings name a family whose episodes each draw their own task.
bool is_task_family(const TaskSettings& settings);

/// The task of the episode with seed `episode_seed`: for "random", a start and a target
/// drawn from it (random shapes from seeds below kHoldoutShapeSeeds, unless task.start or
/// task.target fixes a side), named "<start>:<target>"; otherwise make_task(settings).
Task draw_task(const TaskSettings& settings, double radius, std::uint64_t episode_seed);

/// N of world `world` of a batch of `worlds` (TaskSettings::modules_max): evenly spaced
/// from task.modules to task.modules_max, both included; task.modules when there is no range.
int world_modules(const TaskSettings& settings, int world, int worlds);

}  // namespace ffr

#include "env/task.hpp"

#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "env/assignment.hpp"
#include "env/rng.hpp"
#include "env/shapes.hpp"

namespace ffr {

namespace {

constexpr std::array<NamedTask, 3> kNamedTasks{{
    {"r2t", "rectangle", "triangle"},
    {"r2a", "rectangle", "arrow"},
    {"r2phi", "rectangle", "phi"},
}};

std::string describe(const char* role, const Configuration& config) {
  return std::string(role) + " '" + config.name + "'";
}

void check_valid(const char* role, const Configuration& config) {
  if (const auto issue = validate(config)) {
    throw Error(describe(role, config) + " is not a valid configuration: " + issue->message);
  }
}

/// A custom task's shape at the world's module radius: a file laid out for another radius
/// would overlap or leave gaps in the simulation. A file brings its own module count.
Configuration task_shape(const std::string& name_or_file, int modules, double radius) {
  if (is_builtin_shape(name_or_file)) return make_builtin_shape(name_or_file, modules, radius);
  Configuration config = resolve_shape(name_or_file, 0);
  if (config.radius != radius) {
    throw Error("shape file '" + name_or_file + "' has module radius " + std::to_string(config.radius) +
                " but the world's module radius is " + std::to_string(radius));
  }
  return config;
}

/// One side of a random task: the built-in the settings name, or a random shape drawn from
/// `draw` with a seed below the held-out range and 0 to max_holes holes.
Configuration family_shape(const std::string& builtin, int modules, double radius, std::uint64_t draw, int max_holes) {
  if (!builtin.empty()) return make_builtin_shape(builtin, modules, radius);
  Rng rng(draw);
  const std::uint64_t seed = rng() & (kHoldoutShapeSeeds - 1);
  const int holes = uniform_index(rng, std::min(max_holes, max_random_shape_holes(modules)) + 1);
  return make_random_shape(modules, seed, holes, radius);
}

/// "rectangle:my_shape" for a custom task, from built-in names or file stems.
std::string custom_task_name(const std::string& start, const std::string& target) {
  const auto stem = [](const std::string& s) { return std::filesystem::path(s).stem().string(); };
  return stem(start) + ":" + stem(target);
}

std::string named_task_list() {
  std::string list;
  for (const NamedTask& task : kNamedTasks) list += (list.empty() ? "" : ", ") + std::string(task.name);
  return list;
}

}  // namespace

std::span<const NamedTask> named_tasks() { return kNamedTasks; }

Task make_task(std::string name, Configuration start, Configuration target, bool center_target) {
  check_valid("start", start);
  if (center_target) target.translate(start.centroid() - target.centroid());
  return make_task_from_state(std::move(name), std::move(start), std::move(target));
}

Task make_task_from_state(std::string name, Configuration start, Configuration target) {
  check_valid("target", target);
  if (start.size() != target.size()) {
    throw Error(describe("start", start) + " has " + std::to_string(start.size()) + " modules but " +
                describe("target", target) + " has " + std::to_string(target.size()));
  }
  if (start.radius != target.radius) {
    throw Error(describe("start", start) + " has module radius " + std::to_string(start.radius) + " but " +
                describe("target", target) + " has " + std::to_string(target.radius));
  }
  Task task;
  task.name = std::move(name);
  task.slot_of_module = solve_assignment(squared_distance_costs(start.positions, target.positions));
  const int n = start.size();
  std::vector<int> module_of_slot(n);
  for (int i = 0; i < n; ++i) module_of_slot[task.slot_of_module[i]] = i;
  for (int i = 0; i < n; ++i) {
    const int slot = task.slot_of_module[i];
    const int parent_slot = target.parents[slot];
    task.goal.push_back(target.positions[slot]);
    task.target_parent.push_back(parent_slot == kNoParent ? kNoParent : module_of_slot[parent_slot]);
  }
  task.target_links = LinkGraph::from_parents(task.target_parent);
  task.start = std::move(start);
  task.target = std::move(target);
  return task;
}

bool is_task_family(const TaskSettings& settings) { return settings.name == "random"; }

int world_modules(const TaskSettings& settings, int world, int worlds) {
  const int span = settings.modules_max - settings.modules;
  if (span <= 0 || worlds < 2) return settings.modules;
  // Rounded to nearest, in integers: both ends are reached exactly.
  return settings.modules + (2 * world * span + (worlds - 1)) / (2 * (worlds - 1));
}

Task draw_task(const TaskSettings& settings, double radius, std::uint64_t episode_seed) {
  if (!is_task_family(settings)) return make_task(settings, radius);
  // A shape file fixes its side and the module count; a built-in or a draw takes task.modules.
  const auto from_file = [&](const std::string& side) -> std::optional<Configuration> {
    if (side.empty() || is_builtin_shape(side)) return std::nullopt;
    return task_shape(side, 0, radius);
  };
  std::optional<Configuration> start = from_file(settings.start);
  std::optional<Configuration> target = from_file(settings.target);
  const int n = start ? start->size() : target ? target->size() : settings.modules;
  const std::uint64_t episode = mix_seed(episode_seed);
  if (!start) start = family_shape(settings.start, n, radius, mix_seed(episode ^ 1), settings.holes);
  if (!target) target = family_shape(settings.target, n, radius, mix_seed(episode ^ 2), settings.holes);
  std::string name = start->name + ":" + target->name;
  return make_task(std::move(name), std::move(*start), std::move(*target), settings.center_target);
}

Task make_task(const TaskSettings& settings, double radius) {
  if (is_task_family(settings)) {
    Task representative = draw_task(settings, radius, 0);
    representative.name = settings.name;
    return representative;
  }
  if (settings.name == "custom") {
    if (settings.start.empty() || settings.target.empty()) {
      throw Error("task 'custom' needs task.start and task.target (a built-in shape or a shape file)");
    }
    // With one file and one built-in, the built-in takes the file's module count.
    Configuration start = task_shape(settings.start, settings.modules, radius);
    const int n = is_builtin_shape(settings.start) ? settings.modules : start.size();
    Configuration target = task_shape(settings.target, n, radius);
    if (is_builtin_shape(settings.start) && !is_builtin_shape(settings.target)) {
      start = make_builtin_shape(settings.start, target.size(), radius);
    }
    return make_task(custom_task_name(settings.start, settings.target), std::move(start), std::move(target),
                     settings.center_target);
  }
  for (const NamedTask& named : kNamedTasks) {
    if (settings.name != named.name) continue;
    return make_task(settings.name, make_builtin_shape(named.start, settings.modules, radius),
                     make_builtin_shape(named.target, settings.modules, radius), settings.center_target);
  }
  throw Error("unknown task '" + settings.name + "' (named tasks: " + named_task_list() +
              "; custom with task.start and task.target; or the family random)");
}

}  // namespace ffr

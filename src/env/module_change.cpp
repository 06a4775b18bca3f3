#include "env/module_change.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "env/env.hpp"
#include "env/shapes.hpp"

namespace ffr {
namespace {

// The shapes' range check below also keeps every module that takes part in the masks.
static_assert(kMaxShapeModules <= kMaxModules);

/// The target shape's name of a task whose target can be regenerated for any module count.
std::string regenerable_target(const TaskSettings& settings) {
  if (settings.name == "custom") return is_builtin_shape(settings.target) ? settings.target : std::string();
  for (const NamedTask& named : named_tasks()) {
    if (settings.name == named.name) return std::string(named.target);
  }
  return {};
}

/// A free spot touching module `host` of `config` at an angle drawn by `rng`, or false
/// when none of the draws is free (an inner module).
bool free_spot_beside(const Configuration& config, int host, Rng& rng, Vec2& spot) {
  const double r = config.radius;
  const double gap = 2 * r + 0.005;  // inside the latch's slack (2r + c_tol / 2)
  constexpr int kAttempts = 32;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const double angle = uniform(rng, 0, 2 * std::numbers::pi);
    const Vec2 p = config.positions[host] + gap * Vec2(std::cos(angle), std::sin(angle));
    bool free = true;
    for (const Vec2& q : config.positions) free = free && (q - p).norm() >= 2 * r;
    if (free) {
      spot = p;
      return true;
    }
  }
  return false;
}

}  // namespace

void check_module_change(const ModuleChange& change, const EnvSettings& settings, int task_modules) {
  if (change.modules == 0) throw Error("a module change needs modules to remove or add");
  if (change.at_step < 1 || change.at_step >= settings.episode.t_max) {
    throw Error("a module change at step " + std::to_string(change.at_step) + " is outside the episode (steps 1 to " +
                std::to_string(settings.episode.t_max - 1) + ")");
  }
  const int after = task_modules + change.modules;
  if (after < kMinShapeModules || after > kMaxShapeModules) {
    throw Error(std::string(change.modules < 0 ? "removing " : "adding ") + std::to_string(std::abs(change.modules)) +
                (change.modules < 0 ? " of " : " to ") + std::to_string(task_modules) + " modules leaves " +
                std::to_string(after) + ", outside the built-in shapes' " + std::to_string(kMinShapeModules) + " to " +
                std::to_string(kMaxShapeModules));
  }
  if (regenerable_target(settings.task).empty()) {
    throw Error("task '" + settings.task.name + "' has a shape file as target, which has a fixed number of modules; "
                "a module change needs a built-in target shape");
  }
}

ChangedConfiguration apply_module_change(const Env& env, const ModuleChange& change, Rng& rng) {
  const int n = env.size();
  const auto positions = env.positions();
  const auto parents = env.parents();
  ChangedConfiguration out;
  out.config.name = env.task().start.name;
  out.config.radius = env.task().start.radius;
  std::vector<int> index_after(n);
  std::iota(index_after.begin(), index_after.end(), 0);
  if (change.modules < 0) {
    std::vector<int> order(index_after);
    shuffle(order, rng);
    for (int k = 0; k < -change.modules; ++k) index_after[order[k]] = -1;
    int next = 0;
    for (int i = 0; i < n; ++i) {
      if (index_after[i] >= 0) index_after[i] = next++;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (index_after[i] < 0) continue;
    out.config.positions.push_back(positions[i]);
    out.config.parents.push_back(parents[i] == kNoParent ? kNoParent : index_after[parents[i]]);
    out.origin.push_back(i);
  }
  for (int k = 0; k < change.modules; ++k) {
    // Hosts in random order until one has room: modules inside the structure have none.
    std::vector<int> hosts(static_cast<std::size_t>(out.config.size()));
    std::iota(hosts.begin(), hosts.end(), 0);
    shuffle(hosts, rng);
    Vec2 spot;
    const auto host = std::find_if(hosts.begin(), hosts.end(), [&](int h) { return free_spot_beside(out.config, h, rng, spot); });
    if (host == hosts.end()) throw Error("no free place beside any module for a joining module");
    out.config.positions.push_back(spot);
    out.config.parents.push_back(*host);
    out.origin.push_back(-1);
  }
  return out;
}

Task continued_task(const Task& task, const TaskSettings& settings, double radius, Configuration state) {
  Configuration target = make_builtin_shape(regenerable_target(settings), state.size(), radius);
  target.translate(task.target.centroid() - target.centroid());
  return make_task_from_state(task.name, std::move(state), std::move(target));
}

EpisodeMetrics run_changed_episode(std::shared_ptr<const Task> task, const EnvSettings& settings,
                                   Controller& controller, std::uint64_t seed, const ModuleChange& change) {
  Env before(task, settings);
  std::vector<float> actions(static_cast<std::size_t>(before.size()) * Env::kActionSize);
  EpisodeHooks until_change;
  until_change.stop_at_step = change.at_step;
  run_episode(before, controller, seed, actions, until_change);
  Rng rng(mix_seed(seed ^ 0xc4a9e5ULL));
  ChangedConfiguration changed = apply_module_change(before, change, rng);
  EnvSettings continued = settings;
  continued.task.jitter = 0;
  Env after(std::make_shared<const Task>(continued_task(*task, settings.task, settings.world.radius,
                                                        std::move(changed.config))),
            continued);
  actions.resize(static_cast<std::size_t>(after.size()) * Env::kActionSize);
  run_episode(after, controller, mix_seed(seed ^ 0x5ec0dULL), actions);

  // Joined modules are numbered after the N that started, in the order they joined.
  const int joined = std::max(change.modules, 0);
  const int survivors = after.size() - joined;
  ModuleMask causes = before.conflict_causes();
  for (int i = 0; i < after.size(); ++i) {
    if (after.conflict_causes() & module_bit(i)) {
      causes |= module_bit(changed.origin[i] >= 0 ? changed.origin[i] : before.size() + i - survivors);
    }
  }
  const EpisodeMetrics first = before.metrics();
  EpisodeMetrics m = after.metrics();
  const double elapsed = before.step_count() * settings.world.dt;
  if (m.completed > 0) m.average_time += elapsed;
  m.conflicts += first.conflicts;
  m.steps += before.step_count();
  m.conflict_rate = 100.0 * mask_count(causes) / (before.size() + joined);
  return m;
}

}  // namespace ffr

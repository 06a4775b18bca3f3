#include "env/controller.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "core/error.hpp"
#include "env/env.hpp"

namespace ffr {

void run_episode(Env& env, Controller& controller, std::uint64_t seed, std::span<float> actions,
                 const EpisodeHooks& hooks) {
  env.reset(seed);
  controller.begin_episode(env, seed);
  while (!env.done() && (hooks.stop_at_step < 0 || env.step_count() < hooks.stop_at_step)) {
    controller.act(env, actions);
    if (hooks.before_step) hooks.before_step(env, actions);
    env.step(actions);
    if (hooks.after_step) hooks.after_step(env);
  }
}

namespace {

/// Zero actions: modules stay where they are and hold their latches.
class IdleController final : public Controller {
 public:
  void act(const Env&, std::span<float> actions) override { std::fill(actions.begin(), actions.end(), 0.0f); }
};

constexpr std::array<std::string_view, 3> kControllerNames = {"greedy", "random", "idle"};

}  // namespace

void GreedyController::act(const Env& env, std::span<float> actions) {
  const auto& w = env.settings().world;
  const Task& task = env.task();
  const auto parents = env.parents();
  const double gain = 2.0;      // 1/s: desired speed falls linearly inside 1/gain of the goal
  const double tracking = 4.0;  // 1/s: velocity error feedback
  for (int i = 0; i < env.size(); ++i) {
    const Vec2 to_goal = task.goal[i] - env.positions()[i];
    const double distance = to_goal.norm();
    const Vec2 desired = distance > 1e-9 ? Vec2(to_goal * (std::min(w.v_max, gain * distance) / distance))
                                         : Vec2::Zero();
    // Feed-forward against the ground damping plus feedback on the velocity error.
    const Vec2 force = w.mass * (w.linear_damping * desired + tracking * (desired - env.velocities()[i]));
    actions[3 * i] = static_cast<float>(std::clamp(force.x() / w.f_max, -1.0, 1.0));
    actions[3 * i + 1] = static_cast<float>(std::clamp(force.y() / w.f_max, -1.0, 1.0));

    const int target_parent = task.target_parent[i];
    const bool has_children = std::find(parents.begin(), parents.end(), i) != parents.end();
    float link = 0.0f;
    if (target_parent >= 0 && parents[i] != target_parent && env.touching(i, target_parent)) {
      link = 1.0f;
    } else if (parents[i] >= 0 && parents[i] != target_parent && !has_children) {
      link = -1.0f;  // a leaf on the wrong parent lets go: no disintegration
    }
    actions[3 * i + 2] = link;
  }
}

void RandomController::begin_episode(Env&, std::uint64_t seed) { rng_.seed(mix_seed(seed ^ 0x5eedULL)); }

void RandomController::act(const Env&, std::span<float> actions) {
  for (float& a : actions) a = static_cast<float>(uniform(rng_, -1.0, 1.0));
}

std::span<const std::string_view> controller_names() { return kControllerNames; }

std::unique_ptr<Controller> make_controller(std::string_view name) {
  if (name == "greedy") return std::make_unique<GreedyController>();
  if (name == "random") return std::make_unique<RandomController>();
  if (name == "idle") return std::make_unique<IdleController>();
  throw Error("unknown controller '" + std::string(name) + "' (use greedy, random or idle)");
}

}  // namespace ffr

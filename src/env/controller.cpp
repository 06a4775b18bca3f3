#include "env/controller.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "core/error.hpp"
#include "env/base_controller.hpp"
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
  const deploy::GreedyParameters law = greedy_parameters(env.settings().world);
  const auto neighbours = static_cast<std::size_t>(env.settings().observation.neighbours);
  const std::span<const float> observations = env.observations();
  const std::size_t size = observations.size() / static_cast<std::size_t>(env.size());
  for (int i = 0; i < env.size(); ++i) {
    deploy::greedy_action(observations.data() + static_cast<std::size_t>(i) * size, neighbours, law,
                          actions.data() + static_cast<std::size_t>(i) * Env::kActionSize);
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

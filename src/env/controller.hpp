#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "env/rng.hpp"

namespace ffr {

class Env;

/// Anything that chooses all modules' actions from an environment's state: a scripted
/// controller, a learned policy or a plan's tracking controller.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Called after every reset; may set the modules' coordination input.
  virtual void begin_episode(Env& env, std::uint64_t seed) { (void)env; (void)seed; }
  /// Writes N x 3 actions for the current state.
  virtual void act(const Env& env, std::span<float> actions) = 0;
};

/// What a caller of run_episode sees of each step, and where the episode stops.
struct EpisodeHooks {
  /// Before each step, with the actions the controller chose for it.
  std::function<void(const Env&, std::span<const float> actions)> before_step;
  /// After each step.
  std::function<void(const Env&)> after_step;
  /// Stop once env.step_count() reaches this, the episode unfinished; -1 plays it to its end.
  int stop_at_step = -1;
};

/// Plays one episode: env.reset(seed), controller.begin_episode, then act and step until
/// the episode ends (or reaches hooks.stop_at_step). `actions` is the caller's N x 3
/// scratch buffer. The one episode loop: rollouts, datasets, analyses and plan execution
/// all play their episodes through it.
void run_episode(Env& env, Controller& controller, std::uint64_t seed, std::span<float> actions,
                 const EpisodeHooks& hooks = {});

/// Scripted baseline: each module acts by the greedy law (deploy/greedy_law.hpp) of its own
/// observation: drive towards the goal with a speed profile that stops on it, latch (or
/// switch) onto the target parent when touching it. Needs no learning.
class GreedyController final : public Controller {
 public:
  void act(const Env& env, std::span<float> actions) override;
};

/// Uniform random actions; the physics tests and benchmarks use it.
class RandomController final : public Controller {
 public:
  void begin_episode(Env& env, std::uint64_t seed) override;
  void act(const Env& env, std::span<float> actions) override;

 private:
  Rng rng_;
};

/// Names accepted by make_controller.
std::span<const std::string_view> controller_names();
/// "greedy", "random" or "idle"; throws Error naming the unknown controller.
std::unique_ptr<Controller> make_controller(std::string_view name);

}  // namespace ffr

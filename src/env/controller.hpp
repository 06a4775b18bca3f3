#pragma once
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "env/env.hpp"

namespace ffr {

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

/// Plays one episode: env.reset(seed), controller.begin_episode, then act and step until
/// the episode ends. `actions` is the caller's N x 3 scratch buffer.
void run_episode(Env& env, Controller& controller, std::uint64_t seed, std::span<float> actions);

/// Scripted baseline: drive towards the goal with a speed profile that stops on it,
/// latch (or switch) onto the target parent when touching it. Needs no learning.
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

#pragma once
#include <memory>
#include <string>

#include "env/controller.hpp"
#include "learn/checkpoint.hpp"
#include "learn/method.hpp"
#include "learn/ppo.hpp"

namespace ffr {

/// A trained policy as a Controller: one batched forward pass for all modules per step.
/// Deterministic mode acts with the Gaussian mean; otherwise it samples. Each episode the
/// method sets the coordination input (alpha_i, or a fresh psi_i draw for CoPO).
class PolicyController final : public Controller {
 public:
  /// Loads `dir`/checkpoint.pt (or a checkpoint file); throws Error if it is unreadable
  /// or its observation size does not match `observation_size` (when positive).
  PolicyController(const std::string& path, bool deterministic, int observation_size);

  void begin_episode(Env& env, std::uint64_t seed) override;
  void act(const Env& env, std::span<float> actions) override;
  /// Actions (rows x 3) for `observations` (rows x observation size, each with its
  /// coordination input in place): the mean when deterministic, else a sample; added to
  /// the policy's base action (learn.base) and clipped to [-1, 1].
  void act(std::span<const float> observations, bool deterministic, std::span<float> actions);

  const CheckpointInfo& info() const { return info_; }
  const RunSettings& settings() const { return settings_; }
  /// Each module's coordination input for an episode of `seed`, as begin_episode sets it.
  std::vector<float> coordination(int modules, std::uint64_t seed);
  Actor& actor() { return learner_->actor(); }

 private:
  CheckpointInfo info_;
  RunSettings settings_;
  std::unique_ptr<Method> method_;
  std::unique_ptr<PpoLearner> learner_;
  ActionMap action_map_{BaseController::none, BaseTuning{}, EnvSettings{}};
  bool deterministic_;
  Rng rng_;
  std::vector<float> coordination_, noise_;
};

/// `dir`/checkpoint.pt when `path` is a folder, else `path`.
std::string checkpoint_path(const std::string& path);

}  // namespace ffr

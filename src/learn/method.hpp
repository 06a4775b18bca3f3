#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "env/graph.hpp"
#include "env/rng.hpp"
#include "learn/learn_settings.hpp"

namespace ffr {

/// Which reward a critic learns (SPEC §4, §8).
enum class RewardSignal {
  own,                 ///< R_i
  mean_field,          ///< R^MF_i (0 without neighbours)
  mean_field_or_own,   ///< R^MF_i, or R_i when the module has no neighbour (IPPO-2)
  global,              ///< R^G
};

struct CriticSpec {
  std::string name;
  RewardSignal reward;
  bool global_discount = false;  ///< use gamma_global instead of gamma
};

/// The per-sample inputs a method's advantage may depend on.
struct AdvantageInputs {
  const std::vector<torch::Tensor>& advantages;  ///< raw GAE advantage per critic, [S]
  const torch::Tensor& module;                   ///< module index of each sample, [S] int64
  const torch::Tensor& noise;                    ///< per-episode coordination noise of the sample, [S]
};

/// One stored state of a rollout, as the critics' inputs are made from it: every agent's
/// observation and executed (clipped) action, and its neighbours in its world.
struct RolloutState {
  std::span<const float> observations;     ///< [agents x observation_size]
  std::span<const float> actions;          ///< [agents x Env::kActionSize]
  std::span<const ModuleMask> neighbours;  ///< [agents]; bit j: module j of the same world
  int observation_size = 0;
  int modules = 0;  ///< per world; agent k is module k % modules of world k / modules
};

/// What one algorithm changes in the PPO core (SPEC §8): the critics, their input, the
/// coordination input each module observes, how advantages combine into the policy's,
/// and the coordination parameters the meta step (8)-(9) trains. Everything else — the
/// actor, GAE, the clipped surrogate, value normalisation, the optimiser — is shared.
class Method {
 public:
  virtual ~Method() = default;
  virtual std::vector<CriticSpec> critics() const = 0;
  /// The size of the critics' input, and agent k's input at `state` (critic_input_size
  /// values). Default: the observation o_i. MFPPO: [o_i; mean o_j; mean a_j] over its
  /// neighbours within d.
  virtual int critic_input_size(int observation_size) const { return observation_size; }
  virtual void critic_input(const RolloutState& state, int k, std::span<float> input) const;
  /// Whether the critics' input is the observation itself (the default critic_input); the
  /// trainer then stores and gathers one tensor for both. False for any method that
  /// overrides critic_input.
  virtual bool critic_input_is_observation() const { return true; }
  /// Whether critic_input reads the state's actions. The bootstrap state's actions are not
  /// taken yet, so the trainer stores the policy's mean action there.
  virtual bool critic_input_reads_actions() const { return false; }
  /// A world starts an episode: write each module's coordination input (observed at
  /// obs::kCoordination) and its coordination noise. Default: zeros.
  virtual void begin_episode(std::span<float> coordination, std::span<float> noise, Rng& rng);
  /// The policy advantage; differentiable in coordination_parameters().
  virtual torch::Tensor policy_advantage(const AdvantageInputs& in) const { return in.advantages[0]; }
  /// Parameters of the meta step; empty when there is none.
  virtual std::vector<torch::Tensor> coordination_parameters() { return {}; }
  /// The critic whose advantage the meta step ascends (the global one), or -1.
  virtual int global_critic() const { return -1; }
  /// The meta step's estimator under learn.meta_estimator = auto: true for the per-sample
  /// form of eq. (9), false for CoPO's factorised one (SPEC §8.1).
  virtual bool per_sample_meta_gradient() const { return false; }
  /// Figures for the progress line and metrics.csv (alpha mean/min/max, LCF mean/std).
  virtual nlohmann::json stats() const { return nlohmann::json::object(); }
};

/// The reward a critic of `signal` learns from, for one module-step (SPEC §4, §8).
float reward_for(RewardSignal signal, float own, float mean_field, float global, bool has_neighbours);

/// Whether a module-step ends the module's return in GAE: the episode ended by its
/// criterion, or the module terminated under the protocol. Truncation at T_max is not an
/// ending: the value of the state after it is bootstrapped.
inline bool ends_return(bool episode_done, bool truncated, bool module_stopped) {
  return (episode_done && !truncated) || module_stopped;
}

/// The method of `settings.algo` for N modules.
std::unique_ptr<Method> make_method(const LearnSettings& settings, int modules);

}  // namespace ffr

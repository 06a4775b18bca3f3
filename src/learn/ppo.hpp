#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include <torch/torch.h>

#include "env/rng.hpp"
#include "learn/batch.hpp"
#include "learn/behaviour_cloning.hpp"
#include "learn/learn_settings.hpp"
#include "learn/method.hpp"
#include "learn/networks.hpp"
#include "learn/value_norm.hpp"

namespace ffr {

/// The per-sample terms of the clipped surrogate (4): -min(rho A, clip(rho, 1 - eps, 1 + eps) A).
torch::Tensor clipped_surrogate_terms(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                      const torch::Tensor& advantages, double clip);
/// The clipped surrogate (4): the mean of its terms.
torch::Tensor clipped_surrogate_loss(const torch::Tensor& log_probs, const torch::Tensor& old_log_probs,
                                     const torch::Tensor& advantages, double clip);

/// (x - mean) / max(std, 1e-4), with the statistics it used.
struct Standardized {
  torch::Tensor values;
  double mean, std;
};
Standardized standardize(const torch::Tensor& x);

/// The PPO core shared by every method (SPEC §8): the actor, one critic per CriticSpec
/// with its value normaliser, one Adam optimiser over all of them, and the meta step on
/// the method's coordination parameters.
class PpoLearner {
 public:
  PpoLearner(const LearnSettings& settings, Method& method, int observation_size, int critic_input_size);

  Actor& actor() { return actor_; }
  const std::vector<Mlp>& critics() const { return critics_; }
  std::vector<ValueNormalizer>& normalizers() { return normalizers_; }
  /// Every critic's denormalised values, [critics, S].
  torch::Tensor values(const torch::Tensor& critic_input);

  /// PPO epochs then, for methods that have one, the meta step. Returns loss figures.
  /// Without `train_actor` only the critics learn (learn.critic_warmup): the actor and the
  /// coordination parameters stay as they are.
  nlohmann::json update(const SampleBatch& batch, Rng& rng, const CloningTerm& cloning = {}, bool train_actor = true);

  /// Caps the log-std at the schedule of learn.log_std_decay_steps after `agent_steps`
  /// (nothing when there is no schedule).
  void apply_log_std_schedule(std::int64_t agent_steps);

  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  std::vector<torch::Tensor> network_parameters() const;
  nlohmann::json meta_step(const SampleBatch& batch, const Standardized& policy_advantage,
                           const torch::Tensor& global_advantage, Actor& old_actor, Rng& rng);

  LearnSettings s_;
  Method& method_;
  bool exact_meta_gradient_;  ///< the meta step's weights: per sample (eq. 9), or CoPO's factorised mean
  Actor actor_;
  std::vector<Mlp> critics_;
  std::vector<ValueNormalizer> normalizers_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<torch::optim::Adam> meta_optimizer_;
};

/// A random permutation of 0..n-1 from the portable generator (so shuffles replay exactly).
torch::Tensor permutation(long n, Rng& rng);

}  // namespace ffr

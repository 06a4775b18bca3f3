#pragma once
#include <vector>

#include <torch/torch.h>

#include "learn/networks.hpp"

namespace ffr {

/// The actor's score ∇_θ log π(a_t|o_t) for every sample t of a batch, held in factored
/// form: per linear layer, the layer's input x_t and the log-probability's gradient δ_t at
/// the layer's output, whose outer product δ_t x_tᵀ is the sample's weight gradient. Sums
/// of scores and their inner products with a parameter direction then cost a few matrix
/// products over the rows they need, instead of a backward pass (or a double backward,
/// for per-sample inner products) per minibatch. The meta step (SPEC §8.1) computes its
/// g_new and its weights s_t through it, on actors that stay fixed while it runs.
class ActorScore {
 public:
  /// A direction in the actor's parameter space: per linear layer its weight [out, in]
  /// and bias [out] components, and the log-std component [actions].
  struct Direction {
    std::vector<torch::Tensor> weights, biases;
    torch::Tensor log_std;
  };

  /// The score of `actor` at the samples (obs [S, obs], raw actions [S, actions]).
  ActorScore(Actor& actor, const torch::Tensor& observations, const torch::Tensor& raw_actions);

  /// log π(a_t|o_t) of every sample, [S].
  const torch::Tensor& log_probs() const { return log_probs_; }
  /// Σ_t c_t ∇_θ log π(a_t|o_t) over the samples `rows` ([R] int64), c = `coefficients` ([R]).
  Direction weighted_sum(const torch::Tensor& rows, const torch::Tensor& coefficients) const;
  /// ⟨g, ∇_θ log π(a_t|o_t)⟩ for every sample t of `rows`, [R].
  torch::Tensor inner_products(const torch::Tensor& rows, const Direction& g) const;

 private:
  std::vector<torch::Tensor> inputs_;  ///< per linear layer, [S, in]
  std::vector<torch::Tensor> deltas_;  ///< per linear layer, ∂ log π / ∂ output, [S, out]
  torch::Tensor log_std_grad_;         ///< ∂ log π / ∂ log_std, [S, actions]
  torch::Tensor log_probs_;
};

}  // namespace ffr

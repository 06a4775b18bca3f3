#pragma once
#include <span>
#include <vector>

#include <torch/torch.h>

#include "env/rng.hpp"

namespace ffr {

/// tanh, the hidden layers' activation: on float tensors through vector_tanh, with its own
/// autograd node; other types go to torch::tanh.
torch::Tensor tanh_activation(const torch::Tensor& x);

/// A tanh MLP with orthogonal initialisation (gain sqrt 2 on hidden layers, `out_gain` on
/// the output layer, zero biases), as in MAPPO practice.
class MlpImpl : public torch::nn::Module {
 public:
  MlpImpl(int inputs, int outputs, int hidden, int layers, double out_gain);
  torch::Tensor forward(const torch::Tensor& x);
  /// The linear layers in order; a tanh follows each but the last.
  const std::vector<torch::nn::Linear>& linear_layers() const { return linear_layers_; }

 private:
  torch::nn::Sequential net_;
  std::vector<torch::nn::Linear> linear_layers_;
};
TORCH_MODULE(Mlp);

/// The shared actor: a diagonal Gaussian whose mean is an MLP of the observation and
/// whose log-std is a free, state-independent parameter (SPEC §8).
class ActorImpl : public torch::nn::Module {
 public:
  /// `log_std_init` holds one initial log-std per action component; `out_gain` scales the
  /// output layer's initial weights (0: the mean starts at exactly zero, as a residual
  /// correction does).
  ActorImpl(int observation_size, int hidden, int layers, const std::vector<double>& log_std_init,
            double out_gain = 0.01);
  torch::Tensor mean(const torch::Tensor& obs) { return mean_->forward(obs); }
  const Mlp& mean_network() const { return mean_; }
  const torch::Tensor& log_std() const { return log_std_; }

 private:
  Mlp mean_{nullptr};
  torch::Tensor log_std_;
};
TORCH_MODULE(Actor);

/// log N(a; mean, exp(log_std)^2) summed over action components.
torch::Tensor gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std, const torch::Tensor& a);
/// One agent's action drawn from the actor's Gaussian, in plain loops (the rollouts' hot
/// path): raw_c = mean_c + exp(log_std_c) z_c with z_c ~ N(0, 1) drawn from `rng` in
/// component order, clipped_c = raw_c clipped to [-1, 1] (what the module executes).
/// Returns log N(raw; mean, exp(log_std)^2), the value gaussian_log_prob gives for raw.
double sample_gaussian(std::span<const float> mean, std::span<const float> log_std, Rng& rng, std::span<float> raw,
                       std::span<float> clipped);
/// Entropy of the diagonal Gaussian, summed over components (independent of the state).
torch::Tensor gaussian_entropy(const torch::Tensor& log_std);

}  // namespace ffr

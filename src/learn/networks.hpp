#pragma once
#include <torch/torch.h>

namespace ffr {

/// A tanh MLP with orthogonal initialisation (gain sqrt 2 on hidden layers, `out_gain` on
/// the output layer, zero biases), as in MAPPO practice.
class MlpImpl : public torch::nn::Module {
 public:
  MlpImpl(int inputs, int outputs, int hidden, int layers, double out_gain);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Sequential net_;
};
TORCH_MODULE(Mlp);

/// The shared actor: a diagonal Gaussian whose mean is an MLP of the observation and
/// whose log-std is a free, state-independent parameter (SPEC §8).
class ActorImpl : public torch::nn::Module {
 public:
  /// `log_std_init` holds one initial log-std per action component.
  ActorImpl(int observation_size, int hidden, int layers, const std::vector<double>& log_std_init);
  torch::Tensor mean(const torch::Tensor& obs) { return mean_->forward(obs); }
  const torch::Tensor& log_std() const { return log_std_; }

 private:
  Mlp mean_{nullptr};
  torch::Tensor log_std_;
};
TORCH_MODULE(Actor);

/// log N(a; mean, exp(log_std)^2) summed over action components.
torch::Tensor gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std, const torch::Tensor& a);
/// Entropy of the diagonal Gaussian, summed over components (independent of the state).
torch::Tensor gaussian_entropy(const torch::Tensor& log_std);

}  // namespace ffr

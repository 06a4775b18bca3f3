#include "learn/networks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ffr {
namespace {

const double kLogSqrtTwoPi = 0.5 * std::log(2.0 * std::numbers::pi);

torch::nn::Linear orthogonal_linear(int in, int out, double gain) {
  torch::nn::Linear layer(in, out);
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(layer->weight, gain);
  torch::nn::init::zeros_(layer->bias);
  return layer;
}

}  // namespace

MlpImpl::MlpImpl(int inputs, int outputs, int hidden, int layers, double out_gain) {
  int width = inputs;
  for (int l = 0; l < layers; ++l) {
    linear_layers_.push_back(orthogonal_linear(width, hidden, std::sqrt(2.0)));
    net_->push_back(linear_layers_.back());
    net_->push_back(torch::nn::Tanh());
    width = hidden;
  }
  linear_layers_.push_back(orthogonal_linear(width, outputs, out_gain));
  net_->push_back(linear_layers_.back());
  register_module("net", net_);
}

torch::Tensor MlpImpl::forward(const torch::Tensor& x) { return net_->forward(x); }

ActorImpl::ActorImpl(int observation_size, int hidden, int layers, const std::vector<double>& log_std_init,
                     double out_gain)
    : mean_(observation_size, static_cast<int>(log_std_init.size()), hidden, layers, out_gain),
      log_std_(register_parameter("log_std", torch::tensor(log_std_init, torch::kFloat))) {
  register_module("mean", mean_);
}

double sample_gaussian(std::span<const float> mean, std::span<const float> log_std, Rng& rng, std::span<float> raw,
                       std::span<float> clipped) {
  double log_prob = 0;
  for (std::size_t c = 0; c < mean.size(); ++c) {
    const double z = standard_normal(rng);
    const double sigma = std::exp(static_cast<double>(log_std[c]));
    raw[c] = static_cast<float>(mean[c] + sigma * z);
    clipped[c] = std::clamp(raw[c], -1.0f, 1.0f);
    log_prob += -0.5 * z * z - log_std[c] - kLogSqrtTwoPi;
  }
  return log_prob;
}

torch::Tensor gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std, const torch::Tensor& a) {
  const torch::Tensor z = (a - mean) * torch::exp(-log_std);
  return (-0.5 * z.pow(2) - log_std - kLogSqrtTwoPi).sum(-1);
}

torch::Tensor gaussian_entropy(const torch::Tensor& log_std) {
  return (log_std + 0.5 + kLogSqrtTwoPi).sum();
}

}  // namespace ffr

#include "learn/networks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "learn/vector_tanh.hpp"

namespace ffr {
namespace {

const double kLogSqrtTwoPi = 0.5 * std::log(2.0 * std::numbers::pi);

/// tanh on float tensors by vector_tanh, with libtorch's own backward (1 - tanh^2 from the
/// saved output). libtorch 1.13's tanh took longer than the matrix product feeding it
/// (docs/benchmarks.md), and a training computes it in every forward pass.
class Tanh : public torch::autograd::Function<Tanh> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* context, const torch::Tensor& x) {
    const torch::Tensor in = x.contiguous();
    torch::Tensor out = torch::empty_like(in);
    const auto n = static_cast<std::size_t>(in.numel());
    vector_tanh(std::span<const float>(in.data_ptr<float>(), n), std::span<float>(out.data_ptr<float>(), n));
    context->save_for_backward({out});
    return out;
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* context,
                                                 const torch::autograd::variable_list& grad) {
    return {at::tanh_backward(grad[0], context->get_saved_variables()[0])};
  }
};

torch::nn::Linear orthogonal_linear(int in, int out, double gain) {
  torch::nn::Linear layer(in, out);
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(layer->weight, gain);
  torch::nn::init::zeros_(layer->bias);
  return layer;
}

}  // namespace

torch::Tensor tanh_activation(const torch::Tensor& x) {
  return x.scalar_type() == torch::kFloat ? Tanh::apply(x) : torch::tanh(x);
}

MlpImpl::MlpImpl(int inputs, int outputs, int hidden, int layers, double out_gain) {
  int width = inputs;
  for (int l = 0; l < layers; ++l) {
    linear_layers_.push_back(orthogonal_linear(width, hidden, std::sqrt(2.0)));
    net_->push_back(linear_layers_.back());
    net_->push_back(torch::nn::Functional(tanh_activation));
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

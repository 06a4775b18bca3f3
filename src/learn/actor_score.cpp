#include "learn/actor_score.hpp"

namespace ffr {

ActorScore::ActorScore(Actor& actor, const torch::Tensor& observations, const torch::Tensor& raw_actions) {
  torch::NoGradGuard no_grad;
  const auto& layers = actor->mean_network()->linear_layers();
  // Forward through Linear, tanh, ..., Linear, keeping each linear layer's input.
  torch::Tensor x = observations;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    inputs_.push_back(x);
    x = torch::linear(x, layers[l]->weight, layers[l]->bias);
    if (l + 1 < layers.size()) x = tanh_activation(x);
  }
  // With z = (a - mean) exp(-log_std): ∂ log π / ∂ mean = z exp(-log_std) and
  // ∂ log π / ∂ log_std = z² - 1, per component.
  const torch::Tensor inverse_std = torch::exp(-actor->log_std());
  const torch::Tensor z = (raw_actions - x) * inverse_std;
  log_probs_ = gaussian_log_prob(x, actor->log_std(), raw_actions);
  log_std_grad_ = z.pow(2) - 1;
  deltas_.resize(layers.size());
  deltas_.back() = z * inverse_std;
  // Back through each tanh: δ_l = (δ_{l+1} W_{l+1}) (1 - h_l²), h_l being layer l+1's input.
  for (std::size_t l = layers.size() - 1; l > 0; --l) {
    deltas_[l - 1] = torch::mm(deltas_[l], layers[l]->weight) * (1 - inputs_[l].pow(2));
  }
}

ActorScore::Direction ActorScore::weighted_sum(const torch::Tensor& rows, const torch::Tensor& coefficients) const {
  Direction g;
  const torch::Tensor c = coefficients.unsqueeze(1);
  for (std::size_t l = 0; l < deltas_.size(); ++l) {
    const torch::Tensor weighted = deltas_[l].index_select(0, rows) * c;
    g.weights.push_back(torch::mm(weighted.t(), inputs_[l].index_select(0, rows)));
    g.biases.push_back(weighted.sum(0));
  }
  g.log_std = (log_std_grad_.index_select(0, rows) * c).sum(0);
  return g;
}

torch::Tensor ActorScore::inner_products(const torch::Tensor& rows, const Direction& g) const {
  // Per sample and layer, ⟨G, δ xᵀ⟩ = δᵀ G x and ⟨g_b, δ⟩.
  torch::Tensor s = torch::mv(log_std_grad_.index_select(0, rows), g.log_std);
  for (std::size_t l = 0; l < deltas_.size(); ++l) {
    const torch::Tensor delta = deltas_[l].index_select(0, rows);
    s = s + (torch::mm(delta, g.weights[l]) * inputs_[l].index_select(0, rows)).sum(1) + torch::mv(delta, g.biases[l]);
  }
  return s;
}

}  // namespace ffr

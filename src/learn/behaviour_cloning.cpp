#include "learn/behaviour_cloning.hpp"

#include <algorithm>

#include "learn/ppo.hpp"

namespace ffr {
namespace {

double mean_squared_error(Actor& actor, const torch::Tensor& obs, const torch::Tensor& targets) {
  torch::NoGradGuard no_grad;
  return (actor->mean(obs) - targets).pow(2).mean().item<double>();
}

}  // namespace

double cloning_weight(double coef, std::int64_t bc_steps, std::int64_t agent_steps) {
  return coef * std::max(0.0, 1.0 - static_cast<double>(agent_steps) / static_cast<double>(bc_steps));
}

torch::Tensor cloning_error(Actor& actor, const Demonstrations& demos, const torch::Tensor& idx) {
  return (actor->mean(demos.observations.index_select(0, idx)) - demos.actions.index_select(0, idx).clamp(-1, 1))
      .pow(2)
      .mean();
}

CloningStats clone_behaviour(Actor& actor, const Demonstrations& demos, int epochs, int minibatch, double lr,
                             Rng& rng) {
  const torch::Tensor targets = demos.actions.clamp(-1, 1);
  const long n = demos.observations.size(0);
  CloningStats stats{n, mean_squared_error(actor, demos.observations, targets), 0};
  // The mean's parameters only: the log-std is a separate leaf of the actor.
  std::vector<torch::Tensor> parameters;
  for (const auto& p : actor->named_parameters()) {
    if (p.key() != "log_std") parameters.push_back(p.value());
  }
  torch::optim::Adam optimizer(parameters, torch::optim::AdamOptions(lr));
  for (int epoch = 0; epoch < epochs; ++epoch) {
    const torch::Tensor order = permutation(n, rng);
    for (long start = 0; start < n; start += minibatch) {
      const torch::Tensor idx = order.slice(0, start, std::min(n, start + minibatch));
      const torch::Tensor loss = cloning_error(actor, demos, idx);
      optimizer.zero_grad();
      loss.backward();
      optimizer.step();
    }
  }
  stats.loss_after = mean_squared_error(actor, demos.observations, targets);
  return stats;
}

}  // namespace ffr

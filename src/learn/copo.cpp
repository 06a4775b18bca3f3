// CoPO (SPEC §8): one learned LCF distribution N(mu, sigma) shared by all modules; each
// module draws z_i per episode and observes psi_i = z_i pi/2; the policy advantage is
// cos psi A + sin psi A^N, and the meta step trains (mu, sigma) through z = mu + sigma eps.
#include <cmath>
#include <numbers>

#include "learn/method_factories.hpp"

namespace ffr {
namespace {

class Copo final : public Method {
 public:
  explicit Copo(double std_init)
      : mu_param_(torch::zeros({1}, torch::requires_grad())),
        log_sigma_(torch::full({1}, std::log(std_init), torch::requires_grad())) {}

  std::vector<CriticSpec> critics() const override {
    return {{"V", RewardSignal::own}, {"V_N", RewardSignal::mean_field}, {"V_G", RewardSignal::global, true}};
  }

  void begin_episode(std::span<float> coordination, std::span<float> noise, Rng& rng) override {
    const double mu = mean(), sigma = stddev();
    for (std::size_t i = 0; i < coordination.size(); ++i) {
      const double eps = standard_normal(rng);
      noise[i] = static_cast<float>(eps);
      const double z = std::clamp(mu + sigma * eps, -1.0, 1.0);
      coordination[i] = static_cast<float>(z * std::numbers::pi / 2);
    }
  }

  torch::Tensor policy_advantage(const AdvantageInputs& in) const override {
    const torch::Tensor mu = torch::tanh(mu_param_).clamp(-1 + 1e-6, 1 - 1e-6);
    const torch::Tensor sigma = torch::exp(log_sigma_.clamp(-20, 2));
    // The value is the clipped z the rollout's modules observed; the gradient is that of the
    // unclipped reparameterisation z = mu + sigma eps, as in CoPO, so that the meta step
    // still moves (mu, sigma) when a draw lies beyond [-1, 1].
    const torch::Tensor z = mu + sigma * in.noise;
    const torch::Tensor psi = (z + (z.clamp(-1, 1) - z).detach()) * (std::numbers::pi / 2);
    return torch::cos(psi) * in.advantages[0] + torch::sin(psi) * in.advantages[1];
  }

  std::vector<torch::Tensor> coordination_parameters() override { return {mu_param_, log_sigma_}; }
  int global_critic() const override { return 2; }
  nlohmann::json stats() const override { return {{"lcf_mean", mean()}, {"lcf_std", stddev()}}; }

 private:
  double mean() const { return std::clamp(std::tanh(mu_param_.item<double>()), -1 + 1e-6, 1 - 1e-6); }
  double stddev() const { return std::exp(std::clamp(log_sigma_.item<double>(), -20.0, 2.0)); }

  torch::Tensor mu_param_, log_sigma_;
};

}  // namespace

std::unique_ptr<Method> make_copo(double lcf_std_init) { return std::make_unique<Copo>(lcf_std_init); }

}  // namespace ffr

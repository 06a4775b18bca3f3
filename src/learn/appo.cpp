// APPO (SPEC §8): a personalised altruism factor alpha_i = tanh(beta_i) per module,
// observed by the module; critics V, V^MF, V^G; policy advantage A^AS = A + alpha_i A^MF
// (7); the meta step trains beta to ascend the global objective (8)-(9). Fixed-alpha mode
// freezes alpha for everyone and has no meta step.
#include "learn/method_factories.hpp"

namespace ffr {
namespace {

class Appo final : public Method {
 public:
  // A frozen alpha is stored as it is rather than through tanh, so that the Schelling
  // diagram's pure cooperators and defectors (alpha = +1, -1) are representable.
  Appo(int modules, std::optional<double> fixed)
      : beta_(torch::zeros({modules}, torch::requires_grad(!fixed))),
        fixed_alpha_(fixed ? torch::full({modules}, *fixed) : torch::Tensor()) {}

  std::vector<CriticSpec> critics() const override {
    return {{"V", RewardSignal::own}, {"V_MF", RewardSignal::mean_field}, {"V_G", RewardSignal::global, true}};
  }

  void begin_episode(std::span<float> coordination, std::span<float> noise, Rng&) override {
    const torch::Tensor a = alpha().detach().contiguous();
    // With another module count than in training (the scale analysis) there is no
    // personal alpha to give, so every module takes the population's mean.
    if (static_cast<long>(coordination.size()) != a.numel()) {
      std::fill(coordination.begin(), coordination.end(), a.mean().item<float>());
    } else {
      for (std::size_t i = 0; i < coordination.size(); ++i) coordination[i] = a[static_cast<long>(i)].item<float>();
    }
    std::fill(noise.begin(), noise.end(), 0.0f);
  }

  torch::Tensor policy_advantage(const AdvantageInputs& in) const override {
    return in.advantages[0] + alpha().index_select(0, in.module) * in.advantages[1];  // (7)
  }

  std::vector<torch::Tensor> coordination_parameters() override {
    return fixed_alpha_.defined() ? std::vector<torch::Tensor>{} : std::vector<torch::Tensor>{beta_};
  }
  int global_critic() const override { return 2; }
  // The factorised estimator has expectation zero on the behaviour policy's own samples,
  // so with it alpha does not move (SPEC §8.1).
  bool per_sample_meta_gradient() const override { return true; }

  nlohmann::json stats() const override {
    const torch::Tensor a = alpha().detach();
    return {{"alpha_mean", a.mean().item<double>()}, {"alpha_min", a.min().item<double>()},
            {"alpha_max", a.max().item<double>()}, {"alpha_abs_mean", a.abs().mean().item<double>()}};
  }

 private:
  torch::Tensor alpha() const {
    return fixed_alpha_.defined() ? fixed_alpha_ : torch::tanh(beta_).clamp(-1 + 1e-6, 1 - 1e-6);
  }

  torch::Tensor beta_;
  torch::Tensor fixed_alpha_;
};

}  // namespace

std::unique_ptr<Method> make_appo(int modules, std::optional<double> fixed_alpha) {
  return std::make_unique<Appo>(modules, fixed_alpha);
}

}  // namespace ffr

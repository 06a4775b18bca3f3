// The actor's factored score against autograd: sums of per-sample gradients of log π and
// their inner products with a parameter direction.
#include <gtest/gtest.h>

#include "learn/actor_score.hpp"

namespace ffr {
namespace {

struct Case {
  Actor actor;
  torch::Tensor obs, raw;
};

Case make_case(int layers) {
  torch::manual_seed(3);
  Case c{Actor(5, 8, layers, std::vector<double>{-0.5, -0.3, -1.5}), torch::randn({12, 5}), torch::randn({12, 3})};
  return c;
}

/// The actor's parameters as a Direction (weights and biases of Linear k at mean.net.2k).
ActorScore::Direction as_direction(const Actor& actor, const std::vector<torch::Tensor>& values, int layers) {
  const auto named = actor->named_parameters();
  ActorScore::Direction d;
  std::size_t k = 0;
  for (const auto& item : named) {
    const torch::Tensor v = values[k++];
    if (item.key() == "log_std") d.log_std = v;
  }
  for (int l = 0; l <= layers; ++l) {
    for (std::size_t j = 0; j < named.size(); ++j) {
      const std::string layer = "mean.net." + std::to_string(2 * l) + ".";
      if (named[j].key() == layer + "weight") d.weights.push_back(values[j]);
      if (named[j].key() == layer + "bias") d.biases.push_back(values[j]);
    }
  }
  return d;
}

torch::Tensor log_probs(Case& c) { return gaussian_log_prob(c.actor->mean(c.obs), c.actor->log_std(), c.raw); }

void expect_close(const ActorScore::Direction& a, const ActorScore::Direction& b) {
  ASSERT_EQ(a.weights.size(), b.weights.size());
  for (std::size_t l = 0; l < a.weights.size(); ++l) {
    EXPECT_TRUE(torch::allclose(a.weights[l], b.weights[l], 1e-4, 1e-5)) << "weight of layer " << l;
    EXPECT_TRUE(torch::allclose(a.biases[l], b.biases[l], 1e-4, 1e-5)) << "bias of layer " << l;
  }
  EXPECT_TRUE(torch::allclose(a.log_std, b.log_std, 1e-4, 1e-5));
}

class ActorScoreTest : public ::testing::TestWithParam<int> {};

TEST_P(ActorScoreTest, LogProbsAreTheActorsOwn) {
  Case c = make_case(GetParam());
  const ActorScore score(c.actor, c.obs, c.raw);
  EXPECT_TRUE(torch::allclose(score.log_probs(), log_probs(c).detach(), 1e-5, 1e-6));
}

TEST_P(ActorScoreTest, WeightedSumIsTheGradientOfTheWeightedLogProbs) {
  Case c = make_case(GetParam());
  const ActorScore score(c.actor, c.obs, c.raw);
  const torch::Tensor rows = torch::tensor(std::vector<long>{7, 0, 3, 11, 3}, torch::kLong);
  const torch::Tensor coefficients = torch::tensor(std::vector<float>{0.5f, -2.0f, 1.0f, 0.25f, 3.0f});
  const torch::Tensor objective = (log_probs(c).index_select(0, rows) * coefficients).sum();
  const auto gradient = torch::autograd::grad({objective}, c.actor->parameters());
  expect_close(score.weighted_sum(rows, coefficients), as_direction(c.actor, gradient, GetParam()));
}

TEST_P(ActorScoreTest, InnerProductsArePerSampleGradientsDottedWithTheDirection) {
  Case c = make_case(GetParam());
  const ActorScore score(c.actor, c.obs, c.raw);
  std::vector<torch::Tensor> direction;
  for (const torch::Tensor& p : c.actor->parameters()) direction.push_back(torch::randn_like(p));
  const torch::Tensor rows = torch::tensor(std::vector<long>{2, 9, 4}, torch::kLong);
  const torch::Tensor s = score.inner_products(rows, as_direction(c.actor, direction, GetParam()));
  ASSERT_EQ(s.size(0), 3);
  for (long r = 0; r < 3; ++r) {
    const auto gradient = torch::autograd::grad({log_probs(c)[rows[r].item<long>()]}, c.actor->parameters());
    double expected = 0;
    for (std::size_t k = 0; k < gradient.size(); ++k) expected += (gradient[k] * direction[k]).sum().item<double>();
    EXPECT_NEAR(s[r].item<double>(), expected, 1e-4 * (1 + std::abs(expected))) << "sample " << rows[r].item<long>();
  }
}

INSTANTIATE_TEST_SUITE_P(HiddenLayers, ActorScoreTest, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace ffr

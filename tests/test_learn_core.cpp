// The PPO core against hand computations, and the meta step's direction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "learn/gae.hpp"
#include "learn/method.hpp"
#include "learn/networks.hpp"
#include "learn/ppo.hpp"
#include "learn/value_norm.hpp"
#include "learn/vector_tanh.hpp"

namespace {

using namespace ffr;

TEST(Gae, MatchesHandComputationWithDoneAndBootstrap) {
  // Two agents, three steps. Agent 0's episode ends after step 1; agent 1 runs on.
  const std::vector<float> rewards = {1, 0.5f, 2, -1, 0, 1};  // [t][agent]
  const std::vector<float> values = {0.5f, 1, 1, 0, 2, 0.5f, 3, 4};  // [t][agent], row 3 = bootstrap
  const std::vector<float> dones = {0, 0, 1, 0, 0, 0};
  const double g = 0.9, l = 0.8;
  std::vector<float> adv(6), ret(6);
  compute_gae(rewards, values, dones, 3, 2, g, l, adv, ret);
  // Agent 0: t = 2 starts a new episode bootstrapped by values[3][0] = 3.
  const double d02 = 0 + g * 3 - 2;
  const double d01 = 2 + 0 - 1;  // done after step 1: no bootstrap
  const double d00 = 1 + g * 1 - 0.5;
  EXPECT_NEAR(adv[4], d02, 1e-6);
  EXPECT_NEAR(adv[2], d01, 1e-6);
  EXPECT_NEAR(adv[0], d00 + g * l * d01, 1e-6);
  // Agent 1: no done; chain over all three steps.
  const double d12 = 1 + g * 4 - 0.5, d11 = -1 + g * 0.5 - 0, d10 = 0.5 + g * 0 - 1;
  EXPECT_NEAR(adv[5], d12, 1e-6);
  EXPECT_NEAR(adv[3], d11 + g * l * d12, 1e-6);
  EXPECT_NEAR(adv[1], d10 + g * l * (d11 + g * l * d12), 1e-5);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(ret[k], adv[k] + values[k], 1e-6);
}

TEST(Gaussian, LogProbAndEntropyMatchClosedForm) {
  const torch::Tensor mean = torch::tensor({{0.5f, -1.0f, 0.0f}});
  const torch::Tensor log_std = torch::tensor({-0.5f, 0.0f, 0.3f});
  const torch::Tensor a = torch::tensor({{1.0f, -1.0f, 2.0f}});
  double expected = 0;
  const double mu[] = {0.5, -1, 0}, ls[] = {-0.5, 0, 0.3}, x[] = {1, -1, 2};
  for (int c = 0; c < 3; ++c) {
    const double s = std::exp(ls[c]);
    expected += -0.5 * std::pow((x[c] - mu[c]) / s, 2) - std::log(s) - 0.5 * std::log(2 * std::numbers::pi);
  }
  EXPECT_NEAR(gaussian_log_prob(mean, log_std, a).item<double>(), expected, 1e-5);
  double entropy = 0;
  for (double v : ls) entropy += 0.5 * std::log(2 * std::numbers::pi * std::exp(1.0)) + v;
  EXPECT_NEAR(gaussian_entropy(log_std).item<double>(), entropy, 1e-5);
}

TEST(Surrogate, ClipsRatiosOnTheRightSide) {
  // Ratios 1.5, 0.5, 1.1 with advantages +1, -1, +2 and epsilon 0.2:
  // min(1.5, 1.2) = 1.2; min(-0.5, -0.8) = -0.8; min(2.2, 2.2) = 2.2.
  const torch::Tensor old_lp = torch::zeros({3});
  const torch::Tensor lp = torch::log(torch::tensor({1.5f, 0.5f, 1.1f}));
  const torch::Tensor adv = torch::tensor({1.0f, -1.0f, 2.0f});
  EXPECT_NEAR(clipped_surrogate_loss(lp, old_lp, adv, 0.2).item<double>(), -(1.2 - 0.8 + 2.2) / 3, 1e-5);
}

TEST(VectorTanh, MatchesTheExactValueAtEveryLengthAndInPlace) {
  // Lengths around every vector width (4, 8, 16) exercise the vector loop and its tail.
  for (const std::size_t n : {0UL, 1UL, 3UL, 4UL, 5UL, 8UL, 15UL, 16UL, 17UL, 33UL, 1000UL}) {
    std::vector<float> x(n), y(n, 7.0f);
    for (std::size_t k = 0; k < n; ++k) x[k] = 12.0f * std::sin(0.7f * static_cast<float>(k)) - 0.5f;
    vector_tanh(x, y);
    for (std::size_t k = 0; k < n; ++k) {
      ASSERT_NEAR(y[k], std::tanh(static_cast<double>(x[k])), 1e-7) << "x = " << x[k] << ", n = " << n;
    }
    vector_tanh(x, x);
    EXPECT_EQ(x, y) << "in place, n = " << n;
  }
  std::vector<float> edges = {0.0f, -0.0f, 1e-30f, 40.0f, -40.0f, INFINITY, -INFINITY, NAN};
  vector_tanh(edges, edges);
  EXPECT_EQ(edges[0], 0.0f);
  EXPECT_FLOAT_EQ(edges[2], 1e-30f);
  EXPECT_EQ(edges[3], 1.0f);
  EXPECT_EQ(edges[4], -1.0f);
  EXPECT_EQ(edges[5], 1.0f);
  EXPECT_EQ(edges[6], -1.0f);
  EXPECT_TRUE(std::isnan(edges[7]));
}

TEST(TanhActivation, ValuesAndGradientsAreLibtorchsTanh) {
  torch::manual_seed(3);
  const torch::Tensor x = (torch::randn({37, 5}) * 3).requires_grad_();
  const torch::Tensor weights = torch::randn({37, 5});
  (tanh_activation(x) * weights).sum().backward();
  const torch::Tensor ours = x.grad().clone();
  x.mutable_grad().reset();
  (torch::tanh(x) * weights).sum().backward();
  EXPECT_TRUE(torch::allclose(tanh_activation(x), torch::tanh(x), 0, 1e-6));
  EXPECT_TRUE(torch::allclose(ours, x.grad(), 0, 1e-6));
  // A view that is not contiguous, and a type vector_tanh does not take.
  const torch::Tensor strided = torch::randn({6, 8}).t();
  EXPECT_TRUE(torch::allclose(tanh_activation(strided), torch::tanh(strided), 0, 1e-6));
  const torch::Tensor wide = torch::randn({9}, torch::kDouble);
  EXPECT_TRUE(torch::equal(tanh_activation(wide), torch::tanh(wide)));
}

TEST(Critics, EvaluatedTogetherEachGivesItsOwnDenormalisedValue) {
  // values() evaluates every critic on one input, a minibatch at a time; each row must be
  // that critic's own denormalised output, for one, two and three hidden layers.
  for (int layers : {1, 2, 3}) {
    LearnSettings s;
    s.hidden = 8;
    s.layers = layers;
    s.minibatch = 4;  // 10 rows: chunks of 4, 4 and 2
    auto method = make_method(s, 4);
    torch::manual_seed(2);
    PpoLearner learner(s, *method, 6, 6);
    for (int k = 0; k < 3; ++k) learner.normalizers()[k].update(torch::randn({32}) * (3.0 + k) + k);
    const torch::Tensor input = torch::randn({10, 6});
    const torch::Tensor values = learner.values(input);
    ASSERT_EQ(values.sizes(), (std::vector<long>{3, 10})) << layers << " layers";
    torch::NoGradGuard no_grad;
    for (int k = 0; k < 3; ++k) {
      Mlp critic = learner.critics()[k];
      const torch::Tensor alone = learner.normalizers()[k].denormalize(critic->forward(input).squeeze(-1));
      EXPECT_TRUE(torch::allclose(values[k], alone, 1e-5, 1e-5)) << "critic " << k << ", " << layers << " layers";
    }
  }
}

TEST(ValueNormalizer, RoundTripsAndTracksStatistics) {
  ValueNormalizer norm;
  const torch::Tensor x = torch::tensor({1.0f, 2.0f, 3.0f, 10.0f});
  norm.update(x.slice(0, 0, 2));
  norm.update(x.slice(0, 2, 4));
  EXPECT_NEAR(norm.mean(), 4.0, 1e-9);
  EXPECT_NEAR(norm.variance(), (9 + 4 + 1 + 36) / 4.0, 1e-9);
  EXPECT_TRUE(torch::allclose(norm.denormalize(norm.normalize(x)), x, 1e-5, 1e-5));
  ValueNormalizer copy;
  copy.load_state(norm.state());
  EXPECT_TRUE(torch::allclose(copy.normalize(x), norm.normalize(x)));
}

TEST(Standardize, KeepsItsStatistics) {
  const Standardized s = standardize(torch::tensor({1.0f, 3.0f}));
  EXPECT_NEAR(s.mean, 2.0, 1e-9);
  EXPECT_NEAR(s.std, std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(s.values[1].item<double>(), 1 / std::sqrt(2.0), 1e-6);
}

/// A batch in which module 0's mean-field advantage equals the global advantage and
/// module 1's is its negative, so raising alpha_0 (and lowering alpha_1) raises J_G.
SampleBatch constructed_batch(int samples, int obs) {
  torch::manual_seed(3);
  SampleBatch b;
  b.observations = torch::randn({samples, obs});
  b.raw_actions = torch::randn({samples, 3}) * 0.5;
  b.log_probs = torch::full({samples}, -2.0f);
  b.modules = torch::arange(samples, torch::kLong).remainder(2);
  b.noise = torch::zeros({samples});
  const torch::Tensor own = torch::randn({samples});
  const torch::Tensor global = torch::randn({samples});
  const torch::Tensor sign = 1 - 2 * b.modules.to(torch::kFloat);
  b.advantages = {own, global * sign, global};
  b.critic_input = b.observations;
  for (int k = 0; k < 3; ++k) {
    b.returns.push_back(torch::zeros({samples}));
    b.old_values.push_back(torch::zeros({samples}));
  }
  return b;
}

/// APPO's alpha after `iterations` updates on `batch`, each with the stored log-probs of
/// the actor as it then is (so the batch is always the behaviour policy's own).
torch::Tensor alpha_after_update(MetaEstimator estimator, SampleBatch batch, int modules = 2,
                                 int iterations = 1, double meta_lr = LearnSettings{}.meta_lr) {
  LearnSettings s;
  s.algo = Algorithm::appo;
  s.meta_estimator = estimator;
  s.meta_lr = meta_lr;
  s.hidden = 16;
  s.epochs = 1;
  s.meta_epochs = 1;
  s.minibatch = static_cast<int>(batch.size());
  auto method = make_method(s, modules);
  torch::manual_seed(1);
  PpoLearner learner(s, *method, static_cast<int>(batch.observations.size(1)), static_cast<int>(batch.observations.size(1)));
  Rng rng(5);
  for (int k = 0; k < iterations; ++k) {
    {
      torch::NoGradGuard no_grad;
      batch.log_probs = gaussian_log_prob(learner.actor()->mean(batch.observations), learner.actor()->log_std(),
                                          batch.raw_actions);
    }
    learner.update(batch, rng);
  }
  return torch::tanh(method->coordination_parameters()[0]).detach();
}

TEST(MetaStep, ExactEstimatorRaisesAlphaWhereItHelpsTheGlobalObjective) {
  const torch::Tensor alpha = alpha_after_update(MetaEstimator::exact, constructed_batch(512, 6));
  EXPECT_GT(alpha[0].item<double>(), 0.0);
  EXPECT_LT(alpha[1].item<double>(), 0.0);
}

TEST(MetaStep, DrivesAlphaPastHalfWhereHelpingPaysAndBelowMinusHalfWhereItHurts) {
  // Module 0's neighbours gain exactly what the population gains (A^MF = A^G): helping
  // them is what raises J_G. Module 1's neighbours gain what the population loses. The
  // default estimator (auto: per-sample for APPO) must settle both within 40 iterations.
  const torch::Tensor alpha = alpha_after_update(MetaEstimator::automatic, constructed_batch(512, 6), 2, 40, 0.05);
  EXPECT_GT(alpha[0].item<double>(), 0.5);
  EXPECT_LT(alpha[1].item<double>(), -0.5);
}

TEST(MetaStep, MeanWeightIsTheNewObjectivesGradientDottedWithTheOldScore) {
  // One minibatch of the whole batch: the mean of the per-sample weights s_t must be
  // <-grad L_new(theta_{k+1}), grad mean log pi_old>, here computed by plain autograd.
  LearnSettings s;
  s.algo = Algorithm::appo;
  s.hidden = 16;
  s.epochs = 1;
  s.meta_epochs = 1;
  SampleBatch b = constructed_batch(512, 6);
  s.minibatch = static_cast<int>(b.size());
  auto method = make_method(s, 2);
  torch::manual_seed(1);
  const int obs = static_cast<int>(b.observations.size(1));
  PpoLearner learner(s, *method, obs, obs);
  Actor before(obs, s.hidden, s.layers, std::vector<double>{s.log_std_init, s.log_std_init, s.link_log_std_init});
  {
    torch::NoGradGuard no_grad;
    const auto from = learner.actor()->parameters();
    auto to = before->parameters();
    for (std::size_t k = 0; k < from.size(); ++k) to[k].copy_(from[k]);
    b.log_probs = gaussian_log_prob(before->mean(b.observations), before->log_std(), b.raw_actions);
  }
  Rng rng(5);
  const double weight = learner.update(b, rng)["meta_weight"].get<double>();

  Actor& after = learner.actor();
  const torch::Tensor l_new = clipped_surrogate_loss(gaussian_log_prob(after->mean(b.observations), after->log_std(),
                                                                       b.raw_actions),
                                                     b.log_probs, standardize(b.advantages[2]).values, s.clip);
  const auto g_new = torch::autograd::grad({l_new}, after->parameters());
  const torch::Tensor old_mean_log_prob =
      gaussian_log_prob(before->mean(b.observations), before->log_std(), b.raw_actions).mean();
  const auto g_old = torch::autograd::grad({old_mean_log_prob}, before->parameters());
  double expected = 0;
  for (std::size_t k = 0; k < g_new.size(); ++k) expected -= (g_new[k] * g_old[k]).sum().item<double>();
  ASSERT_NE(expected, 0.0);
  EXPECT_NEAR(weight, expected, 1e-4 * std::abs(expected));
}

TEST(MetaStep, EstimatorsAgreeInSignWithHomogeneousAlpha) {
  // One alpha shared by every sample and a constant A^MF: the per-sample estimator's
  // sum_t s_t A^MF equals the factorised n mean(s) A^MF, so the double-backward weights
  // and CoPO's dot product must move alpha the same way, and flipping A^MF flips it.
  std::vector<double> exact, copo;
  for (float level : {1.0f, -1.0f}) {
    SampleBatch b = constructed_batch(512, 6);
    b.modules = torch::zeros({b.size()}, torch::kLong);
    b.advantages[1] = torch::full({b.size()}, level);
    exact.push_back(alpha_after_update(MetaEstimator::exact, b, 1)[0].item<double>());
    copo.push_back(alpha_after_update(MetaEstimator::copo, b, 1)[0].item<double>());
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_NE(exact[k], 0.0);
    EXPECT_EQ(exact[k] > 0, copo[k] > 0) << "level " << (k == 0 ? 1 : -1);
  }
  EXPECT_NE(exact[0] > 0, exact[1] > 0);
}

}  // namespace

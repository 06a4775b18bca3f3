// What each method changes in the PPO core (SPEC §8), against hand computations: the
// advantage the actor sees, the reward each critic learns, the done flags GAE gets, and
// gradient clipping that does not depend on how many critics a method has.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "learn/gae.hpp"
#include "learn/learn_settings.hpp"
#include "learn/method.hpp"
#include "learn/ppo.hpp"

namespace {

using namespace ffr;

LearnSettings algo(const std::string& name, double alpha = 0) {
  LearnSettings s;
  s.algo = parse_name<Algorithm>("algo", name);
  s.alpha = alpha;
  return s;
}

struct Advantages {
  std::vector<torch::Tensor> per_critic;
  torch::Tensor modules, noise;
  torch::Tensor policy(const Method& m) const { return m.policy_advantage({per_critic, modules, noise}); }
};

/// Four samples of modules 0, 1, 1, 0 with A = (1, 2, 3, 4) and A^MF = (10, 20, 30, 40).
Advantages four_samples() {
  return {{torch::tensor({1.0f, 2.0f, 3.0f, 4.0f}), torch::tensor({10.0f, 20.0f, 30.0f, 40.0f}), torch::zeros({4})},
          torch::tensor({0L, 1L, 1L, 0L}),
          torch::zeros({4})};
}

TEST(Methods, FixedAlphaChangesTheAdvantageTheActorSees) {
  const Advantages in = four_samples();
  const auto selfish = make_method(algo("fixed-alpha", 0.0), 2);
  const auto altruist = make_method(algo("fixed-alpha", 0.5), 2);
  EXPECT_TRUE(torch::allclose(in.policy(*selfish), in.per_critic[0]));
  EXPECT_TRUE(torch::allclose(in.policy(*altruist), torch::tensor({6.0f, 12.0f, 18.0f, 24.0f})));  // A + 0.5 A^MF
  EXPECT_TRUE(altruist->coordination_parameters().empty()) << "a fixed alpha has no meta step";
}

TEST(Methods, AppoAltruismAdvantageIsIndexedByModule) {
  const auto appo = make_method(algo("appo"), 2);
  {
    torch::NoGradGuard no_grad;
    appo->coordination_parameters()[0].copy_(torch::tensor({std::atanh(0.5f), std::atanh(-0.25f)}));
  }
  // (7): A^AS_t = A_t + alpha_{i(t)} A^MF_t with alpha = (0.5, -0.25).
  const torch::Tensor expected = torch::tensor({1 + 5.0f, 2 - 5.0f, 3 - 7.5f, 4 + 20.0f});
  EXPECT_TRUE(torch::allclose(four_samples().policy(*appo), expected, 1e-5, 1e-5));
  EXPECT_TRUE(appo->per_sample_meta_gradient()) << "APPO's default estimator is the per-sample one";
  EXPECT_FALSE(make_method(algo("copo"), 2)->per_sample_meta_gradient()) << "CoPO keeps its factorised form";
}

TEST(Methods, CopoMixesWithTheClippedLcfButKeepsTheGradient) {
  const auto copo = make_method(algo("copo"), 2);
  {
    torch::NoGradGuard no_grad;
    auto p = copo->coordination_parameters();
    p[0].fill_(std::atanh(0.5));  // mu = 0.5
    p[1].fill_(0.0);              // sigma = 1
  }
  Advantages in = four_samples();
  // Draws z = mu + sigma eps = 0.5, 2.5 (clipped to 1), -2.5 (clipped to -1), 1.
  in.noise = torch::tensor({0.0f, 2.0f, -3.0f, 0.5f});
  const torch::Tensor mixed = in.policy(*copo);
  const double c = std::cos(std::numbers::pi / 4), s = std::sin(std::numbers::pi / 4);
  const torch::Tensor expected = torch::tensor({static_cast<float>(c * 1 + s * 10), 20.0f, -30.0f, 40.0f});
  EXPECT_TRUE(torch::allclose(mixed, expected, 1e-4, 1e-4)) << mixed;
  // The meta step still moves mu through a clipped draw (straight through the clip).
  const torch::Tensor grad = torch::autograd::grad({mixed[1]}, {copo->coordination_parameters()[0]})[0];
  EXPECT_NE(grad.item<double>(), 0.0);
}

TEST(Methods, Ippo2FallsBackToTheModulesOwnReward) {
  EXPECT_EQ(make_method(algo("ippo2"), 2)->critics()[0].reward, RewardSignal::mean_field_or_own);
  EXPECT_EQ(make_method(algo("ippo1"), 2)->critics()[0].reward, RewardSignal::own);
  EXPECT_EQ(reward_for(RewardSignal::mean_field_or_own, 1.0f, 2.0f, 3.0f, true), 2.0f);
  EXPECT_EQ(reward_for(RewardSignal::mean_field_or_own, 1.0f, 2.0f, 3.0f, false), 1.0f);
  EXPECT_EQ(reward_for(RewardSignal::mean_field, 1.0f, 2.0f, 3.0f, false), 2.0f);
  EXPECT_EQ(reward_for(RewardSignal::own, 1.0f, 2.0f, 3.0f, true), 1.0f);
  EXPECT_EQ(reward_for(RewardSignal::global, 1.0f, 2.0f, 3.0f, true), 3.0f);
}

TEST(Methods, CriticInputIsTheObservationExactlyWhenTheMethodSaysSo) {
  // The trainer stores and gathers one tensor for both when critic_input_is_observation():
  // then critic_input must write the observation, and otherwise something else.
  const int modules = 3, obs = 4;
  std::vector<float> observations(modules * obs), actions(modules * 3);
  for (std::size_t k = 0; k < observations.size(); ++k) observations[k] = 0.5f + static_cast<float>(k);
  for (std::size_t k = 0; k < actions.size(); ++k) actions[k] = -0.25f * static_cast<float>(k);
  const std::vector<ModuleMask> neighbours = {0b010, 0b101, 0b010};
  const RolloutState state{observations, actions, neighbours, obs, modules};
  for (const char* name : {"appo", "fixed-alpha", "ippo1", "ippo2", "mfppo", "copo"}) {
    const auto m = make_method(algo(name), modules);
    std::vector<float> input(static_cast<std::size_t>(m->critic_input_size(obs)));
    m->critic_input(state, 1, input);
    const std::vector<float> own(observations.begin() + obs, observations.begin() + 2 * obs);
    EXPECT_EQ(input == own, m->critic_input_is_observation()) << name;
  }
}

TEST(Methods, TruncationBootstrapsAndTerminationDoesNot) {
  EXPECT_FALSE(ends_return(true, true, false)) << "an episode cut at T_max goes on in the bootstrap value";
  EXPECT_TRUE(ends_return(true, false, false));
  EXPECT_TRUE(ends_return(false, false, true)) << "a module that terminated has no future";
  EXPECT_FALSE(ends_return(false, false, false));
  // What GAE makes of the two flags on one step with r = 1, V = 2 and V' = 5.
  const std::vector<float> reward = {1}, values = {2, 5};
  std::vector<float> adv(1), ret(1);
  const float truncated = ends_return(true, true, false), terminated = ends_return(true, false, false);
  compute_gae(reward, values, std::vector<float>{truncated}, 1, 1, 0.9, 0.95, adv, ret);
  EXPECT_NEAR(adv[0], 1 + 0.9 * 5 - 2, 1e-6);
  compute_gae(reward, values, std::vector<float>{terminated}, 1, 1, 0.9, 0.95, adv, ret);
  EXPECT_NEAR(adv[0], 1 - 2, 1e-6);
}

/// The actor's parameters after one update of `method` on a fixed batch with a tight
/// gradient-norm limit.
std::vector<torch::Tensor> actor_after_update(const std::string& method) {
  LearnSettings s = algo(method);
  s.hidden = 16;
  s.epochs = 3;
  s.minibatch = 64;
  s.max_grad_norm = 0.01;
  const auto m = make_method(s, 2);
  const int critics = static_cast<int>(m->critics().size());
  torch::manual_seed(11);
  SampleBatch b;
  b.observations = torch::randn({256, 5});
  b.raw_actions = torch::randn({256, 3});
  b.log_probs = torch::full({256}, -3.0f);
  b.modules = torch::arange(256, torch::kLong).remainder(2);
  b.noise = torch::zeros({256});
  b.critic_input = b.observations;
  for (int k = 0; k < critics; ++k) {
    b.advantages.push_back(k == 0 ? torch::randn({256}) : torch::zeros({256}));
    b.returns.push_back(torch::randn({256}) * 100);  // large value errors: the critics' norms dwarf the actor's
    b.old_values.push_back(torch::zeros({256}));
  }
  torch::manual_seed(1);
  PpoLearner learner(s, *m, 5, 5);
  Rng rng(3);
  learner.update(b, rng);
  std::vector<torch::Tensor> out;
  for (const torch::Tensor& p : learner.actor()->parameters()) out.push_back(p.detach().clone());
  return out;
}

TEST(Methods, GradientClippingIsPerNetworkSoCriticsDoNotShrinkTheActorsStep) {
  // IPPO-1 has one critic, fixed alpha = 0 three; their actors see the same advantage, so
  // with per-network clipping they take identical steps.
  const auto one = actor_after_update("ippo1");
  const auto three = actor_after_update("fixed-alpha");
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k) EXPECT_TRUE(torch::allclose(one[k], three[k], 1e-6, 1e-7)) << k;
}

TEST(LearnSettings, AStoredRunWithoutASettingAddedSinceReadsAsItRan) {
  // Runs stored before reward.c_b (or c_a) existed trained without it: they read back 0, not
  // today's default, while a stored value, and a user's settings file, keep theirs.
  nlohmann::json old = run_settings_to_json(RunSettings{});
  ASSERT_EQ(old["reward"]["c_b"], 3.0) << "the default this test is about";
  ASSERT_EQ(old["reward"]["c_a"], 0.05);
  old["reward"].erase("c_b");
  EXPECT_EQ(run_settings_from_json(with_settings_added_since(old)).env.reward.c_b, 0.0);
  EXPECT_EQ(run_settings_from_json(old).env.reward.c_b, 3.0) << "a settings file without it gets the default";
  old["reward"]["c_b"] = 2.5;
  EXPECT_EQ(run_settings_from_json(with_settings_added_since(old)).env.reward.c_b, 2.5);
  old["reward"].erase("c_a");
  EXPECT_EQ(run_settings_from_json(with_settings_added_since(old)).env.reward.c_a, 0.0) << "nor reward.c_a";
  EXPECT_EQ(with_settings_added_since(nlohmann::json::array()), nlohmann::json::array()) << "left for the reader to refuse";
}

TEST(LearnSettings, RetiredHorizonIsAcceptedAndDropped) {
  // Checkpoints written while learn.horizon existed name it; they still load.
  nlohmann::json old = run_settings_to_json(RunSettings{});
  old["learn"]["horizon"] = 64;
  const RunSettings s = run_settings_from_json(old);
  EXPECT_FALSE(run_settings_to_json(s)["learn"].contains("horizon"));
  EXPECT_EQ(run_settings_to_json(s), run_settings_to_json(RunSettings{}));
  // Any other unknown learner key is still an error naming it.
  old["learn"]["horizon_typo"] = 1;
  EXPECT_THROW(run_settings_from_json(old), Error);
}

TEST(LearnSettings, NamedChoicesParseOnceAndUnknownNamesAreRefusedByName) {
  EXPECT_EQ(value_named<Algorithm>("fixed-alpha"), Algorithm::fixed_alpha);
  EXPECT_EQ(value_named<Algorithm>("mfppo"), Algorithm::mfppo);
  EXPECT_EQ(value_named<Algorithm>("APPO"), std::nullopt) << "names are case-sensitive";
  EXPECT_EQ(value_named<MetaEstimator>("auto"), MetaEstimator::automatic);
  EXPECT_EQ(name_of(MetaEstimator::exact), "exact");
  EXPECT_EQ(name_choices<BaseController>(), "none or greedy");
  for (const Algorithm a : {Algorithm::appo, Algorithm::ippo1, Algorithm::ippo2, Algorithm::mfppo, Algorithm::copo,
                            Algorithm::fixed_alpha}) {
    EXPECT_EQ(value_named<Algorithm>(name_of(a)), a) << name_of(a);
  }
  // Settings are written by name and read back.
  LearnSettings s;
  s.algo = Algorithm::fixed_alpha;
  s.meta_estimator = MetaEstimator::copo;
  const nlohmann::json written = run_settings_to_json({EnvSettings{}, s});
  EXPECT_EQ(written["learn"]["algo"], "fixed-alpha");
  EXPECT_EQ(written["learn"]["meta_estimator"], "copo");
  EXPECT_EQ(written["learn"]["base"], "greedy");
  const LearnSettings read = run_settings_from_json(written).learn;
  EXPECT_EQ(read.algo, Algorithm::fixed_alpha);
  EXPECT_EQ(read.meta_estimator, MetaEstimator::copo);
  const auto message = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json j = written;
    j["learn"][key] = value;
    try {
      run_settings_from_json(j);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("algo", "APPO"),
            "setting 'learn.algo' = 'APPO' is unknown: use appo, ippo1, ippo2, mfppo, copo or fixed-alpha");
  EXPECT_EQ(message("meta_estimator", "exakt"), "setting 'learn.meta_estimator' = 'exakt' is unknown: use auto, copo or exact");
  EXPECT_EQ(message("algo", 2), "setting 'learn.algo' must be one of appo, ippo1, ippo2, mfppo, copo or fixed-alpha, got 2");
}

}  // namespace

// Residual control (learn.base = greedy, SPEC §8): an untrained residual policy is the
// greedy controller bit for bit, in libtorch and exported; the critic warm-up freezes the
// actor; a run starts from another run's networks (learn.init_from) at another N, and a
// mismatched layout or base is refused with both sides named.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "deploy/greedy_law.hpp"
#include "deploy/policy_file.hpp"
#include "env/base_controller.hpp"
#include "env/controller.hpp"
#include "env/env.hpp"
#include "env/rollout.hpp"
#include "env/task.hpp"
#include "error_of.hpp"
#include "learn/policy.hpp"
#include "learn/policy_export.hpp"
#include "learn/trainer.hpp"
#include "scratch.hpp"
#include "tiny_training.hpp"

namespace {

using namespace ffr;
namespace fs = std::filesystem;
using ffr::test::error_of;
using ::testing::HasSubstr;

fs::path scratch(const std::string& name) { return test::scratch_dir("residual", name); }

RunSettings tiny(const std::string& algo, const std::string& base, int modules) {
  RunSettings s = test::tiny_training(algo);
  s.env.task.modules = modules;
  s.learn.base = parse_name<BaseController>("base", base);
  return s;
}

/// A saved, untrained run of `settings` in a fresh folder.
fs::path untrained(const RunSettings& settings, const std::string& name) {
  const fs::path dir = scratch(name);
  Trainer t(settings, 5, dir.string());
  t.save_checkpoint();
  return dir;
}

std::vector<torch::Tensor> parameters_of(const std::vector<torch::Tensor>& from) {
  std::vector<torch::Tensor> out;
  for (const auto& p : from) out.push_back(p.detach().clone());
  return out;
}

bool all_equal(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!torch::equal(a[k], b[k])) return false;
  }
  return true;
}

TEST(Residual, UntrainedResidualPolicyActsExactlyAsGreedyInTorchAndExported) {
  for (const std::string algo : {"appo", "ippo1", "ippo2", "mfppo", "copo"}) {
    const RunSettings s = tiny(algo, "greedy", 12);
    const fs::path dir = untrained(s, "untrained_" + algo);
    PolicyController policy(dir.string(), true, 0);
    deploy::Policy exported;
    const std::vector<unsigned char> bytes = deploy::serialize(export_policy(policy, 0));
    ASSERT_EQ(exported.load(bytes.data(), bytes.size()), deploy::Status::ok);
    EXPECT_EQ(exported.base(), 1);

    auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
    Env env(task, s.env);
    GreedyController greedy;
    std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize), expected(actions.size()),
        on_board(Env::kActionSize);
    long compared = 0, differing = 0;
    EpisodeHooks hooks;
    hooks.before_step = [&](const Env& e, std::span<const float> chosen) {
      greedy.act(e, expected);
      const std::size_t o = static_cast<std::size_t>(e.observation_size());
      for (int i = 0; i < e.size(); ++i) {
        exported.act(e.observations().data() + i * o, on_board.data());
        for (int c = 0; c < Env::kActionSize; ++c, ++compared) {
          const std::size_t k = static_cast<std::size_t>(i) * Env::kActionSize + c;
          differing += chosen[k] != expected[k] || on_board[c] != expected[k];
        }
      }
    };
    for (std::uint64_t seed = 1; seed <= 2; ++seed) run_episode(env, policy, seed, actions, hooks);
    EXPECT_GT(compared, 1000) << algo;
    EXPECT_EQ(differing, 0) << algo << ": of " << compared << " action components";

    // The same episodes score the same.
    GreedyController fresh;
    const RolloutResult by_policy = run_rollout(task, s.env, policy, {2, 9, false}, false);
    const RolloutResult by_greedy = run_rollout(task, s.env, fresh, {2, 9, false}, false);
    EXPECT_EQ(by_policy.summary.congruence.mean, by_greedy.summary.congruence.mean) << algo;
    EXPECT_EQ(by_policy.summary.conflict_rate.mean, by_greedy.summary.conflict_rate.mean) << algo;
    fs::remove_all(dir);
  }
}

TEST(Residual, ResidualTrainingStartsWhereGreedyIsAndTheUntrainedPolicyDoesNot) {
  Trainer residual(tiny("ippo1", "greedy", 6), 3, scratch("start_residual").string());
  Trainer scratch_run(tiny("ippo1", "none", 6), 3, scratch("start_none").string());
  const double with_base = residual.iterate()["MC"].get<double>();
  const double without = scratch_run.iterate()["MC"].get<double>();
  EXPECT_GE(with_base, 90.0) << "the first rollout already builds the shape: sampled corrections are small";
  EXPECT_LT(without, with_base - 20.0);
  fs::remove_all(scratch("start_residual"));
  fs::remove_all(scratch("start_none"));
}

TEST(Residual, TheResidualStdIsASettingOfItsOwn) {
  RunSettings s = tiny("ippo1", "greedy", 6);
  s.learn.residual_log_std_init = -2.0;
  s.learn.residual_link_log_std_init = -3.0;
  Trainer t(s, 1, scratch("std").string());
  const torch::Tensor log_std = t.learner().actor()->log_std();
  EXPECT_FLOAT_EQ(log_std[0].item<float>(), -2.0f);
  EXPECT_FLOAT_EQ(log_std[2].item<float>(), -3.0f);
  s.learn.base = BaseController::none;
  Trainer plain(s, 1, scratch("std_none").string());
  EXPECT_FLOAT_EQ(plain.learner().actor()->log_std()[0].item<float>(), static_cast<float>(s.learn.log_std_init));
}

TEST(Residual, CriticWarmupFreezesTheActorAndTrainsTheCritics) {
  for (const std::string algo : {"appo", "ippo1"}) {
    RunSettings s = tiny(algo, "greedy", 6);
    s.learn.critic_warmup = 1;
    Trainer t(s, 2, scratch("warmup_" + algo).string());
    const auto actor0 = parameters_of(t.learner().actor()->parameters());
    const auto critic0 = parameters_of(t.learner().critics()[0]->parameters());
    const auto coordination0 = parameters_of(t.method().coordination_parameters());
    t.iterate();
    EXPECT_TRUE(all_equal(actor0, parameters_of(t.learner().actor()->parameters()))) << algo;
    EXPECT_TRUE(all_equal(coordination0, parameters_of(t.method().coordination_parameters()))) << algo;
    EXPECT_FALSE(all_equal(critic0, parameters_of(t.learner().critics()[0]->parameters()))) << algo;
    t.iterate();
    EXPECT_FALSE(all_equal(actor0, parameters_of(t.learner().actor()->parameters()))) << algo << ": after the warm-up";
  }
}

TEST(Residual, TheLogStdScheduleCapsTheNoiseAsTheStepsGo) {
  RunSettings s = tiny("ippo1", "greedy", 6);
  s.learn.residual_log_std_init = -1.0;
  s.learn.residual_link_log_std_init = -3.0;
  s.learn.log_std_final = -2.0;
  s.learn.log_std_decay_steps = 1;  // past the end of the schedule after the first iteration
  Trainer t(s, 1, scratch("schedule").string());
  t.iterate();
  const torch::Tensor log_std = t.learner().actor()->log_std();
  EXPECT_LE(log_std[0].item<float>(), -2.0f);
  EXPECT_LE(log_std[1].item<float>(), -2.0f);
  EXPECT_LE(log_std[2].item<float>(), -3.0f) << "a component that starts below the final value keeps its start";
  EXPECT_DOUBLE_EQ(t.history().back()["log_std"].get<double>(), log_std.mean().item<double>());

  s.learn.log_std_decay_steps = 1'000'000'000;  // barely started: the ceiling is the start
  Trainer slow(s, 1, scratch("schedule_slow").string());
  slow.iterate();
  EXPECT_GT(slow.learner().actor()->log_std()[0].item<float>(), -1.01f);
}

TEST(Residual, InitFromCopiesTheNetworksAcrossModuleCounts) {
  RunSettings s12 = tiny("appo", "greedy", 12);
  const fs::path source = scratch("init_source");
  {
    Trainer t(s12, 4, source.string());
    t.iterate();
    t.save_checkpoint();
  }
  PolicyController trained(source.string(), true, 0);
  Trainer target(tiny("appo", "greedy", 6), 8, scratch("init_target").string());
  fs::remove_all(scratch("init_target"));
  const InitializedParts parts = target.init_from(source.string() + "/checkpoint.pt");
  EXPECT_TRUE(parts.critics);
  EXPECT_FALSE(parts.coordination) << "12 modules' alphas do not fit 6 modules";
  EXPECT_TRUE(
      all_equal(parameters_of(trained.actor()->parameters()), parameters_of(target.learner().actor()->parameters())));

  Trainer other_method(tiny("mfppo", "greedy", 12), 8, scratch("init_mfppo").string());
  EXPECT_FALSE(other_method.init_from(source.string() + "/checkpoint.pt").critics)
      << "MFPPO's critics read another input";

  Trainer same(tiny("appo", "greedy", 12), 8, scratch("init_same").string());
  EXPECT_TRUE(same.init_from(source.string() + "/checkpoint.pt").coordination);
  fs::remove_all(source);
}

TEST(Residual, InitFromRefusesAnotherLayoutOrBaseNamingBoth) {
  const fs::path source = untrained(tiny("ippo1", "greedy", 6), "refuse_source");
  const std::string path = source.string() + "/checkpoint.pt";
  RunSettings fewer = tiny("ippo1", "greedy", 6);
  fewer.env.observation.neighbours = 4;
  Trainer t(fewer, 1, scratch("refuse_layout").string());
  try {
    t.init_from(path);
    ADD_FAILURE() << "a layout mismatch was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("observes 77 values per module but this run observes 45"));
  }
  Trainer plain(tiny("ippo1", "none", 6), 1, scratch("refuse_base").string());
  try {
    plain.init_from(path);
    ADD_FAILURE() << "a base mismatch was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("learn.base = greedy but this run has none"));
  }
  fs::remove_all(source);
}

TEST(Residual, ACheckpointWrittenBeforeResidualControlActsAlone) {
  const RunSettings s = tiny("ippo1", "none", 6);
  const fs::path dir = scratch("before_residual");
  Trainer t(s, 1, dir.string());
  CheckpointInfo info{1, 0, 0, 0.0, 77, 6, run_settings_to_json(s), "", {}, {}};
  info.settings["learn"].erase("base");
  std::ostringstream rng;
  rng << Rng(1);
  info.rng_state = rng.str();
  write_checkpoint((dir / "checkpoint.pt").string(), info, t.learner());
  PolicyController old(dir.string(), true, 0);
  EXPECT_EQ(old.settings().learn.base, BaseController::none)
      << "not today's default, " << name_of(LearnSettings{}.base);
  fs::remove_all(dir);
}

TEST(Residual, AnUntrainedPolicyOnAGentlerBaseActsAsTheLawWithThatTuning) {
  RunSettings s = tiny("appo", "greedy", 12);
  s.learn.base_loaded_gain = 0.4;
  s.learn.base_speed_lead = 0.5;
  s.learn.base_approach_gain = 3.0;
  s.learn.base_closing_cap = 0.2;
  s.learn.base_loaded_hold = 0.5;
  s.learn.base_loaded_hold_seated = 0.5;
  const fs::path dir = untrained(s, "untrained_gentle");
  PolicyController policy(dir.string(), true, 0);
  EXPECT_EQ(policy.settings().learn.base_loaded_gain, 0.4) << "the gain is read back from the run";
  EXPECT_EQ(policy.settings().learn.base_speed_lead, 0.5) << "and the lead";
  EXPECT_EQ(policy.settings().learn.base_approach_gain, 3.0) << "and the approach gain";
  EXPECT_EQ(policy.settings().learn.base_closing_cap, 0.2) << "and the closing cap";
  EXPECT_EQ(policy.settings().learn.base_loaded_hold, 0.5) << "and the loaded hold";
  EXPECT_EQ(policy.settings().learn.base_loaded_hold_seated, 0.5) << "and its share on the target parent";
  deploy::Policy exported;
  const std::vector<unsigned char> bytes = deploy::serialize(export_policy(policy, 0));
  ASSERT_EQ(exported.load(bytes.data(), bytes.size()), deploy::Status::ok);

  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  Env env(task, s.env);
  const deploy::GreedyParameters gentle = greedy_parameters(s.env.world, {0.4, 0.5, 3.0, 0.2, 0.5, 0.5}),
                                 no_approach =
                                     greedy_parameters(s.env.world, {0.4, 0.5, deploy::kGreedyGain, 0.2, 0.5, 0.5}),
                                 no_cap = greedy_parameters(s.env.world, {0.4, 0.5, 3.0, 0.0, 0.5, 0.5}),
                                 no_hold = greedy_parameters(s.env.world, {0.4, 0.5, 3.0, 0.2}),
                                 plain = greedy_parameters(s.env.world);
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize), law(Env::kActionSize),
      greedy(Env::kActionSize), on_board(Env::kActionSize), no_approach_law(Env::kActionSize),
      no_cap_law(Env::kActionSize), no_hold_law(Env::kActionSize);
  long differing = 0, softer = 0, by_the_gain = 0, by_the_cap = 0, by_the_hold = 0;
  EpisodeHooks hooks;
  hooks.before_step = [&](const Env& e, std::span<const float> chosen) {
    const std::size_t o = static_cast<std::size_t>(e.observation_size());
    const std::size_t slots = static_cast<std::size_t>(s.env.observation.neighbours);
    for (int i = 0; i < e.size(); ++i) {
      const float* observation = e.observations().data() + i * o;
      deploy::greedy_action(observation, slots, gentle, law.data());
      deploy::greedy_action(observation, slots, plain, greedy.data());
      deploy::greedy_action(observation, slots, no_approach, no_approach_law.data());
      deploy::greedy_action(observation, slots, no_cap, no_cap_law.data());
      deploy::greedy_action(observation, slots, no_hold, no_hold_law.data());
      exported.act(observation, on_board.data());
      for (int c = 0; c < Env::kActionSize; ++c) {
        const std::size_t k = static_cast<std::size_t>(i) * Env::kActionSize + c;
        differing += chosen[k] != law[c] || on_board[c] != law[c];
        softer += std::abs(law[c]) < std::abs(greedy[c]);
        by_the_gain += law[c] != no_approach_law[c];
        by_the_cap += law[c] != no_cap_law[c];
        by_the_hold += law[c] != no_hold_law[c];
      }
    }
  };
  run_episode(env, policy, 1, actions, hooks);
  EXPECT_EQ(differing, 0);
  EXPECT_GT(softer, 0) << "modules start and drive more softly than under the greedy law";
  EXPECT_GT(by_the_gain, 0) << "and the approach gain changes actions that the law's own would not";
  EXPECT_GT(by_the_cap, 0) << "and so does the closing cap";
  EXPECT_GT(by_the_hold, 0) << "and so does the loaded hold";
  fs::remove_all(dir);
}

TEST(Residual, ABaseTuningOutsideItsRangeOrWithoutAGreedyBaseIsRefused) {
  RunSettings s = tiny("appo", "greedy", 6);
  struct Range {
    const char* key;  // quoted as the message quotes it, so that a key is not matched by a longer one
    double LearnSettings::*field;
    std::vector<double> outside;
    double tuned;  // inside the range and away from the greedy law's own value
  };
  const Range ranges[] = {
      {"'learn.base_loaded_gain'", &LearnSettings::base_loaded_gain, {0.0, -0.5, 1.5}, 0.4},
      {"'learn.base_speed_lead'", &LearnSettings::base_speed_lead, {-0.1, 2e3, std::nan("")}, 0.5},
      {"'learn.base_approach_gain'", &LearnSettings::base_approach_gain, {0.0, -1.0, 2e3, std::nan("")}, 3.0},
      {"'learn.base_closing_cap'", &LearnSettings::base_closing_cap, {-0.1, 2e3, std::nan("")}, 0.2},
      {"'learn.base_loaded_hold'", &LearnSettings::base_loaded_hold, {-0.1, 1.5, std::nan("")}, 1.0},
      {"'learn.base_loaded_hold_seated'", &LearnSettings::base_loaded_hold_seated, {-0.1, 1.5, std::nan("")}, 0.0}};
  for (const Range& range : ranges) {
    const double law = s.learn.*range.field;
    for (const double value : range.outside) {
      s.learn.*range.field = value;
      EXPECT_THAT(error_of([&] { validate(s.learn); }), HasSubstr(range.key)) << value;
    }
    s.learn.*range.field = range.tuned;
    EXPECT_NO_THROW(validate(s.learn)) << range.key;
    s.learn.base = BaseController::none;
    const std::string without_base = error_of([&] { validate(s.learn); });
    EXPECT_THAT(without_base, HasSubstr(range.key)) << "a tuning without a base";
    EXPECT_THAT(without_base, HasSubstr("learn.base = greedy"));
    s.learn.base = BaseController::greedy;
    s.learn.*range.field = law;
  }
}

TEST(Residual, UnknownBaseAndWarmStartOnAResidualAreRefused) {
  RunSettings s = tiny("appo", "greedy", 6);
  nlohmann::json j = run_settings_to_json(s);
  j["learn"]["base"] = "planner";
  try {
    run_settings_from_json(j);
    ADD_FAILURE() << "an unknown base accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("setting 'learn.base' = 'planner' is unknown: use none or greedy"));
  }
  s.learn.warm_start = "demos.h5";
  try {
    validate(s.learn);
    ADD_FAILURE() << "warm start on a residual policy accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("learn.warm_start"));
  }
}

}  // namespace

// Training end to end on small tasks: it learns, checkpoints round-trip, resume is exact.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "analysis/rollout_output.hpp"
#include "analysis/run_folders.hpp"
#include "core/error.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"
#include "learn/trainer.hpp"

#include "scratch.hpp"
#include "tiny_training.hpp"

namespace {

using namespace ffr;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("learn", name); }

RunSettings tiny(const std::string& algo) { return test::tiny_training(algo); }

std::vector<torch::Tensor> actor_parameters(Trainer& t) {
  std::vector<torch::Tensor> out;
  for (const auto& p : t.learner().actor()->parameters()) out.push_back(p.detach().clone());
  return out;
}

TEST(Training, ResumeEqualsAnUninterruptedRun) {
  for (const std::string algo : {"appo", "copo", "mfppo"}) {
    const fs::path a = scratch("straight_" + algo), b = scratch("resumed_" + algo);
    Trainer straight(tiny(algo), 7, a.string());
    straight.iterate();
    straight.iterate();
    {
      Trainer first(tiny(algo), 7, b.string());
      fs::create_directories(b);
      first.iterate();
      first.save_checkpoint();
    }
    auto resumed = Trainer::resume(b.string());
    EXPECT_EQ(resumed->iteration(), 1);
    resumed->iterate();
    const auto pa = actor_parameters(straight), pb = actor_parameters(*resumed);
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_TRUE(torch::equal(pa[k], pb[k])) << algo << " parameter " << k;
    for (const char* key : {"mean_return", "MC", "CR", "policy_loss", "value_loss"}) {
      EXPECT_EQ(straight.history().back()[key], resumed->history().back()[key]) << algo << " " << key;
    }
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST(Training, CheckpointRoundTripGivesIdenticalDeterministicActions) {
  const fs::path dir = scratch("roundtrip");
  Trainer t(tiny("appo"), 3, dir.string());
  fs::create_directories(dir);
  t.iterate();
  t.save_checkpoint();
  const RunSettings s = tiny("appo");
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  Env env(task, s.env);
  env.reset(11);
  PolicyController policy(dir.string(), true, observation_size(s.env.observation));
  policy.begin_episode(env, 11);
  std::vector<float> from_file(env.size() * 3);
  policy.act(env, from_file);
  torch::NoGradGuard no_grad;
  const auto obs = env.observations();
  const torch::Tensor mean =
      t.learner().actor()->mean(torch::from_blob(const_cast<float*>(obs.data()), {env.size(), env.observation_size()}))
          .clamp(-1, 1)
          .contiguous();
  for (int k = 0; k < env.size() * 3; ++k) EXPECT_EQ(from_file[k], mean.data_ptr<float>()[k]);
  fs::remove_all(dir);
}

TEST(Training, TruncatedOrForeignCheckpointGivesAClearError) {
  const fs::path dir = scratch("truncated");
  Trainer t(tiny("ippo1"), 3, dir.string());
  fs::create_directories(dir);
  t.iterate();
  t.save_checkpoint();
  const fs::path file = dir / "checkpoint.pt";
  fs::resize_file(file, fs::file_size(file) / 2);
  try {
    PolicyController p(dir.string(), true, 0);
    FAIL() << "a truncated checkpoint loaded";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("checkpoint.pt"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not a readable ffr checkpoint"));
  }
  // Found by fuzzing: libtorch crashed on two of these archives, in its unpickler (SEGV in
  // the sanitizer build) and in Adam::load (an exception through a noexcept frame:
  // terminate); the third made it allocate 14 GB for minutes, until a budget capped it.
  for (const char* name : {"regression-torch-segv-parseClassConstant.pt", "regression-adam-load-terminate.pt",
                           "regression-allocates-14-gb.pt"}) {
    const std::string crashed = std::string(FFR_SOURCE_DIR) + "/tests/fuzz/corpus/checkpoint/" + name;
    ASSERT_TRUE(fs::exists(crashed));
    try {
      PolicyController p(crashed, true, 0);
      FAIL() << "the fuzzed checkpoint " << name << " loaded";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("'" + crashed + "' is not a readable ffr checkpoint"));
    }
  }
  std::ofstream(dir / "other.pt") << "not a zip archive at all";
  EXPECT_THROW(PolicyController((dir / "other.pt").string(), true, 0), Error);
  EXPECT_THROW(Trainer::resume((dir / "missing").string()), Error);
  fs::remove_all(dir);
}

TEST(Training, CheckpointWithMalformedMetadataIsNamed) {
  // The networks are sized from the metadata, so a corrupt size must be refused before.
  const fs::path dir = scratch("meta");
  fs::create_directories(dir);
  const RunSettings s = tiny("ippo1");
  Trainer t(s, 3, dir.string());
  const std::string file = (dir / "checkpoint.pt").string();
  const CheckpointInfo good{3, 0, 0, 0.0, observation_size(s.env.observation), 6, run_settings_to_json(s), "", {}, {}};
  write_checkpoint(file, good, t.learner());
  EXPECT_NO_THROW(PolicyController(file, true, 0));
  const auto refused = [&](const CheckpointInfo& info, const std::string& fragment) {
    write_checkpoint(file, info, t.learner());
    try {
      PolicyController p(file, true, 0);
      ADD_FAILURE() << "loaded with " << fragment;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("'" + file + "' is an ffr checkpoint with malformed metadata: "));
      EXPECT_THAT(e.what(), ::testing::HasSubstr(fragment));
    }
  };
  CheckpointInfo bad = good;
  bad.modules = 0;
  refused(bad, "module count 0 outside [1, 64]");
  bad = good;
  bad.observation_size = 1 << 30;
  refused(bad, "observation size 1073741824 where its settings give");
  bad = good;
  bad.settings["learn"]["layers"] = 99;
  refused(bad, "its settings: ");
  bad = good;
  bad.settings = "not settings";
  refused(bad, "its settings: ");
  bad = good;
  bad.iteration = -1;
  refused(bad, "negative progress counts");
  fs::remove_all(dir);
}

TEST(Training, ObservationSizeMismatchIsRefused) {
  const fs::path dir = scratch("obs");
  Trainer t(tiny("ippo1"), 3, dir.string());
  fs::create_directories(dir);
  t.iterate();
  t.save_checkpoint();
  try {
    PolicyController p(dir.string(), true, 13 + 8 * 4);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("observation size"));
  }
  fs::remove_all(dir);
}

/// Mean congruence of the sampling policy over 8 fixed-seed episodes. Sampling, because
/// an untrained mean holds every latch (|delta| < 0.5) and so scores a still structure.
double sampled_congruence(const std::string& policy_dir, const RunSettings& s) {
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  PolicyController policy(policy_dir, false, observation_size(s.env.observation));
  const RolloutResult r = run_rollout(task, s.env, policy, {8, 99, false}, false);
  return r.summary.congruence.mean;
}

TEST(Training, ABatchOfSeveralModuleCountsTrainsOnePolicyForEach) {
  for (const std::string algo : {"appo", "copo"}) {
    RunSettings s = tiny(algo);
    s.env.task.name = "random";
    s.env.task.modules = 6;
    s.env.task.modules_max = 8;
    s.env.episode.termination = TerminationMode::fixed;  // every module acts for all 40 steps
    s.env.episode.fixed_steps = 40;
    const fs::path dir = scratch("module_range_" + algo);
    Trainer t(s, 3, dir.string());
    const nlohmann::json row = t.iterate();
    EXPECT_EQ(row["samples"].get<std::int64_t>(), (6 + 8) * 40) << algo << ": the padding is no sample";
    t.save_checkpoint();
    PolicyController policy(dir.string(), true, observation_size(s.env.observation));
    EXPECT_EQ(policy.info().modules, 8) << "sized for the largest N";
    for (const int modules : {6, 8}) {
      EnvSettings test = s.env;
      test.task.modules = modules;
      auto task = std::make_shared<const Task>(make_task(test.task, test.world.radius));
      const RolloutResult r = run_rollout(task, test, policy, {.episodes = 1, .seed = 2, .record = false}, false);
      EXPECT_EQ(r.metrics.size(), 1u) << algo << " on " << modules << " modules";
    }
    // An analysis takes it for every N of its range, and refuses the others with the range.
    EnvSettings seven = s.env, nine = s.env;
    seven.task.modules = 7;
    nine.task.modules = 9;
    EXPECT_NO_THROW(load_policy(dir.string(), seven));
    try {
      load_policy(dir.string(), nine);
      FAIL() << "no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("with 6 to 8 modules but task random has 9"));
    }
  }
}

TEST(Training, ShortTrainingImprovesCongruence) {
  RunSettings s;
  s.learn.base = BaseController::none;  // from scratch, without a conflict cost: the paper's learner
  s.env.reward.c_c = 0;
  s.env.task.modules = 6;
  s.env.episode.t_max = 60;
  s.learn.algo = Algorithm::appo;
  s.learn.worlds = 8;
  s.learn.env_threads = 2;
  s.learn.steps = 300'000;
  const fs::path dir = scratch("learns");
  Trainer t(s, 1, dir.string());
  fs::create_directories(dir);
  t.save_checkpoint();  // the untrained policy
  const double before = sampled_congruence(dir.string(), s);
  std::atomic<bool> stop{false};
  t.run(stop, false);
  const double after = sampled_congruence(dir.string(), s);
  std::printf("congruence before %.1f, after %.1f\n", before, after);
  EXPECT_GT(after, before + 10.0);
  fs::remove_all(dir);
}

}  // namespace

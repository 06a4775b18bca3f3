// Behaviour cloning: it fits demonstrated actions, and a policy cloned from the greedy
// controller's demonstrations solves a small task that the untrained policy does not.
#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/rollout_output.hpp"
#include "analysis/warm_start.hpp"
#include "core/error.hpp"
#include "env/observation.hpp"
#include "learn/policy.hpp"

#include "scratch.hpp"

namespace {

using namespace ffr;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir("warm", name); }

RunSettings small() {
  RunSettings s;
  s.learn.base = BaseController::none;  // cloning fits absolute actions
  s.env.task.modules = 6;
  s.env.episode.t_max = 60;
  s.learn.worlds = 2;
  s.learn.env_threads = 1;
  s.learn.minibatch = 256;
  s.learn.warm_start_epochs = 60;
  return s;
}

double deterministic_congruence(Trainer& trainer, const fs::path& dir, const EnvSettings& env) {
  trainer.save_checkpoint();
  PolicyController policy(dir.string(), true, observation_size(env.observation));
  auto task = std::make_shared<const Task>(make_task(env.task, env.world.radius));
  return run_rollout(task, env, policy, {.episodes = 4, .seed = 9, .record = false}, false).summary.congruence.mean;
}

TEST(WarmStart, CloningFitsALinearDemonstrator) {
  Actor actor(5, 32, 2, std::vector<double>{-0.5, -0.5, -1.5});
  Rng rng(3);
  const torch::Tensor obs = torch::rand({2000, 5}) * 2 - 1;
  const torch::Tensor actions = torch::stack({obs.select(1, 0), -obs.select(1, 1), 0.5 * obs.select(1, 2)}, 1);
  const torch::Tensor log_std_before = actor->log_std().detach().clone();
  const CloningStats c = clone_behaviour(actor, {obs, actions}, 40, 256, 3e-3, rng);
  EXPECT_EQ(c.samples, 2000);
  EXPECT_LT(c.loss_after, 0.05 * c.loss_before);
  EXPECT_TRUE(torch::equal(actor->log_std(), log_std_before));
}

TEST(WarmStart, ClonedGreedyPolicySolvesWhatTheUntrainedOneDoesNot) {
  const fs::path dir = scratch("greedy");
  const RunSettings s = small();
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  GreedyController greedy;
  const std::string demos = (dir / "demos.h5").string();
  const DatasetStats recorded =
      record_dataset(demos, {task}, s.env, greedy, {.episodes = 12, .seed = 4, .planner = "greedy"}, false);
  ASSERT_GT(recorded.kept, 6);

  Trainer untrained(s, 1, (dir / "untrained").string());
  fs::create_directories(dir / "untrained");
  const double before = deterministic_congruence(untrained, dir / "untrained", s.env);

  Trainer cloned(s, 1, (dir / "cloned").string());
  fs::create_directories(dir / "cloned");
  const CloningStats c = warm_start_from_file(cloned, demos);
  EXPECT_LT(c.loss_after, 0.5 * c.loss_before);
  const double after = deterministic_congruence(cloned, dir / "cloned", s.env);
  EXPECT_GT(after, before + 25.0) << "untrained " << before << ", cloned " << after;
}

TEST(WarmStart, ObservationSizeMismatchIsAClearError) {
  const fs::path dir = scratch("mismatch");
  Trainer trainer(small(), 1, dir.string());
  const Demonstrations wrong{torch::zeros({4, 10}), torch::zeros({4, 3})};
  try {
    trainer.warm_start(wrong);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("observation size is 10"), std::string::npos) << e.what();
  }
}

TEST(WarmStart, MissingFileNamesIt) {
  const fs::path dir = scratch("missing");
  Trainer trainer(small(), 1, dir.string());
  try {
    warm_start_from_file(trainer, (dir / "nope.h5").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.h5"), std::string::npos) << e.what();
  }
}

TEST(WarmStart, CloningWeightDecaysLinearlyToZero) {
  EXPECT_DOUBLE_EQ(cloning_weight(0.5, 1000, 0), 0.5);
  EXPECT_DOUBLE_EQ(cloning_weight(0.5, 1000, 500), 0.25);
  EXPECT_DOUBLE_EQ(cloning_weight(0.5, 1000, 1000), 0.0);
  EXPECT_DOUBLE_EQ(cloning_weight(0.5, 1000, 5000), 0.0);
}

TEST(WarmStart, CloningTermPullsPpoTowardsTheDemonstrations) {
  const fs::path dir = scratch("term");
  RunSettings s = small();
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  GreedyController greedy;
  const std::string file = (dir / "demos.h5").string();
  record_dataset(file, {task}, s.env, greedy, {.episodes = 4, .seed = 2, .planner = "greedy"}, false);
  const Demonstrations demos = read_demonstrations(file);
  const torch::Tensor all = torch::arange(demos.observations.size(0));
  std::vector<double> errors;
  for (const double coef : {0.0, 5.0}) {
    s.learn.warm_start_bc_coef = coef;
    Trainer t(s, 3, (dir / ("coef" + std::to_string(errors.size()))).string());
    t.set_demonstrations(demos);
    const nlohmann::json row = t.iterate();
    EXPECT_DOUBLE_EQ(row["bc_weight"].get<double>(), coef);
    torch::NoGradGuard no_grad;
    errors.push_back(cloning_error(t.learner().actor(), demos, all).item<double>());
  }
  EXPECT_LT(errors[1], 0.95 * errors[0]) << "without " << errors[0] << ", with " << errors[1];
}

}  // namespace

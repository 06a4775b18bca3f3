// The exported policy (`ffr export`, src/deploy/policy_file.hpp): its plain-loop actions
// equal libtorch's deterministic ones, a rollout driven by it scores what the checkpoint
// scores, and a damaged file is refused with a status that says why.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "deploy/policy_file.hpp"
#include "env/controller.hpp"
#include "env/env.hpp"
#include "env/observation.hpp"
#include "env/rollout.hpp"
#include "env/task.hpp"
#include "learn/policy.hpp"
#include "learn/policy_export.hpp"
#include "scratch.hpp"

namespace ffr {
namespace {

const std::string kShipped = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-r2t";

/// Drives every module with the exported policy, as each module would on board.
class DeployedController final : public Controller {
 public:
  explicit DeployedController(const deploy::Policy& policy) : policy_(policy) {}
  void begin_episode(Env& env, std::uint64_t) override {
    std::vector<float> coordination(env.size());
    for (int i = 0; i < env.size(); ++i) coordination[i] = policy_.coordination(i);
    env.set_coordination(coordination);
  }
  void act(const Env& env, std::span<float> actions) override {
    const auto obs = env.observations();
    const std::size_t o = static_cast<std::size_t>(env.observation_size());
    for (int i = 0; i < env.size(); ++i) policy_.act(obs.data() + i * o, actions.data() + i * Env::kActionSize);
  }

 private:
  const deploy::Policy& policy_;
};

std::vector<unsigned char> exported_bytes(PolicyController& policy) {
  return deploy::serialize(export_policy(policy, 0));
}

deploy::Policy loaded(const std::vector<unsigned char>& bytes) {
  deploy::Policy p;
  EXPECT_EQ(p.load(bytes.data(), bytes.size()), deploy::Status::ok);
  return p;
}

TEST(Deploy, ExportedActionsEqualLibtorchOnTenThousandObservations) {
  PolicyController torch_policy(kShipped, true, 0);
  const deploy::Policy exported = loaded(exported_bytes(torch_policy));
  const RunSettings& s = torch_policy.settings();
  ASSERT_EQ(exported.observation_size(), observation_size(s.env.observation));
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  Env env(task, s.env);
  std::vector<float> actions(static_cast<std::size_t>(env.size()) * Env::kActionSize), mine(Env::kActionSize);
  std::size_t compared = 0;
  double worst = 0;
  EpisodeHooks hooks;
  hooks.before_step = [&](const Env& e, std::span<const float> chosen) {
    const std::size_t o = static_cast<std::size_t>(e.observation_size());
    for (int i = 0; i < e.size(); ++i, ++compared) {
      exported.act(e.observations().data() + i * o, mine.data());
      for (int c = 0; c < Env::kActionSize; ++c) {
        worst = std::max(worst, static_cast<double>(std::abs(mine[c] - chosen[i * Env::kActionSize + c])));
      }
    }
  };
  for (std::uint64_t seed = 1; compared < 10000; ++seed) run_episode(env, torch_policy, seed, actions, hooks);
  std::printf("largest action difference over %zu observations: %.3g\n", compared, worst);
  EXPECT_LE(worst, 1e-5);
}

TEST(Deploy, ARolloutOfTheExportedPolicyScoresWhatTheCheckpointScores) {
  // The plain loops add in another order than libtorch's BLAS, so actions differ in the
  // last bits, and the dynamics (contacts, latches) amplify that in some episodes. So each
  // episode is compared, and the mean congruence must agree within the episodes' spread.
  PolicyController torch_policy(kShipped, true, 0);
  const deploy::Policy exported = loaded(exported_bytes(torch_policy));
  EXPECT_EQ(exported.modules(), torch_policy.info().modules);
  DeployedController deployed(exported);
  const RunSettings& s = torch_policy.settings();
  auto task = std::make_shared<const Task>(make_task(s.env.task, s.env.world.radius));
  const RolloutOptions options{.episodes = 20, .seed = 11, .record = false};
  const RolloutResult reference = run_rollout(task, s.env, torch_policy, options, false);
  const RolloutResult mine = run_rollout(task, s.env, deployed, options, false);
  ASSERT_EQ(mine.metrics.size(), reference.metrics.size());
  int identical = 0;
  for (std::size_t e = 0; e < mine.metrics.size(); ++e) {
    identical += mine.metrics[e].congruence == reference.metrics[e].congruence ? 1 : 0;
  }
  std::printf("identical MC in %d of 20 episodes; mean MC %.2f against %.2f (SEM %.2f)\n", identical,
              mine.summary.congruence.mean, reference.summary.congruence.mean, reference.summary.congruence.sem);
  EXPECT_GE(identical, 15);
  EXPECT_LE(std::abs(mine.summary.congruence.mean - reference.summary.congruence.mean),
            2 * reference.summary.congruence.sem);
}

TEST(Deploy, ADamagedFileIsRefusedWithItsReason) {
  PolicyController torch_policy(kShipped, true, 0);
  const std::vector<unsigned char> good = exported_bytes(torch_policy);
  deploy::Policy p;
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{10}, good.size() / 2, good.size() - 1}) {
    const deploy::Status s = p.load(good.data(), cut);
    EXPECT_EQ(s, cut < 4 ? deploy::Status::not_a_policy : deploy::Status::truncated) << "cut at " << cut;
  }
  std::vector<unsigned char> bad = good;
  bad[good.size() / 2] ^= 0x40;  // a weight's bit
  EXPECT_EQ(p.load(bad.data(), bad.size()), deploy::Status::corrupt);
  bad = good;
  bad[4] = 9;  // the format version
  EXPECT_EQ(p.load(bad.data(), bad.size()), deploy::Status::unsupported_version);
  bad = good;
  bad[8] = 0xff;  // the observation size no longer matches own + neighbours x slot
  EXPECT_EQ(p.load(bad.data(), bad.size()), deploy::Status::corrupt);
  bad = good;
  bad.push_back(0);
  EXPECT_EQ(p.load(bad.data(), bad.size()), deploy::Status::corrupt);
  const std::string foreign = "PK\x03\x04 a zip archive, such as a checkpoint";
  EXPECT_EQ(p.load(reinterpret_cast<const unsigned char*>(foreign.data()), foreign.size()),
            deploy::Status::not_a_policy);
  EXPECT_EQ(p.load_file("/nonexistent/policy.ffrp"), deploy::Status::cannot_open);
  EXPECT_STREQ(deploy::describe(deploy::Status::truncated), "is truncated");
}

TEST(Deploy, WrittenFileLoadsAndRoundTrips) {
  const std::filesystem::path dir = test::scratch_dir("deploy", "write");
  const std::string file = (dir / "appo-r2t.ffrp").string();
  write_exported_policy(kShipped, file, 0);
  deploy::Policy p;
  ASSERT_EQ(p.load_file(file.c_str()), deploy::Status::ok);
  std::ifstream in(file, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  deploy::PolicyData read;
  ASSERT_EQ(deploy::parse(bytes.data(), bytes.size(), read), deploy::Status::ok);
  PolicyController torch_policy(kShipped, true, 0);
  const deploy::PolicyData expected = export_policy(torch_policy, 0);
  EXPECT_EQ(read.weights, expected.weights);
  EXPECT_EQ(read.coordination, expected.coordination);
  EXPECT_EQ(read.layers, static_cast<std::uint32_t>(torch_policy.settings().learn.layers));
  std::ofstream(dir / "plain") << "a file, not a folder";
  EXPECT_THROW(write_exported_policy(kShipped, (dir / "plain" / "x.ffrp").string(), 0), Error);
  std::filesystem::remove_all(dir);
}

TEST(Deploy, AVersionOneFileWithoutABaseStillActs) {
  PolicyController torch_policy(kShipped, true, 0);
  deploy::PolicyData data = export_policy(torch_policy, 0);
  data.base = 0;  // a network that acts alone, all that version 1 could hold
  const std::vector<unsigned char> current = deploy::serialize(data);
  // Version 1 is today's format, for a policy without a base, less the base field after the
  // eight sizes.
  constexpr std::size_t kBaseAt = 4 + 4 + 8 * 4;
  std::vector<unsigned char> old(current.begin(), current.begin() + kBaseAt);
  old.insert(old.end(), current.begin() + kBaseAt + 4, current.end() - 8);
  old[4] = 1;
  const std::uint64_t sum = deploy::detail::checksum(old.data(), old.size());
  for (int b = 0; b < 8; ++b) old.push_back(static_cast<unsigned char>(sum >> (8 * b)));
  deploy::Policy now, before;
  ASSERT_EQ(now.load(current.data(), current.size()), deploy::Status::ok);
  ASSERT_EQ(before.load(old.data(), old.size()), deploy::Status::ok);
  EXPECT_EQ(before.base(), 0);
  std::vector<float> observation(static_cast<std::size_t>(now.observation_size()), 0.3f), a(3), b(3);
  now.act(observation.data(), a.data());
  before.act(observation.data(), b.data());
  EXPECT_EQ(a, b);
  old[old.size() / 2] ^= 0x40;  // a weight's bit: the version 1 checksum still guards it
  deploy::Policy p;
  EXPECT_EQ(p.load(old.data(), old.size()), deploy::Status::corrupt);
}

/// `current` (a greedy-base file of today's version) as version `version` wrote it: only the
/// first `constants` greedy constants, which start after the base field.
std::vector<unsigned char> as_older_version(const std::vector<unsigned char>& current, unsigned char version,
                                            std::size_t constants) {
  constexpr std::size_t kConstantsAt = 4 + 4 + 8 * 4 + 4;
  std::vector<unsigned char> old(current.begin(), current.begin() + kConstantsAt + 4 * constants);
  old.insert(old.end(), current.begin() + kConstantsAt + 4 * (deploy::kVersion + 3), current.end() - 8);
  old[4] = version;
  const std::uint64_t sum = deploy::detail::checksum(old.data(), old.size());
  for (int b = 0; b < 8; ++b) old.push_back(static_cast<unsigned char>(sum >> (8 * b)));
  return old;
}

TEST(Deploy, TheBaseTuningRoundTripsAndOlderFilesActWithTheGreedyLawsOwn) {
  PolicyController torch_policy(kShipped, true, 0);
  deploy::PolicyData data = export_policy(torch_policy, 0);
  ASSERT_EQ(data.base, 1u);
  EXPECT_EQ(data.greedy.loaded_gain, 1.0f);
  EXPECT_EQ(data.greedy.speed_lead, 0.0f);
  EXPECT_EQ(data.greedy.approach_gain, 2.0f);
  EXPECT_EQ(data.greedy.closing_cap, 0.0f);
  EXPECT_EQ(data.greedy.loaded_hold, 0.0f);
  EXPECT_EQ(data.greedy.loaded_hold_seated, 1.0f);
  const std::vector<unsigned char> plain = deploy::serialize(data);
  data.greedy.loaded_gain = 0.4f;
  data.greedy.speed_lead = 0.5f;
  data.greedy.approach_gain = 3.0f;
  data.greedy.closing_cap = 0.2f;
  data.greedy.loaded_hold = 0.7f;
  data.greedy.loaded_hold_seated = 0.3f;
  const std::vector<unsigned char> gentle = deploy::serialize(data);
  deploy::PolicyData read;
  ASSERT_EQ(deploy::parse(gentle.data(), gentle.size(), read), deploy::Status::ok);
  EXPECT_EQ(read.greedy.loaded_gain, 0.4f);
  EXPECT_EQ(read.greedy.speed_lead, 0.5f);
  EXPECT_EQ(read.greedy.approach_gain, 3.0f);
  EXPECT_EQ(read.greedy.closing_cap, 0.2f);
  EXPECT_EQ(read.greedy.loaded_hold, 0.7f);
  EXPECT_EQ(read.greedy.loaded_hold_seated, 0.3f);

  // Version 2 had five greedy constants, version 3 six (the gain), version 4 seven (the lead),
  // version 5 eight (the approach gain), version 6 nine (the closing cap), version 7 ten (the hold).
  const std::vector<std::vector<unsigned char>> older = {as_older_version(plain, 2, 5), as_older_version(plain, 3, 6),
                                                         as_older_version(plain, 4, 7), as_older_version(plain, 5, 8),
                                                         as_older_version(plain, 6, 9), as_older_version(plain, 7, 10)};
  std::vector<float> observation(static_cast<std::size_t>(loaded(plain).observation_size()), 0.0f), a(3), b(3);
  observation[obs::kGoal] = 0.3f;
  observation[obs::kOwnSize + obs::kSlotIsChild] = 1.0f;
  loaded(plain).act(observation.data(), a.data());
  for (const auto& old : older) {
    ASSERT_EQ(deploy::parse(old.data(), old.size(), read), deploy::Status::ok) << int(old[4]);
    EXPECT_EQ(read.greedy.loaded_gain, 1.0f);
    EXPECT_EQ(read.greedy.speed_lead, 0.0f);
    EXPECT_EQ(read.greedy.approach_gain, 2.0f);
    EXPECT_EQ(read.greedy.closing_cap, 0.0f);
    EXPECT_EQ(read.greedy.loaded_hold, 0.0f);
    EXPECT_EQ(read.greedy.loaded_hold_seated, 1.0f);
    loaded(old).act(observation.data(), b.data());
    EXPECT_EQ(a, b) << "version " << int(old[4]) << " acts as today's file with the law's own constants";
  }
  loaded(gentle).act(observation.data(), b.data());
  EXPECT_NE(a[0], b[0]) << "a module holding a child drives otherwise under the tuning";

  // Each constant outside its range makes the file corrupt: a gain of 0 stalls a loaded module,
  // a negative lead or cap runs backwards, and a hold or its share is a fraction.
  struct Outside {
    float deploy::GreedyParameters::*field;
    std::vector<float> values;
  };
  const Outside outside[] = {{&deploy::GreedyParameters::loaded_gain, {0.0f}},
                             {&deploy::GreedyParameters::speed_lead, {-0.5f}},
                             {&deploy::GreedyParameters::approach_gain, {0.0f}},
                             {&deploy::GreedyParameters::closing_cap, {-0.2f}},
                             {&deploy::GreedyParameters::loaded_hold, {-0.1f, 1.5f}},
                             {&deploy::GreedyParameters::loaded_hold_seated, {-0.1f, 2.0f}}};
  for (const Outside& constant : outside) {
    const float law = data.greedy.*constant.field;
    for (const float value : constant.values) {
      data.greedy.*constant.field = value;
      const std::vector<unsigned char> bad = deploy::serialize(data);
      EXPECT_EQ(deploy::parse(bad.data(), bad.size(), read), deploy::Status::corrupt) << value;
    }
    data.greedy.*constant.field = law;
  }
}

}  // namespace
}  // namespace ffr

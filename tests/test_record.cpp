// Episode records (`ffr render --episode`): a record round-trips through JSON, and a number
// that does not fit its field is refused by name instead of being narrowed (or converted
// by undefined behaviour, as a fuzzed 2.2e19 seed once was).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "env/controller.hpp"
#include "env/env.hpp"
#include "env/record.hpp"
#include "env/task.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;

EpisodeRecord two_modules() {
  EpisodeRecord r;
  r.task = "r2t";
  r.seed = 18446744073709551615ULL;  // the largest seed must survive
  r.goals = {Vec2(0, 0), Vec2(1, 0)};
  r.target_parents = {-1, 0};
  r.frames = {{0, {Vec2(0.25, 0), Vec2(1.5, -0.5)}, {-1, -1}, 0}, {1, {Vec2(0, 0), Vec2(1, 0)}, {-1, 0}, 0b10}};
  r.events = {{1, ConflictKind::collision, 1, 0}};
  r.metrics = {100, 1, 1, 0.1, 50, 2, 1, 1, true};
  return r;
}

std::string refusal(const nlohmann::json& j) {
  try {
    episode_from_json(j, "ep.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(EpisodeRecord, RoundTripsThroughJson) {
  const EpisodeRecord r = two_modules();
  const EpisodeRecord back = episode_from_json(episode_to_json(r), "ep.json");
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.task, "r2t");
  ASSERT_EQ(back.frames.size(), 2u);
  EXPECT_EQ(back.frames[1].parents, std::vector<int>({-1, 0}));
  EXPECT_EQ(back.frames[1].terminated, ModuleMask{0b10});
  EXPECT_DOUBLE_EQ(back.frames[0].positions[1].y(), -0.5);
  ASSERT_EQ(back.events.size(), 1u);
  EXPECT_EQ(back.events[0].cause, 1);
  EXPECT_EQ(back.metrics.conflicts, 1);
  EXPECT_TRUE(back.metrics.terminated);
}

TEST(EpisodeRecord, NumbersThatDoNotFitTheirFieldAreRefusedByName) {
  const nlohmann::json good = episode_to_json(two_modules());
  nlohmann::json j = good;
  j["seed"] = 2.1793e19;
  EXPECT_THAT(refusal(j), HasSubstr("ep.json: 'seed' has the wrong type or does not fit it"));
  j = good;
  j["seed"] = -1;
  EXPECT_THAT(refusal(j), HasSubstr("'seed' has the wrong type"));
  j = good;
  j["frames"][0]["parents"] = {-1, 0.4};  // was read as parent 0
  EXPECT_THAT(refusal(j), HasSubstr("ep.json: frame 0: 'parents' has the wrong type"));
  j = good;
  j["frames"][1]["step"] = 4294967297LL;  // was read as step 1
  EXPECT_THAT(refusal(j), HasSubstr("frame 1: 'step' has the wrong type"));
  j = good;
  j["metrics"]["conflicts"] = 1e30;
  EXPECT_THAT(refusal(j), HasSubstr("metrics: 'conflicts' has the wrong type"));
  j = good;
  j["modules"] = true;
  EXPECT_THAT(refusal(j), HasSubstr("'modules' has the wrong type"));
}

TEST(EpisodeRecord, KeepsWhatTheViewerInspectsAndReadsRecordsWithoutIt) {
  EpisodeRecord r = two_modules();
  r.controller = "greedy";
  r.frames[1].velocities = {Vec2(0.5, -0.25), Vec2(0, 1)};
  r.frames[1].rewards = {-1.5f, 0.25f};
  r.frames[1].coordination = {0.5f, -0.75f};
  const EpisodeRecord back = episode_from_json(episode_to_json(r), "ep.json");
  EXPECT_EQ(back.controller, "greedy");
  EXPECT_TRUE(back.frames[0].velocities.empty());
  ASSERT_EQ(back.frames[1].velocities.size(), 2u);
  EXPECT_DOUBLE_EQ(back.frames[1].velocities[0].y(), -0.25);
  EXPECT_EQ(back.frames[1].rewards, std::vector<float>({-1.5f, 0.25f}));
  EXPECT_EQ(back.frames[1].coordination, std::vector<float>({0.5f, -0.75f}));
  // A record written before these were kept.
  nlohmann::json old = episode_to_json(two_modules());
  old.erase("controller");
  EXPECT_EQ(episode_from_json(old, "old.json").controller, "");
  nlohmann::json j = episode_to_json(r);
  j["frames"][1]["reward"] = {1.0};
  EXPECT_THAT(refusal(j), HasSubstr("frame 1: 'vx', 'vy', 'reward' and 'coordination' must have one entry per module"));
  j = episode_to_json(r);
  j["frames"][1]["vy"] = {1.0};
  EXPECT_THAT(refusal(j), HasSubstr("one entry per module"));
  j = episode_to_json(r);
  j["frames"][1]["coordination"] = {0.0, 1e300};
  EXPECT_THAT(refusal(j), HasSubstr("frame 1: 'coordination' holds"));
}

TEST(EpisodeRecord, EnvRecordsEachStepsVelocitiesRewardsAndCoordination) {
  EnvSettings settings;
  settings.task.modules = 6;
  const auto task = std::make_shared<const Task>(make_task(settings.task, settings.world.radius));
  Env env(task, settings);
  EpisodeRecord record;
  env.record_into(&record);
  env.reset(5);
  const std::vector<float> coordination = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
  env.set_coordination(coordination);  // after the reset, as Controller::begin_episode does
  GreedyController greedy;
  std::vector<float> actions(6 * Env::kActionSize);
  for (int s = 1; s <= 3; ++s) {
    greedy.act(env, actions);
    env.step(actions);
    const RecordedFrame& frame = record.frames.back();
    ASSERT_EQ(frame.step, s);
    ASSERT_EQ(frame.velocities.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(frame.velocities[i], env.velocities()[i]);
      EXPECT_EQ(frame.rewards[i], env.rewards()[i]);
    }
    EXPECT_EQ(frame.coordination, coordination);
  }
  EXPECT_EQ(record.frames.front().coordination, coordination);
  EXPECT_EQ(record.frames.front().rewards, std::vector<float>(6, 0.0f));
}

}  // namespace
}  // namespace ffr

// Episode records (`ffr render --episode`): a record round-trips through JSON, and a number
// that does not fit its field is refused by name instead of being narrowed (or converted
// by undefined behaviour, as a fuzzed 2.2e19 seed once was).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "env/record.hpp"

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

}  // namespace
}  // namespace ffr

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "env/settings.hpp"
#include "error_of.hpp"

namespace ffr {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using nlohmann::json;

using test::error_of;

json defaults_json() {
  json j;
  to_json(j, EnvSettings{});
  return j;
}

EnvSettings from(const json& j) {
  EnvSettings s;
  from_json(j, s);
  return s;
}

/// A file in the system temporary folder, removed when the test ends.
class TempFile {
 public:
  TempFile(const std::string& stem, const std::string& contents)
      : path_(std::filesystem::temp_directory_path() /
              (stem + "_" + std::to_string(::getpid()) + ".json")) {
    std::ofstream(path_) << contents;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

TEST(Settings, DefaultsRoundTripThroughJson) {
  const json j = defaults_json();
  // Every section of the SPEC is present, and one key of each sampled to guard the layout.
  for (const char* section : {"world", "faults", "task", "observation", "reward", "conflicts", "episode"}) {
    EXPECT_TRUE(j.contains(section)) << section;
  }
  EXPECT_EQ(j["world"]["v_max"], 1.0);
  EXPECT_EQ(j["world"]["substeps"], 4);
  EXPECT_EQ(j["world"]["c_tol"], 0.05);
  EXPECT_EQ(j["observation"]["neighbours"], 8);
  EXPECT_EQ(j["observation"]["sensing_radius"], 3.0);
  EXPECT_EQ(j["episode"]["t_max"], 300);
  EXPECT_EQ(j["episode"]["termination"], "distributed");
  EXPECT_EQ(j["task"]["center_target"], true);

  const EnvSettings back = from(j);
  json again;
  to_json(again, back);
  EXPECT_EQ(again, j);
  EXPECT_NO_THROW(validate(back));
}

TEST(Settings, NonDefaultValuesRoundTrip) {
  EnvSettings s;
  s.world.f_max = 3.25;
  s.world.substeps = 7;
  s.faults.message_loss = 0.125;
  s.task.name = "custom";
  s.task.start = "rectangle";
  s.task.center_target = false;
  s.reward.c_t = -0.5;
  s.episode.termination = TerminationMode::fixed;
  json j;
  to_json(j, s);
  const EnvSettings back = from(j);
  EXPECT_EQ(back.world.f_max, 3.25);
  EXPECT_EQ(back.world.substeps, 7);
  EXPECT_EQ(back.faults.message_loss, 0.125);
  EXPECT_EQ(back.task.name, "custom");
  EXPECT_EQ(back.task.start, "rectangle");
  EXPECT_FALSE(back.task.center_target);
  EXPECT_EQ(back.reward.c_t, -0.5);
  EXPECT_EQ(back.episode.termination, TerminationMode::fixed);
}

TEST(Settings, PartialDocumentKeepsOtherDefaults) {
  const EnvSettings s = from(json::parse(R"({"world": {"v_max": 2.5}})"));
  EXPECT_EQ(s.world.v_max, 2.5);
  EXPECT_EQ(s.world.radius, 0.5);
  EXPECT_EQ(s.episode.t_max, 300);
}

TEST(Settings, UnknownSectionAndKeyAreNamed) {
  EXPECT_THAT(error_of([] { from(json::parse(R"({"wrold": {"radius": 0.5}})")); }), HasSubstr("wrold"));
  EXPECT_THAT(error_of([] { from(json::parse(R"({"world": {"raduis": 0.5}})")); }), HasSubstr("world.raduis"));
  EXPECT_THAT(error_of([] { from(json::parse(R"({"world": 3})")); }), HasSubstr("world"));
  EXPECT_THROW(from(json::parse("[1, 2]")), Error);
}

TEST(Settings, WrongTypesNameTheKey) {
  EXPECT_THAT(error_of([] { from(json::parse(R"({"world": {"substeps": 2.5}})")); }),
              AllOf(HasSubstr("world.substeps"), HasSubstr("integer")));
  EXPECT_THAT(error_of([] { from(json::parse(R"({"world": {"radius": "big"}})")); }),
              AllOf(HasSubstr("world.radius"), HasSubstr("number")));
  EXPECT_THAT(error_of([] { from(json::parse(R"({"task": {"center_target": 1}})")); }),
              HasSubstr("task.center_target"));
  EXPECT_THAT(error_of([] { from(json::parse(R"({"task": {"name": 3}})")); }),
              AllOf(HasSubstr("task.name"), HasSubstr("string")));
  EXPECT_THAT(error_of([] { from(json::parse(R"({"episode": {"t_max": true}})")); }),
              HasSubstr("episode.t_max"));
  // An integer is a fine value for a real-valued setting.
  EXPECT_EQ(from(json::parse(R"({"world": {"radius": 1}})")).world.radius, 1.0);
}

TEST(Settings, OutOfRangeValuesNameTheSetting) {
  const auto check = [](auto change, const char* key) {
    EnvSettings s;
    change(s);
    EXPECT_THAT(error_of([&] { validate(s); }), HasSubstr(key));
  };
  check([](EnvSettings& s) { s.world.radius = 0; }, "world.radius");
  check([](EnvSettings& s) { s.world.v_max = -1; }, "world.v_max");
  check([](EnvSettings& s) { s.world.dt = 2; }, "world.dt");
  check([](EnvSettings& s) { s.world.substeps = 0; }, "world.substeps");
  check([](EnvSettings& s) { s.world.c_tol = 0.6; }, "world.c_tol");
  check([](EnvSettings& s) { s.faults.message_loss = 1.0; }, "faults.message_loss");
  check([](EnvSettings& s) { s.faults.dead_motor_module = 12; }, "faults.dead_motor_module");
  check([](EnvSettings& s) { s.task.modules = 65; }, "task.modules");
  check([](EnvSettings& s) { s.observation.neighbours = -1; }, "observation.neighbours");
  check([](EnvSettings& s) { s.reward.c_p = std::numeric_limits<double>::infinity(); }, "reward.c_p");
  check([](EnvSettings& s) { s.episode.t_max = 0; }, "episode.t_max");
  check([](EnvSettings& s) { s.episode.tau = 0; }, "episode.tau");
  try {
    load_env_settings("", {"episode.termination=sometimes"});
    ADD_FAILURE() << "an unknown termination accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "setting 'episode.termination' = 'sometimes' is unknown: use distributed, global or fixed");
  }
  // Boundary values that are allowed.
  EnvSettings ok;
  ok.faults.message_loss = 0.0;
  ok.faults.dead_motor_module = 11;
  ok.observation.neighbours = 0;
  ok.episode.termination = TerminationMode::global;
  EXPECT_NO_THROW(validate(ok));
}

TEST(Settings, OverridesParseNumbersBoolsAndStrings) {
  json j = defaults_json();
  apply_overrides(j, {"world.v_max=1.5", "world.substeps=8", "task.center_target=false", "task.name=r2a",
                      "episode.termination=fixed", "task.start=12", "reward.c_t=-0.25"});
  EXPECT_TRUE(j["world"]["v_max"].is_number_float());
  EXPECT_EQ(j["world"]["v_max"], 1.5);
  EXPECT_TRUE(j["world"]["substeps"].is_number_integer());
  EXPECT_EQ(j["world"]["substeps"], 8);
  EXPECT_TRUE(j["task"]["center_target"].is_boolean());
  EXPECT_EQ(j["task"]["center_target"], false);
  EXPECT_EQ(j["task"]["name"], "r2a");
  EXPECT_EQ(j["episode"]["termination"], "fixed");
  // A string setting keeps text that happens to look like a number (a shape file "12").
  EXPECT_EQ(j["task"]["start"], "12");
  EXPECT_EQ(j["reward"]["c_t"], -0.25);

  const EnvSettings s = from(j);
  EXPECT_EQ(s.world.v_max, 1.5);
  EXPECT_EQ(s.world.substeps, 8);
  EXPECT_FALSE(s.task.center_target);
  EXPECT_EQ(s.task.name, "r2a");
  EXPECT_EQ(s.task.start, "12");
}

TEST(Settings, LaterOverrideWins) {
  json j = defaults_json();
  apply_overrides(j, {"episode.t_max=10", "episode.t_max=20"});
  EXPECT_EQ(j["episode"]["t_max"], 20);
}

TEST(Settings, MalformedAndUnknownOverridesAreErrors) {
  json j = defaults_json();
  EXPECT_THAT(error_of([&] { apply_overrides(j, {"worldradius=1"}); }), HasSubstr("worldradius=1"));
  EXPECT_THAT(error_of([&] { apply_overrides(j, {"world.radius"}); }), HasSubstr("section.key=value"));
  EXPECT_THAT(error_of([&] { apply_overrides(j, {"a=b.c"}); }), HasSubstr("a=b.c"));
  EXPECT_THAT(error_of([&] { apply_overrides(j, {"world.nope=1"}); }), HasSubstr("world.nope"));
  EXPECT_THAT(error_of([&] { apply_overrides(j, {"bogus.radius=1"}); }), HasSubstr("bogus.radius"));
  // Nothing was changed by the failed overrides.
  EXPECT_EQ(j, defaults_json());
}

TEST(Settings, LoadWithoutFileAppliesOverridesAndValidates) {
  const EnvSettings s = load_env_settings("", {"episode.t_max=50", "task.modules=20"});
  EXPECT_EQ(s.episode.t_max, 50);
  EXPECT_EQ(s.task.modules, 20);
  EXPECT_EQ(s.world.radius, 0.5);
  EXPECT_THAT(error_of([] { load_env_settings("", {"world.radius=-1"}); }), HasSubstr("world.radius"));
  EXPECT_THAT(error_of([] { load_env_settings("", {"world.substeps=2.5"}); }), HasSubstr("world.substeps"));
  EXPECT_THAT(error_of([] { load_env_settings("", {"world.substeps=many"}); }),
              AllOf(HasSubstr("world.substeps"), HasSubstr("integer")));
}

TEST(Settings, LoadFromFileThenOverrides) {
  const TempFile file("ffr_settings_ok", R"({"episode": {"t_max": 40, "tau": 0.5}, "world": {"f_max": 5}})");
  const EnvSettings s = load_env_settings(file.path(), {"episode.t_max=45"});
  EXPECT_EQ(s.episode.t_max, 45);
  EXPECT_EQ(s.episode.tau, 0.5);
  EXPECT_EQ(s.world.f_max, 5.0);
  EXPECT_EQ(s.world.v_max, 1.0);
}

TEST(Settings, MalformedJsonFileReportsFileAndLine) {
  // The stray comma is on line 3.
  const TempFile file("ffr_settings_bad", "{\n  \"episode\": {\"t_max\": 40},\n  ,\"world\": {}\n}\n");
  const std::string message = error_of([&] { load_env_settings(file.path(), {}); });
  EXPECT_THAT(message, HasSubstr(file.path()));
  EXPECT_THAT(message, HasSubstr("line 3"));
}

TEST(Settings, BadKeyInFileNamesFileAndKey) {
  const TempFile file("ffr_settings_key", R"({"episode": {"t_maximum": 40}})");
  const std::string message = error_of([&] { load_env_settings(file.path(), {}); });
  EXPECT_THAT(message, HasSubstr(file.path()));
  EXPECT_THAT(message, HasSubstr("episode.t_maximum"));
}

TEST(Settings, MissingFileIsNamed) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("ffr_no_such_settings_" + std::to_string(::getpid()) + ".json"))
          .string();
  EXPECT_THAT(error_of([&] { load_env_settings(path, {}); }), HasSubstr(path));
}

}  // namespace
}  // namespace ffr

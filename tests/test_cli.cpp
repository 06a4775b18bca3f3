// The ffr command line on bad input: one clear message naming the problem and the file or
// flag, exit status 2; and the happy paths write what they promise.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/file_io.hpp"
#include "shell.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using ffr::test::Outcome;

Outcome ffr(const std::string& args) { return ffr::test::shell(std::string(FFR_BINARY) + " " + args); }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ffr_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  fs::path dir_;
};

void expect_error(const Outcome& o, const std::string& fragment) {
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("ffr: error:"));
  EXPECT_THAT(o.output, HasSubstr(fragment));
  // One message, not a cascade.
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
}

/// A flag the command line itself refuses: its one message, then the pointer to --help.
void expect_usage_error(const Outcome& o, const std::string& fragment) {
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("ffr: error: " + fragment));
  EXPECT_THAT(o.output, HasSubstr("Run with --help for usage."));
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 2) << o.output;
}

TEST_F(Cli, MalformedJsonNamesFileAndLine) {
  const std::string f = write("bad.json", "{\n  \"name\": \"x\",\n  \"modules\": [ {\"x\": 0 \n");
  const Outcome o = ffr("shapes validate " + f);
  expect_error(o, "bad.json");
  EXPECT_THAT(o.output, HasSubstr("line"));
}

TEST_F(Cli, OverlappingModules) {
  const std::string f = write("overlap.json", R"({"name": "o", "radius": 0.5, "modules": [
    {"x": 0.0, "y": 0.0, "parent": null}, {"x": 0.5, "y": 0.0, "parent": 0}]})");
  const Outcome o = ffr("shapes validate " + f);
  expect_error(o, "overlap.json");
  EXPECT_THAT(o.output, HasSubstr("overlap"));
}

TEST_F(Cli, DisconnectedShape) {
  const std::string f = write("apart.json", R"({"name": "a", "radius": 0.5, "modules": [
    {"x": 0.0, "y": 0.0, "parent": null}, {"x": 3.0, "y": 0.0, "parent": null}]})");
  const Outcome o = ffr("shapes validate " + f);
  expect_error(o, "apart.json");
  EXPECT_THAT(o.output, HasSubstr("connected"));
}

TEST_F(Cli, SelfParent) {
  const std::string f = write("self.json", R"({"name": "s", "radius": 0.5, "modules": [
    {"x": 0.0, "y": 0.0, "parent": 0}, {"x": 1.0, "y": 0.0, "parent": 0}]})");
  const Outcome o = ffr("shapes validate " + f);
  expect_error(o, "self.json");
  EXPECT_THAT(o.output, HasSubstr("own parent"));
}

TEST_F(Cli, ModuleCountMismatchBetweenStartAndTarget) {
  const std::string a = dir_ / "a.json", b = dir_ / "b.json";
  ASSERT_EQ(ffr("shapes generate rectangle --modules 12 --out " + a).status, 0);
  ASSERT_EQ(ffr("shapes generate triangle --modules 20 --out " + b).status, 0);
  const Outcome o = ffr("task show --task " + a + ":" + b);
  expect_error(o, "has 12 modules but");
  EXPECT_THAT(o.output, HasSubstr("has 20"));
}

TEST_F(Cli, ShapesGenerateRandomIsFixedByItsSeedAndValid) {
  const std::string a = dir_ / "a.json", b = dir_ / "b.json", c = dir_ / "c.json";
  const Outcome first = ffr("shapes generate random --modules 20 --seed 5 --holes 1 --out " + a);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_THAT(first.output, HasSubstr("random-n20-s5-h1, 20 modules"));
  ASSERT_EQ(ffr("shapes generate random --modules 20 --seed 5 --holes 1 --out " + b).status, 0);
  ASSERT_EQ(ffr("shapes generate random --modules 20 --seed 6 --holes 1 --out " + c).status, 0);
  EXPECT_EQ(ffr::read_file(a), ffr::read_file(b));
  EXPECT_NE(ffr::read_file(a), ffr::read_file(c));
  const Outcome valid = ffr("shapes validate " + a);
  EXPECT_THAT(valid.output, HasSubstr("valid (20 modules, 20 links)"));
  const Outcome shown = ffr("shapes show " + a);
  EXPECT_THAT(shown.output, HasSubstr("links     20 (loops: 1, free connectors: 0)")) << "a file's count is its own";
  expect_error(ffr("shapes show " + a + " --modules 12"), "has 20 modules but 12 were asked for");
  const Outcome task = ffr("task show --task rectangle:" + a + " --modules 20");
  EXPECT_EQ(task.status, 0) << task.output;
  expect_usage_error(ffr("shapes generate rectangle --seed 5 --out " + c), "--seed: applies to a random shape only");
  expect_error(ffr("shapes generate random --modules 8 --holes 2 --out " + c), "8 modules has 0 to 1 holes");
}

TEST_F(Cli, TaskShowJsonHoldsTheTablesAssignment) {
  const Outcome table = ffr("task show --task r2t --modules 6");
  const Outcome json = ffr("task show --task r2t --modules 6 --json");
  ASSERT_EQ(table.status, 0) << table.output;
  ASSERT_EQ(json.status, 0) << json.output;
  const nlohmann::json t = nlohmann::json::parse(json.output);
  ASSERT_EQ(t.at("modules").size(), 6u);
  double total = 0;
  for (const nlohmann::json& m : t["modules"]) {
    const double dx = m["goal"][0].get<double>() - m["start"][0].get<double>();
    const double dy = m["goal"][1].get<double>() - m["start"][1].get<double>();
    EXPECT_NEAR(m["distance"].get<double>(), std::hypot(dx, dy), 1e-12);
    total += dx * dx + dy * dy;
    // The table prints the same distance, to three decimals.
    char distance[32];
    std::snprintf(distance, sizeof distance, "%8.3f", m["distance"].get<double>());
    EXPECT_THAT(table.output, HasSubstr(distance));
  }
  EXPECT_NEAR(t["total_squared_distance"].get<double>(), total, 1e-12);
  EXPECT_EQ(t["target_links"].get<int>(), 5) << "a tree over six slots";
  EXPECT_EQ(std::count_if(t["modules"].begin(), t["modules"].end(),
                          [](const nlohmann::json& m) { return m["target_parent"].is_null(); }),
            1)
      << "one root";
}

TEST_F(Cli, UnknownTaskShapeControllerAndSetting) {
  expect_error(ffr("rollout --task r2x --episodes 1"), "unknown task 'r2x'");
  expect_error(ffr("shapes show hexagon"), "unknown shape 'hexagon'");
  expect_error(ffr("rollout --controller wizard --episodes 1"), "unknown controller 'wizard'");
  expect_error(ffr("rollout --set world.warp=9 --episodes 1"), "unknown setting 'world.warp'");
  expect_error(ffr("rollout --set world.v_max=-1 --episodes 1"), "world.v_max");
}

TEST_F(Cli, UnknownFlagIsAParseError) {
  const Outcome o = ffr("rollout --episodez 3");
  EXPECT_EQ(o.status, 2);
  EXPECT_THAT(o.output, HasSubstr("--episodez"));
}

TEST_F(Cli, UnwritableOutputPath) {
  const std::string file = write("plain_file", "x");
  expect_error(ffr("rollout --episodes 1 --out " + file + "/run"), "plain_file");
}

// The commit is read when the binary is built, not when CMake last configured: otherwise
// every result of an incremental build after a new commit names the old one.
TEST_F(Cli, SettingsNameTheCommitTheBinaryWasBuiltFrom) {
  const Outcome head = ffr::test::shell("git -C " + std::string(FFR_SOURCE_DIR) + " describe --always --abbrev=12");
  if (head.status != 0) GTEST_SKIP() << "the source tree is not a git checkout";
  const std::string commit = head.output.substr(0, head.output.find('\n'));
  const fs::path out = dir_ / "run";
  ASSERT_EQ(ffr("rollout --task r2t --controller greedy --episodes 1 --out " + out.string()).status, 0);
  const auto settings = nlohmann::json::parse(std::ifstream(out / "settings.json"));
  const std::string git = settings["versions"]["git"];
  EXPECT_EQ(git.substr(0, commit.size()), commit) << "rebuild: the binary was built from another commit";
  EXPECT_THAT(ffr("--version").output, HasSubstr(commit));
}

TEST_F(Cli, RolloutWritesSettingsMetricsAndEpisodes) {
  const fs::path out = dir_ / "run";
  const Outcome o = ffr("rollout --task r2t --controller greedy --episodes 2 --seed 3 --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("MC"));
  const auto settings = nlohmann::json::parse(std::ifstream(out / "settings.json"));
  EXPECT_EQ(settings["seed"], 3);
  EXPECT_EQ(settings["settings"]["task"]["name"], "r2t");
  EXPECT_TRUE(settings["versions"].contains("box2d"));
  std::ifstream csv(out / "metrics.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("congruence"));
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 2);
  EXPECT_TRUE(fs::exists(out / "episodes" / "episode_001.json"));
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["episodes"], 2);

  // The same seed reproduces the same per-episode metrics.
  const fs::path again = dir_ / "again";
  ASSERT_EQ(ffr("rollout --task r2t --controller greedy --episodes 2 --seed 3 --out " + again.string()).status, 0);
  std::ifstream a(out / "metrics.csv"), b(again / "metrics.csv");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST_F(Cli, RenderEpisodeWritesStripAndGif) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(ffr("rollout --task r2t --episodes 1 --out " + out.string()).status, 0);
  const Outcome o = ffr("render --episode " + (out / "episodes/episode_000.json").string() + " --out " +
                        (dir_ / "strip.png").string() + " --gif " + (dir_ / "ep.gif").string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_GT(fs::file_size(dir_ / "strip.png"), 1000u);
  EXPECT_GT(fs::file_size(dir_ / "ep.gif"), 1000u);
  expect_error(ffr("render --episode " + write("junk.json", "{}") + " --out " + (dir_ / "x.png").string()),
               "junk.json");
}


TEST_F(Cli, PlannerCommandsRejectBadSettings) {
  expect_error(ffr("plan --planner astar"), "planner");
  expect_error(ffr("plan --param no_such_key=1"), "no_such_key");
  expect_error(ffr("plan --param range"), "--param 'range'");
  expect_error(ffr("plan --plan-set schedule.warp=2"), "schedule.warp");
  expect_error(ffr("plan --optimizer ipopt"), "ipopt");
  expect_error(ffr("plan --render"), "--render needs --out");
  expect_error(ffr("dataset --task r2t,,r2a --out " + (dir_ / "d.h5").string()), "empty item");
  expect_error(ffr("compare --task r2t --methods appo --policies " + dir_.string() + " --out " + (dir_ / "cmp").string()), "appo-r2t-s1");
  expect_error(ffr("train --task r2t --warm-start " + write("not.h5", "plain text") + " --out " +
                   (dir_ / "run").string()),
               "not.h5");
}

TEST_F(Cli, PlanWritesPlansMetricsAndEpisodes) {
  const fs::path out = dir_ / "plan";
  const Outcome o = ffr("plan --task r2t --seed 2 --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("solved"));
  for (const char* f : {"settings.json", "plans.json", "metrics.csv", "summary.json", "episodes/episode_000.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  std::ifstream in(out / "plans.json");
  const nlohmann::json plans = nlohmann::json::parse(in);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0]["status"], "solved");
  EXPECT_GT(plans[0]["makespan_scheduled"].get<double>(), 0.0);
}

TEST_F(Cli, DatasetRecordsThePlannersEpisodes) {
  const fs::path file = dir_ / "demos.h5";
  const Outcome o = ffr("dataset --task r2t --episodes 1 --seed 3 --out " + file.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("1 kept"));
  EXPECT_GT(fs::file_size(file), 0u);
}

TEST_F(Cli, ExportWritesAPolicyFileAndRefusesToOverwriteIt) {
  const std::string out = (dir_ / "appo-r2t.ffrp").string();
  const std::string policy = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-r2t";
  const Outcome first = ffr("export --policy " + policy + " --out " + out);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_THAT(first.output, HasSubstr("wrote " + out));
  std::ifstream in(out, std::ios::binary);
  std::string magic(4, '\0');
  in.read(magic.data(), 4);
  EXPECT_EQ(magic, "FFRP");
  expect_error(ffr("export --policy " + policy + " --out " + out), "--overwrite");
  EXPECT_EQ(ffr("export --policy " + policy + " --out " + out + " --overwrite").status, 0);
  expect_error(ffr("export --policy " + write("junk.pt", "junk") + " --out " + (dir_ / "x.ffrp").string()),
               "is not a readable ffr checkpoint");
  EXPECT_FALSE(fs::exists(dir_ / "x.ffrp"));
}

TEST_F(Cli, GeneralizeTestsAGivenPolicyBesideGreedyAndRefusesMixedModes) {
  const std::string policy = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-r2t";
  const std::string out = (dir_ / "gen").string();
  const Outcome o = ffr("analyze generalize --policy " + policy + " --test r2a --test-modules 6,8 --episodes 1 --out " + out);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("r2t,r2a,6,0,policy,"));
  EXPECT_THAT(o.output, HasSubstr("r2t,r2a,8,0,greedy,"));
  EXPECT_TRUE(fs::exists(out + "/generalize.csv"));
  const std::string mode = "give one: --train for a method's policies, --policy for run folders";
  expect_usage_error(ffr("analyze generalize --test r2a"), "--train/--policy: " + mode);
  expect_usage_error(ffr("analyze generalize --train r2t --policy " + policy + " --test r2a"), "--train/--policy: " + mode);
  expect_usage_error(ffr("analyze generalize --policy " + policy + " --test r2a --seeds 1,2"),
                     "--seeds: applies to --train; --policy tests the given run folders beside greedy");
  expect_usage_error(ffr("analyze generalize --train r2t --test r2a --test-modules 20"),
                     "--test-modules: applies to --policy only");
  expect_error(ffr("analyze generalize --policy " + policy + " --test holdout --holdout " + (dir_ / "none").string() +
                   " --out " + (dir_ / "h").string()),
               "holdout.json");
}

TEST_F(Cli, DatasetRecordsAScriptedControllerInsteadOfThePlanner) {
  const std::string out = (dir_ / "greedy.h5").string();
  const Outcome o = ffr("dataset --controller greedy --task r2t --modules 6 --episodes 2 --seed 4 --out " + out);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("controller greedy · 2 episodes"));
  EXPECT_TRUE(fs::exists(out));
  expect_error(ffr("dataset --controller walk --task r2t --episodes 1 --out " + (dir_ / "w.h5").string()),
               "unknown controller 'walk'");
  const Outcome both = ffr("dataset --controller greedy --planner rrtstar --task r2t --episodes 1 --out " +
                           (dir_ / "b.h5").string());
  EXPECT_EQ(both.status, 2) << both.output;
  EXPECT_THAT(both.output, HasSubstr("--planner"));
}

TEST_F(Cli, TrainRefusesAnUnknownBaseAndAnInitFromOfAnotherLayout) {
  expect_usage_error(ffr("train --base planner --out " + (dir_ / "x").string()),
                     "--base: 'planner' is unknown: use none or greedy");
  const std::string source = (dir_ / "source").string();
  const std::string tiny = " --modules 6 --steps 1 --set learn.worlds=1 --set learn.env_threads=1 --set episode.t_max=20";
  ASSERT_EQ(ffr("train --algo ippo1 --base greedy" + tiny + " --out " + source).status, 0);
  expect_error(ffr("train --algo ippo1 --base greedy --init-from " + source + tiny +
                   " --set observation.neighbours=4 --out " + (dir_ / "fewer").string()),
               "observes 77 values per module but this run observes 45");
  const Outcome started = ffr("train --algo appo --base greedy --init-from " + source + tiny + " --out " +
                              (dir_ / "curriculum").string());
  ASSERT_EQ(started.status, 0) << started.output;
  EXPECT_THAT(started.output, HasSubstr("initialised from " + source + ": the actor (critics fresh"));
  std::ifstream settings(dir_ / "curriculum" / "settings.json");
  const nlohmann::json j = nlohmann::json::parse(settings);
  EXPECT_EQ(j["settings"]["learn"]["init_from"], source);
  EXPECT_EQ(j["settings"]["learn"]["base"], "greedy");
}

TEST_F(Cli, APolicyThatObservesLatchStrainEvaluatesButIsNotExported) {
  const std::string run = (dir_ / "strain").string();
  const std::string tiny = " --modules 6 --steps 1 --set learn.worlds=1 --set learn.env_threads=1 --set episode.t_max=20";
  ASSERT_EQ(ffr("train --algo ippo1 --set observation.latch_strain=true" + tiny + " --out " + run).status, 0);
  const Outcome evaluated = ffr("eval --policy " + run + " --modules 6 --episodes 1");
  EXPECT_EQ(evaluated.status, 0) << evaluated.output;
  expect_error(ffr("train --algo ippo1 --init-from " + run + tiny + " --out " + (dir_ / "plain").string()),
               "observes 79 values per module but this run observes 77");
  expect_error(ffr("export --policy " + run + " --out " + (dir_ / "strain.ffrp").string()),
               "observes its latches' strain (observation.latch_strain)");
  EXPECT_FALSE(fs::exists(dir_ / "strain.ffrp"));
}

TEST_F(Cli, TrainFlagsReachTheSettingsTypedAndNamesAreCheckedByFlag) {
  expect_usage_error(ffr("train --algo ppo --out " + (dir_ / "x").string()),
                     "--algo: 'ppo' is unknown: use appo, ippo1, ippo2, mfppo, copo or fixed-alpha");
  expect_error(ffr("compare --task r2t --methods appo,ppo9 --out " + (dir_ / "c").string()), "--methods: 'ppo9' is unknown");
  // A flag's value is the setting itself, not its text: every digit of --alpha arrives.
  const std::string tiny = " --modules 6 --steps 1 --set learn.worlds=1 --set learn.env_threads=1 --set episode.t_max=20";
  const Outcome o = ffr("train --algo fixed-alpha --alpha 0.123456789 --base none --task r2a" + tiny + " --out " +
                        (dir_ / "alpha").string());
  ASSERT_EQ(o.status, 0) << o.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "alpha" / "settings.json"));
  EXPECT_EQ(j["settings"]["learn"]["alpha"], 0.123456789);
  EXPECT_EQ(j["settings"]["learn"]["algo"], "fixed-alpha");
  EXPECT_EQ(j["settings"]["learn"]["base"], "none");
  EXPECT_EQ(j["settings"]["learn"]["steps"], 1);
  EXPECT_EQ(j["settings"]["task"]["name"], "r2a");
  EXPECT_EQ(j["settings"]["task"]["modules"], 6);
}

/// The data of a viewer page (`ffr view`, --render), parsed.
nlohmann::json viewer_data(const fs::path& page) {
  std::ifstream in(page);
  const std::string html(std::istreambuf_iterator<char>(in), {});
  const std::string open = "id=\"ffr-data\">";
  const std::size_t begin = html.find(open) + open.size();
  return nlohmann::json::parse(html.substr(begin, html.find("</script>", begin) - begin));
}

TEST_F(Cli, ViewWritesOnePageOfEpisodesSideBySideAndRefusesBadEpisodes) {
  const fs::path greedy = dir_ / "greedy", idle = dir_ / "idle", other = dir_ / "other";
  ASSERT_EQ(ffr("rollout --task r2t --controller greedy --episodes 1 --render --out " + greedy.string()).status, 0);
  ASSERT_EQ(ffr("rollout --task r2t --controller idle --episodes 1 --set episode.t_max=20 --out " + idle.string()).status, 0);
  ASSERT_EQ(ffr("rollout --task r2a --controller idle --episodes 1 --set episode.t_max=5 --out " + other.string()).status, 0);
  // --render writes the page beside the film strips.
  EXPECT_TRUE(fs::exists(greedy / "episode_0.gif"));
  EXPECT_EQ(viewer_data(greedy / "view.html")["runs"][0]["label"], "greedy");
  const std::string a = (greedy / "episodes/episode_000.json").string(), b = (idle / "episodes/episode_000.json").string();
  const fs::path page = dir_ / "side.html";
  const Outcome o = ffr("view --episode " + a + " --episode " + b + " --out " + page.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("2 episodes side by side"));
  const nlohmann::json data = viewer_data(page);
  ASSERT_EQ(data["runs"].size(), 2u);
  EXPECT_EQ(data["runs"][1]["label"], "idle");
  EXPECT_EQ(data["runs"][1]["episodes"][0]["frames"].size(), 21u);
  expect_error(ffr("view --episode " + a + " --out " + page.string()), "--overwrite");
  EXPECT_EQ(ffr("view --episode " + a + " --overwrite --out " + page.string()).status, 0);
  expect_error(ffr("view --episode " + a + " --episode " + (other / "episodes/episode_000.json").string() + " --out " +
                   (dir_ / "x.html").string()),
               "episodes of different tasks cannot play side by side");
  expect_error(ffr("view --episode " + (dir_ / "nope.json").string()), "nope.json");
  expect_error(ffr("view --episode " + write("junk.json", "{\"task\": 1}") + " --out " + (dir_ / "x.html").string()),
               "junk.json");
  expect_error(ffr("view --episode " + write("broken.json", "{\"task\"") + " --out " + (dir_ / "x.html").string()),
               "broken.json");
  expect_error(ffr("view --episode " + a + " --out " + write("plain", "x") + "/x.html"), "plain");
  expect_error(ffr("rollout --render --episodes 1"), "--render needs --out");
  EXPECT_FALSE(fs::exists(dir_ / "x.html"));
}

TEST_F(Cli, EvalPrintsAScriptedControllerBesideThePolicyOnTheSameEpisodes) {
  const std::string policy = std::string(FFR_SOURCE_DIR) + "/data/policies/appo-r2t";
  const std::string out = (dir_ / "eval").string();
  const Outcome o =
      ffr("eval --policy " + policy + " --episodes 2 --seed 3 --deterministic --beside greedy --render --out " + out);
  ASSERT_EQ(o.status, 0) << o.output;
  // The viewer plays the policy's episodes and greedy's on the same seeds in step.
  const nlohmann::json view = viewer_data(dir_ / "eval" / "view.html");
  ASSERT_EQ(view["runs"].size(), 2u);
  EXPECT_EQ(view["runs"][0]["label"], "appo-r2t");
  EXPECT_EQ(view["runs"][1]["label"], "greedy");
  ASSERT_EQ(view["runs"][1]["episodes"].size(), 2u);
  EXPECT_EQ(view["runs"][0]["episodes"][1]["seed"], view["runs"][1]["episodes"][1]["seed"]);
  EXPECT_THAT(o.output, HasSubstr("metric                     policy    ± SEM     greedy    ± SEM"));
  std::ifstream in(dir_ / "eval" / "settings.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["beside"]["controller"], "greedy");
  EXPECT_EQ(j["beside"]["summary"]["MC"]["n"], 2);
  expect_error(ffr("eval --policy " + policy + " --episodes 1 --beside walk --out " + (dir_ / "w").string()),
               "unknown controller 'walk'");
}

}  // namespace

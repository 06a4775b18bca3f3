// The episode viewer's page (render/viewer.hpp): what `ffr view` writes. The page's
// behaviour is tested in Chromium (tests/web); here, what the file holds and refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/file_io.hpp"
#include "render/viewer.hpp"

namespace ffr {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

EpisodeRecord episode(const std::string& task, int steps) {
  EpisodeRecord r;
  r.task = task;
  r.controller = "greedy";
  r.seed = 18446744073709551615ULL;
  r.goals = {Vec2(0, 0), Vec2(1, 0)};
  r.target_parents = {-1, 0};
  for (int s = 0; s <= steps; ++s) {
    r.frames.push_back({s, {Vec2(0, 0), Vec2(1 + 0.1 * s, 0)}, {-1, 0}, 0, {Vec2(0, 0), Vec2(1, 0)}, {0, -0.5f}, {0, 0.7f}});
  }
  r.events = {{1, ConflictKind::collision, 1, 0}};
  return r;
}

/// The JSON that the page's data element holds, parsed.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"ffr-data\">";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

std::string refusal(const std::vector<ViewerRun>& runs) {
  try {
    check_viewer_runs(runs);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Viewer, ThePageHoldsItsDataAndScriptAndNeedsNoNetwork) {
  const std::string html = viewer_html({{"greedy", "a.json", {episode("r2t", 3)}}}, "demo");
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("<script src")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
  EXPECT_THAT(html, HasSubstr("<script type=\"module\">"));
  EXPECT_THAT(html, HasSubstr("class Panel"));  // the script itself, inlined
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["title"], "demo");
  ASSERT_EQ(data["runs"].size(), 1u);
  const nlohmann::json& e = data["runs"][0]["episodes"][0];
  EXPECT_EQ(e["seed"], "18446744073709551615");  // as text: a script's double would round it
  EXPECT_EQ(e["frames"][2]["reward"][1], -0.5);
  EXPECT_EQ(e["frames"][2]["vx"][1], 1);
  EXPECT_EQ(data["palette"]["moving"]["fill"], "#4682b4");
}

TEST(Viewer, StringsFromFilesCannotCloseTheDataElement) {
  const std::string task = "</script><script>window.injected = 1</script><!--";
  EpisodeRecord e = episode(task, 2);
  e.controller = "<img src=x onerror=alert(1)> & more";
  const std::string html = viewer_html({{e.controller, "a.json", {e}}}, "</title>");
  // Two closing tags: the data element's and the module script's, none from the data.
  std::size_t closings = 0;
  for (std::size_t at = html.find("</script>"); at != std::string::npos; at = html.find("</script>", at + 1)) ++closings;
  EXPECT_EQ(closings, 2u);
  EXPECT_THAT(html, Not(HasSubstr("<img src=x")));
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["runs"][0]["episodes"][0]["task"], task);
  EXPECT_EQ(data["runs"][0]["label"], e.controller);
  EXPECT_EQ(data["title"], "</title>");
}

TEST(Viewer, RefusesRunsThatCannotPlaySideBySide) {
  EXPECT_THAT(refusal({}), HasSubstr("no episode to show"));
  EXPECT_THAT(refusal({{"greedy", "a.json", {}}}), HasSubstr("no episode to show in a.json"));
  EXPECT_THAT(refusal({{"greedy", "a.json", {episode("r2t", 3)}}, {"idle", "b.json", {episode("r2a", 3)}}}),
              HasSubstr("episodes of different tasks cannot play side by side: b.json plays r2a with 2 modules, "
                        "a.json r2t with 2"));
  EpisodeRecord moved = episode("r2t", 3);
  moved.goals[1] = Vec2(2, 0);
  EXPECT_THAT(refusal({{"greedy", "a.json", {episode("r2t", 3)}}, {"idle", "b.json", {moved}}}),
              HasSubstr("b.json and a.json both play r2t, but to different goals"));
  EXPECT_THAT(refusal({{"greedy", "a.json", {episode("r2t", 3)}},
                       {"idle", "b.json", {episode("r2t", 3), episode("r2t", 3)}}}),
              HasSubstr("b.json has 2 episodes and a.json 1"));
  EpisodeRecord slower = episode("r2t", 3);
  slower.dt = 0.2;
  EXPECT_THAT(refusal({{"greedy", "a.json", {episode("r2t", 3)}}, {"idle", "b.json", {slower}}}),
              HasSubstr("cannot play side by side on one timeline: b.json has dt = 0.2"));
  EpisodeRecord shuffled = episode("r2t", 3);
  std::swap(shuffled.frames[1], shuffled.frames[2]);
  EXPECT_THAT(refusal({{"greedy", "a.json", {shuffled}}}), HasSubstr("a.json: frame 2 is at step 1, not after step 2"));
  // Episodes of one task but of different lengths play side by side.
  EXPECT_EQ(refusal({{"greedy", "a.json", {episode("r2t", 3)}}, {"idle", "b.json", {episode("r2t", 9)}}}), "accepted");
}

TEST(Viewer, WritesThePageAtomicallyAndNamesAnUnwritablePath) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ffr_viewer_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<ViewerRun> runs = {{"greedy", "a.json", {episode("r2t", 3)}}};
  write_viewer(runs, "t", (dir / "view.html").string());
  EXPECT_EQ(read_file((dir / "view.html").string()), viewer_html(runs, "t"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left behind
  write_file_atomic((dir / "plain").string(), "x");
  try {
    write_viewer(runs, "t", (dir / "plain" / "view.html").string());
    ADD_FAILURE() << "wrote under a plain file";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("plain"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ffr

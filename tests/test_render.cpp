// Cairo through <cairo/...>: test targets get only the project include folders, not pkg-config's.
#include <cairo/cairo.h>
#include <gif_lib.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "env/env.hpp"
#include "env/task.hpp"
#include "error_of.hpp"
#include "render/colours.hpp"
#include "render/gif_writer.hpp"
#include "render/render.hpp"
#include "render/scenes.hpp"
#include "render/strip_layout.hpp"

namespace ffr {
namespace {

namespace fs = std::filesystem;
using colours::Rgb;
using test::error_of;

/// A fresh folder per test, removed afterwards.
class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() /
              ("ffr_render_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  fs::path folder_;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct Png {
  explicit Png(const std::string& path) : surface(cairo_image_surface_create_from_png(path.c_str())) {
    EXPECT_EQ(cairo_surface_status(surface.get()), CAIRO_STATUS_SUCCESS) << path;
  }
  int width() const { return cairo_image_surface_get_width(surface.get()); }
  int height() const { return cairo_image_surface_get_height(surface.get()); }
  Rgb at(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface.get()) +
                               y * cairo_image_surface_get_stride(surface.get());
    std::uint32_t argb = 0;
    std::memcpy(&argb, row + 4 * x, sizeof argb);
    return {static_cast<std::uint8_t>(argb >> 16), static_cast<std::uint8_t>(argb >> 8),
            static_cast<std::uint8_t>(argb)};
  }
  Rgb at(const Vec2& pixel) const {
    return at(static_cast<int>(std::floor(pixel.x())), static_cast<int>(std::floor(pixel.y())));
  }

  struct Release {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  };
  std::unique_ptr<cairo_surface_t, Release> surface;
};

::testing::AssertionResult same_colour(Rgb actual, Rgb expected) {
  if (actual == expected) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "colour (" << int{actual.r} << ", " << int{actual.g} << ", "
                                       << int{actual.b} << ") instead of (" << int{expected.r} << ", "
                                       << int{expected.g} << ", " << int{expected.b} << ")";
}

/// Three modules in a row, 2 and 1 latched towards 0.
Configuration row_of_three() {
  Configuration config;
  config.name = "row";
  config.positions = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)};
  config.parents = {kNoParent, 0, 1};
  return config;
}

/// `modules` in a row moving up by 0.1 per frame towards goals one unit above their start,
/// frames at steps 0, 10, 20, ...
EpisodeRecord rising_row(int modules, int frames) {
  EpisodeRecord episode;
  episode.task = "rise";
  episode.seed = 3;
  for (int i = 0; i < modules; ++i) {
    episode.goals.emplace_back(i, 1.0);
    episode.target_parents.push_back(i == 0 ? kNoParent : i - 1);
  }
  for (int f = 0; f < frames; ++f) {
    RecordedFrame frame;
    frame.step = 10 * f;
    for (int i = 0; i < modules; ++i) frame.positions.emplace_back(i, 0.1 * f);
    frame.parents.assign(modules, kNoParent);
    episode.frames.push_back(frame);
  }
  return episode;
}

TEST_F(RenderTest, ConfigurationPngFitsTheModulesAndDrawsThemInTheModuleColour) {
  RenderOptions options;
  options.pixels_per_unit = 40;
  options.margin = 1.0;
  options.labels = false;
  const std::string file = path("row.png");
  render_configuration(row_of_three(), file, options);

  EXPECT_EQ(read_bytes(file).substr(0, 8), "\x89PNG\r\n\x1a\n");
  const Png png(file);
  // Disks span x in [-0.5, 2.5] and y in [-0.5, 0.5]; one unit of margin on each side.
  EXPECT_EQ(png.width(), (3 + 2) * 40);
  EXPECT_EQ(png.height(), (1 + 2) * 40);
  // World (0, 0) is 1.5 units from the left and the bottom edge.
  EXPECT_TRUE(same_colour(png.at(60, 60), colours::moving.fill));
  EXPECT_TRUE(same_colour(png.at(140, 60), colours::moving.fill));
  // The latch 1 -> 0 runs between their centres, here through world (0.65, 0).
  EXPECT_TRUE(same_colour(png.at(86, 60), colours::latch));
  EXPECT_TRUE(same_colour(png.at(86, 70), colours::moving.fill));
  EXPECT_TRUE(same_colour(png.at(5, 5), colours::background));
  EXPECT_TRUE(same_colour(png.at(100, 110), colours::background));
}

TEST_F(RenderTest, ConfigurationSvgIsAnSvgDocument) {
  const std::string file = path("row.svg");
  render_configuration(row_of_three(), file);
  EXPECT_NE(read_bytes(file).find("<svg"), std::string::npos);
}

TEST_F(RenderTest, WritesCreateFoldersAndLeaveNoTemporaryFiles) {
  const std::string file = path("a/b/row.png");
  render_configuration(row_of_three(), file);
  EXPECT_TRUE(fs::is_regular_file(file));
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder_ / "a" / "b")) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(RenderTest, FilmStripGrowsWiderWithPanelsAndWrapsAfterFour) {
  const EpisodeRecord episode = rising_row(12, 11);
  render_film_strip(episode, {0, 10}, path("two.png"));
  render_film_strip(episode, {0, 10, 20, 30}, path("four.png"));
  render_film_strip(episode, {0, 10, 20, 30, 40}, path("five.png"));
  const Png two(path("two.png")), four(path("four.png")), five(path("five.png"));
  EXPECT_GT(four.width(), two.width());
  EXPECT_EQ(five.width(), four.width());
  EXPECT_GT(five.height(), four.height());
}

TEST_F(RenderTest, FilmStripWithoutStepsShowsSixEvenlySpacedSteps) {
  const EpisodeRecord episode = rising_row(6, 31);  // steps 0..300
  render_film_strip(episode, {}, path("default.png"));
  render_film_strip(episode, {0, 60, 120, 180, 240, 300}, path("explicit.png"));
  EXPECT_EQ(read_bytes(path("default.png")), read_bytes(path("explicit.png")));
}

TEST_F(RenderTest, FilmStripRingsConflictCausesFromTheirEventStepOnAndColoursStates) {
  EpisodeRecord episode = rising_row(4, 3);  // steps 0, 10, 20
  episode.frames[2].positions[0] = episode.goals[0];
  episode.frames[2].terminated = module_bit(1);
  episode.events.push_back({10, ConflictKind::collision, 2, 3});
  const std::vector<int> steps{0, 10, 20};
  RenderOptions options;
  options.labels = false;
  const std::string file = path("strip.png");
  render_film_strip(episode, steps, file, options);

  // Where a module's centre and the middle of its ring land in panel k.
  std::vector<Scene> panels;
  for (const int step : steps) panels.push_back(frame_scene(episode, frame_at_step(episode, step, file), "x"));
  const StripLayout layout = strip_layout(panels, options);
  const auto pixel = [&](int k, int module, double from_centre) -> Vec2 {
    const Vec2 p = episode.frames[k].positions[module] + Vec2(from_centre, 0);
    return layout.panel_origin(k) + Vec2(layout.panel.scene_left(), 0) + layout.panel.view.to_pixels(p);
  };
  const Png png(file);
  ASSERT_EQ(png.width(), layout.width());
  ASSERT_EQ(png.height(), layout.height());
  const double ring = 0.5 - 0.065;  // middle of the ring just inside the rim

  EXPECT_TRUE(same_colour(png.at(pixel(0, 2, ring)), colours::moving.fill));
  EXPECT_TRUE(same_colour(png.at(pixel(1, 2, ring)), colours::collision));
  EXPECT_TRUE(same_colour(png.at(pixel(2, 2, ring)), colours::collision));
  EXPECT_TRUE(same_colour(png.at(pixel(1, 3, ring)), colours::moving.fill)) << "the other module is not the cause";

  EXPECT_TRUE(same_colour(png.at(pixel(0, 0, 0)), colours::moving.fill));
  EXPECT_TRUE(same_colour(png.at(pixel(2, 0, 0)), colours::at_goal.fill));
  EXPECT_TRUE(same_colour(png.at(pixel(2, 1, 0)), colours::terminated.fill));
}

TEST_F(RenderTest, FilmStripSvgIsAnSvgDocument) {
  const std::string file = path("strip.svg");
  render_film_strip(rising_row(4, 3), {0, 20}, file);
  EXPECT_NE(read_bytes(file).find("<svg"), std::string::npos);
}

struct GifSummary {
  int width = 0;
  int height = 0;
  int images = 0;
  int delay = -1;
};

GifSummary read_gif(const std::string& path) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  EXPECT_NE(gif, nullptr) << GifErrorString(error);
  if (gif == nullptr) return {};
  GifSummary summary;
  EXPECT_EQ(DGifSlurp(gif), GIF_OK) << GifErrorString(gif->Error);
  summary.width = gif->SWidth;
  summary.height = gif->SHeight;
  summary.images = gif->ImageCount;
  GraphicsControlBlock control{};
  if (gif->ImageCount > 0 && DGifSavedExtensionToGCB(gif, 0, &control) == GIF_OK) summary.delay = control.DelayTime;
  DGifCloseFile(gif, &error);
  return summary;
}

TEST_F(RenderTest, GifLoopsForeverWithOneImagePerStrideAndTheLastFrame) {
  RenderOptions options;
  options.gif_stride = 3;
  options.gif_delay_cs = 7;

  render_gif(rising_row(5, 7), path("seven.gif"), options);  // frames 0, 3, 6
  const std::string bytes = read_bytes(path("seven.gif"));
  EXPECT_EQ(bytes.substr(0, 6), "GIF89a");
  EXPECT_NE(bytes.find("NETSCAPE2.0"), std::string::npos);
  const GifSummary seven = read_gif(path("seven.gif"));
  EXPECT_EQ(seven.images, 3);
  EXPECT_EQ(seven.delay, 7);
  EXPECT_GT(seven.width, 0);
  EXPECT_GT(seven.height, 0);

  render_gif(rising_row(5, 8), path("eight.gif"), options);  // frames 0, 3, 6 and the last, 7
  EXPECT_EQ(read_gif(path("eight.gif")).images, 4);

  options.gif_stride = 1;
  render_gif(rising_row(5, 8), path("all.gif"), options);
  EXPECT_EQ(read_gif(path("all.gif")).images, 8);
}

/// The picture a GIF viewer shows after the first `images` images, and the largest
/// image after the first, as a fraction of the screen.
struct GifReplay {
  std::vector<Rgb> pixels;
  double largest_update = 0;
};

GifReplay replay_gif(const std::string& path, int images) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  GifReplay replay;
  if (gif == nullptr || DGifSlurp(gif) != GIF_OK) {
    ADD_FAILURE() << "cannot read " << path;
    return replay;
  }
  replay.pixels.assign(static_cast<std::size_t>(gif->SWidth) * gif->SHeight, Rgb{});
  for (int k = 0; k < std::min(images, gif->ImageCount); ++k) {
    const SavedImage& image = gif->SavedImages[k];
    const GifImageDesc& at = image.ImageDesc;
    GraphicsControlBlock control{};
    DGifSavedExtensionToGCB(gif, k, &control);
    if (k > 0) {
      replay.largest_update = std::max(replay.largest_update,
                                       double(at.Width) * at.Height / (double(gif->SWidth) * gif->SHeight));
    }
    for (int y = 0; y < at.Height; ++y) {
      for (int x = 0; x < at.Width; ++x) {
        const int index = image.RasterBits[y * at.Width + x];
        if (index == control.TransparentColor) continue;
        const GifColorType c = gif->SColorMap->Colors[index];
        replay.pixels[(at.Top + y) * gif->SWidth + at.Left + x] = {c.Red, c.Green, c.Blue};
      }
    }
  }
  DGifCloseFile(gif, &error);
  return replay;
}

TEST_F(RenderTest, GifFramesStoreOnlyChangesYetReplayToTheFullPicture) {
  // Played backwards the episode has the same fit and captions, so the GIF's first, complete
  // image must equal what the forward GIF shows at its end.
  EpisodeRecord forward = rising_row(5, 8);
  forward.events.push_back({30, ConflictKind::closure, 1, 2});
  EpisodeRecord backward = forward;
  std::reverse(backward.frames.begin(), backward.frames.end());
  render_gif(forward, path("forward.gif"));
  render_gif(backward, path("backward.gif"));

  const GifReplay end = replay_gif(path("forward.gif"), 8);
  const GifReplay start = replay_gif(path("backward.gif"), 1);
  ASSERT_FALSE(end.pixels.empty());
  EXPECT_TRUE(end.pixels == start.pixels);
  EXPECT_LT(end.largest_update, 0.9);
}

TEST(GifPalette, HasEveryDrawnColourExactlyAndMapsOthersNearby) {
  GifPalette palette;
  ASSERT_EQ(palette.colours().size(), 256U);
  for (const Rgb colour : colours::drawn) {
    EXPECT_NE(palette.nearest(colour), GifPalette::kUnchanged);
    EXPECT_TRUE(same_colour(palette.colours()[palette.nearest(colour)], colour));
  }
  const Rgb between{100, 140, 60};
  const Rgb nearest = palette.colours()[palette.nearest(between)];
  EXPECT_LE(std::abs(nearest.r - between.r) + std::abs(nearest.g - between.g) + std::abs(nearest.b - between.b), 40);
}

TEST_F(RenderTest, RejectsUnknownFileTypes) {
  EXPECT_EQ(error_of([&] { render_configuration(row_of_three(), "x.jpg"); }),
            "cannot render to 'x.jpg': use .png or .svg");
  EXPECT_EQ(error_of([&] { render_film_strip(rising_row(3, 2), {}, "x.gif"); }),
            "cannot render to 'x.gif': use .png or .svg");
  EXPECT_EQ(error_of([&] { render_gif(rising_row(3, 2), "x.png"); }), "cannot render to 'x.png': use .gif");
  EXPECT_FALSE(fs::exists("x.jpg"));
}

TEST_F(RenderTest, UnwritablePathIsAnErrorNamingIt) {
  const std::string blocker = path("file");
  std::ofstream(blocker) << "not a folder";
  const std::string below = blocker + "/strip.png";
  const std::string message = error_of([&] { render_film_strip(rising_row(3, 2), {0}, below); });
  EXPECT_NE(message.find("cannot render to '" + below + "'"), std::string::npos) << message;
  const std::string gif = blocker + "/a.gif";
  EXPECT_NE(error_of([&] { render_gif(rising_row(3, 2), gif); }).find(gif), std::string::npos);
}

TEST_F(RenderTest, MissingStepIsAnErrorNamingTheRange) {
  const std::string file = path("strip.png");
  const std::string message = error_of([&] { render_film_strip(rising_row(3, 31), {0, 450}, file); });
  EXPECT_NE(message.find("episode has no step 450 (steps 0..300)"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(RenderTest, InconsistentInputIsAnError) {
  Configuration config = row_of_three();
  config.parents[2] = 7;
  EXPECT_NE(error_of([&] { render_configuration(config, path("bad.png")); }).find("module 2 has parent 7"),
            std::string::npos);
  EpisodeRecord episode = rising_row(3, 2);
  episode.frames[1].positions.pop_back();
  EXPECT_NE(error_of([&] { render_gif(episode, path("bad.gif")); }).find("frame at step 10 has 2 positions"),
            std::string::npos);
  RenderOptions options;
  options.gif_stride = 0;
  EXPECT_NE(error_of([&] { render_gif(rising_row(3, 2), path("bad.gif"), options); }).find("gif_stride"),
            std::string::npos);
}

TEST(RenderFrame, DrawsTheRunningEpisodeInAViewOfItsStartAndGoals) {
  Configuration target = row_of_three();
  target.translate(Vec2(0, 2));
  EnvSettings settings;
  settings.task.jitter = 0;
  Env env(std::make_shared<const Task>(make_task("up", row_of_three(), target, false)), settings);
  env.reset(1);
  RenderOptions options;
  options.labels = false;
  const RgbImage image = render_frame(env, options);
  // Modules span y in [-0.5, 0.5], goals y in [1.5, 2.5], x in [-0.5, 2.5]; one unit of margin,
  // and a caption band under the scene.
  EXPECT_EQ(image.width, 5 * 40);
  EXPECT_GT(image.height, 5 * 40);
  ASSERT_EQ(image.pixels.size(), static_cast<std::size_t>(image.width) * image.height * 3);
  const auto at = [&](int x, int y) {
    const std::uint8_t* p = image.pixels.data() + (static_cast<std::size_t>(y) * image.width + x) * 3;
    return Rgb{p[0], p[1], p[2]};
  };
  // Module 0 is at world (0, 0): 1.5 units from the left, 1.5 above the scene's bottom edge.
  EXPECT_TRUE(same_colour(at(60, 5 * 40 - 60), colours::moving.fill));
  EXPECT_TRUE(same_colour(at(5, 5), colours::background));

  std::vector<float> up(static_cast<std::size_t>(env.size()) * Env::kActionSize, 0.0f);
  for (int i = 0; i < env.size(); ++i) up[static_cast<std::size_t>(i) * Env::kActionSize + 1] = 1.0f;
  for (int t = 0; t < 5; ++t) env.step(up);
  const RgbImage moved = render_frame(env, options);
  EXPECT_EQ(moved.width, image.width);
  EXPECT_EQ(moved.height, image.height);
  EXPECT_NE(moved.pixels, image.pixels);
  options.pixels_per_unit = 0;
  EXPECT_NE(error_of([&] { render_frame(env, options); }).find("pixels_per_unit"), std::string::npos);
}

}  // namespace
}  // namespace ffr

#include "render/render.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "render/canvas.hpp"
#include "render/gif_writer.hpp"
#include "render/glyphs.hpp"
#include "render/legend.hpp"
#include "render/output.hpp"
#include "render/scenes.hpp"
#include "render/strip_layout.hpp"
#include "render/text.hpp"

namespace ffr {
namespace {

constexpr int kDefaultStripPanels = 6;

/// Frame indices spread evenly from the first frame to the last.
std::vector<int> default_steps(const EpisodeRecord& episode) {
  const int frames = static_cast<int>(episode.frames.size());
  std::vector<int> steps;
  for (int k = 0; k < kDefaultStripPanels; ++k) {
    const int index = static_cast<int>(std::lround(k * (frames - 1) / double(kDefaultStripPanels - 1)));
    const int step = episode.frames[index].step;
    if (steps.empty() || steps.back() != step) steps.push_back(step);
  }
  return steps;
}

/// Every stride-th frame index, and the last one so that the GIF ends on the outcome.
std::vector<std::size_t> gif_frames(std::size_t count, int stride) {
  std::vector<std::size_t> indices;
  for (std::size_t k = 0; k < count; k += static_cast<std::size_t>(stride)) indices.push_back(k);
  if (indices.back() != count - 1) indices.push_back(count - 1);
  return indices;
}

void draw_strip(cairo_t* cr, const EpisodeRecord& episode, std::span<const Scene> panels,
                const StripLayout& layout, const RenderOptions& options) {
  paint_background(cr);
  set_font(cr, 1.25 * layout.font_size, true);
  set_colour(cr, colours::text);
  draw_text(cr, episode_title(episode), layout.width() / 2.0, layout.title_height / 2.0, Align::centre);

  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Vec2 origin = layout.panel_origin(static_cast<int>(k));
    cairo_save(cr);
    cairo_translate(cr, origin.x(), origin.y());
    draw_panel_frame(cr, layout.panel.width, layout.panel.height());
    draw_panel(cr, panels[k], layout.panel, options);
    cairo_restore(cr);
  }
  draw_legend(cr, layout.grid_left(), layout.legend_top(), layout.content_width, layout.font_size);
}

}  // namespace

void render_configuration(const Configuration& config, const std::string& path, const RenderOptions& options) {
  require_extension(path, {".png", ".svg"});
  check_options(options, path);
  const Scene scene = configuration_scene(config, path);
  const PanelLayout layout = panel_layout({&scene, 1}, options);
  Canvas canvas(path, layout.width, layout.height());
  paint_background(canvas.context());
  draw_panel(canvas.context(), scene, layout, options);
  canvas.save();
}

void render_film_strip(const EpisodeRecord& episode, std::vector<int> steps, const std::string& path,
                       const RenderOptions& options) {
  require_extension(path, {".png", ".svg"});
  check_options(options, path);
  check_episode(episode, path);
  if (steps.empty()) steps = default_steps(episode);
  std::vector<Scene> panels;
  for (const int step : steps) {
    panels.push_back(frame_scene(episode, frame_at_step(episode, step, path), step_caption(step, episode.dt)));
  }
  const StripLayout layout = strip_layout(panels, options);
  Canvas canvas(path, layout.width(), layout.height());
  draw_strip(canvas.context(), episode, panels, layout, options);
  canvas.save();
}

void render_gif(const EpisodeRecord& episode, const std::string& path, const RenderOptions& options) {
  require_extension(path, {".gif"});
  check_options(options, path);
  check_episode(episode, path);
  std::vector<Scene> scenes;
  for (const std::size_t k : gif_frames(episode.frames.size(), options.gif_stride)) {
    const RecordedFrame& frame = episode.frames[k];
    scenes.push_back(
        frame_scene(episode, frame, episode_title(episode) + "  \u2014  " + step_caption(frame.step, episode.dt)));
  }
  const PanelLayout layout = panel_layout(scenes, options);
  GifWriter writer(path, layout.width, layout.height(), options.gif_delay_cs);
  const SurfaceHandle image(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width, layout.height()));
  check_cairo(cairo_surface_status(image.get()), path);
  for (const Scene& scene : scenes) {
    const ContextHandle cr(cairo_create(image.get()));
    paint_background(cr.get());
    draw_panel(cr.get(), scene, layout, options);
    check_cairo(cairo_status(cr.get()), path);
    writer.add_frame(image.get());
  }
  write_output(path, writer.finish());
}

RgbImage render_frame(const Env& env, const RenderOptions& options) {
  const std::string name = "an RGB frame";
  check_options(options, name);
  const Task& task = env.task();
  // The start's scene only widens the view, so that the picture keeps its size while the
  // modules move within the start's and the target's extent.
  Scene start;
  start.radius = task.start.radius;
  start.positions = task.start.positions;
  const std::array scenes = {env_scene(env, step_caption(env.step_count(), env.settings().world.dt)), start};
  const PanelLayout layout = panel_layout(scenes, options);
  const SurfaceHandle surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height()));
  check_cairo(cairo_surface_status(surface.get()), name);
  {
    const ContextHandle cr(cairo_create(surface.get()));
    paint_background(cr.get());
    draw_panel(cr.get(), scenes[0], layout, options);
    check_cairo(cairo_status(cr.get()), name);
  }
  cairo_surface_flush(surface.get());
  RgbImage image;
  image.width = layout.width;
  image.height = layout.height();
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int y = 0; y < image.height; ++y) {
    // RGB24 keeps each pixel as a native-endian 32-bit word 0x00RRGGBB.
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    std::uint8_t* out = image.pixels.data() + static_cast<std::size_t>(y) * image.width * 3;
    for (int x = 0; x < image.width; ++x) {
      out[3 * x] = static_cast<std::uint8_t>(row[x] >> 16);
      out[3 * x + 1] = static_cast<std::uint8_t>(row[x] >> 8);
      out[3 * x + 2] = static_cast<std::uint8_t>(row[x]);
    }
  }
  return image;
}

}  // namespace ffr

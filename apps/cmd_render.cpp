#include <cstdio>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/file_io.hpp"
#include "env/record.hpp"
#include "env/shapes.hpp"
#include "render/render.hpp"

namespace ffr::cli {
namespace {

/// The flags of `ffr render`, and the work it does with them.
struct RenderCommand {
  std::string shape, episode, out, gif;
  int modules = 0;  ///< 0: a built-in's default count, or a file's own
  std::vector<int> steps;
  RenderOptions ro;
  bool no_labels = false;

  void operator()() const;
};

void RenderCommand::operator()() const {
  RenderOptions options = ro;
  options.labels = !no_labels;
  if (shape.empty() == episode.empty()) throw Error("render needs exactly one of --shape or --episode");
  if (out.empty() && gif.empty()) throw Error("render needs --out (and, for an episode, optionally --gif)");
  if (!shape.empty()) {
    if (!gif.empty()) throw Error("--gif draws an episode; use --episode");
    render_configuration(resolve_shape(shape, modules), out, options);
    std::printf("wrote %s\n", out.c_str());
    return;
  }
  const EpisodeRecord record = episode_from_json(read_json(episode), episode);
  if (!out.empty()) {
    render_film_strip(record, steps, out, options);
    std::printf("wrote %s\n", out.c_str());
  }
  if (!gif.empty()) {
    render_gif(record, gif, options);
    std::printf("wrote %s\n", gif.c_str());
  }
}

}  // namespace

void add_render(CLI::App& app, Run& run) {
  auto* render = app.add_subcommand("render", "Draw a shape, or an episode as a film strip and an animated GIF");
  const auto c = std::make_shared<RenderCommand>();
  auto* shape_opt = render->add_option("--shape", c->shape, "Built-in shape name or shape file to draw");
  auto* episode_opt = render->add_option("--episode", c->episode, "Episode record (JSON) written by rollout/eval")
                          ->check(CLI::ExistingFile);
  shape_opt->excludes(episode_opt);
  render->add_option("--modules", c->modules, "Modules (built-ins: 12 unless given; checked against a file's count)")
      ->check(CLI::Range(1, 64));
  render->add_option("--steps", c->steps, "Steps for the film strip (default: six evenly spaced)")->delimiter(',');
  render->add_option("--out", c->out, "Picture to write (.png or .svg)");
  render->add_option("--gif", c->gif, "Also write the episode as an animated GIF");
  render->add_option("--scale", c->ro.pixels_per_unit, "Pixels per module diameter")->check(CLI::Range(4, 400));
  render->add_option("--gif-stride", c->ro.gif_stride, "Draw every k-th step in the GIF")->check(CLI::Range(1, 1000));
  render->add_flag("--no-labels", c->no_labels, "Do not number the modules");
  render->callback([&run, c] { run = [c] { (*c)(); }; });
}

}  // namespace ffr::cli

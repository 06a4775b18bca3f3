#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "env/configuration.hpp"
#include "env/record.hpp"

namespace ffr {

class Env;

/// How pictures are drawn. Sizes are in pixels; everything else scales with the scene.
struct RenderOptions {
  int pixels_per_unit = 40;     ///< pixels per module diameter
  double margin = 1.0;          ///< empty border around the scene, in module diameters
  bool labels = true;           ///< module indices inside the disks
  bool show_targets = true;     ///< target slots as ghost outlines and target links
  int gif_delay_cs = 10;        ///< GIF frame delay in hundredths of a second
  int gif_stride = 1;           ///< draw every k-th frame in a GIF
};

/// Draws one configuration (modules and latches) to a PNG or SVG file, chosen by the
/// file's extension. Throws Error naming the path on failure.
void render_configuration(const Configuration& config, const std::string& path,
                          const RenderOptions& options = {});

/// Draws the given steps of an episode side by side (a film strip) to PNG or SVG, with
/// the step and time under each panel. Modules that caused a conflict at or before a
/// panel's step are ringed in the conflict's colour; target slots are ghost outlines.
/// An empty `steps` draws six evenly spaced steps from the first to the last frame.
void render_film_strip(const EpisodeRecord& episode, std::vector<int> steps,
                       const std::string& path, const RenderOptions& options = {});

/// Writes the whole episode as an animated GIF.
void render_gif(const EpisodeRecord& episode, const std::string& path,
                const RenderOptions& options = {});

/// An 8-bit RGB picture: `height` rows of `width` pixels, 3 bytes each, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

/// Draws the running episode of `env` as one panel of the film strip: modules, latches,
/// target slots, rings on the modules that caused a conflict so far, and the step. The view
/// covers the start, the goals and every module, so the size stays the same while the
/// modules stay within the start's and the target's extent.
RgbImage render_frame(const Env& env, const RenderOptions& options = {});

}  // namespace ffr

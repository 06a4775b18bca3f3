#pragma once
// Animated GIF encoding of cairo frames with giflib.
#include <cairo/cairo.h>
#include <gif_lib.h>

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "render/colours.hpp"

namespace ffr {

/// The fixed 256-colour GIF palette: every colour the renderer draws with, exactly, then a
/// 6x6x6 colour cube and a grey ramp for the anti-aliased edges in between, and last the
/// transparent index that marks pixels a frame leaves as they were.
class GifPalette {
 public:
  static constexpr std::uint8_t kUnchanged = 255;

  GifPalette();
  const std::vector<colours::Rgb>& colours() const { return colours_; }
  /// Index of the nearest palette colour (squared RGB distance), never kUnchanged; exact
  /// for drawn colours.
  std::uint8_t nearest(colours::Rgb colour);

 private:
  std::vector<colours::Rgb> colours_;
  std::unordered_map<std::uint32_t, std::uint8_t> cache_;  // frames repeat few colours
};

/// Writes frames of one size into an in-memory looping GIF; finish() returns the file.
/// Frames after the first store only what changed, which keeps the file small.
class GifWriter {
 public:
  /// `path` is only named in error messages.
  GifWriter(const std::string& path, int width, int height, int delay_cs);
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  /// `frame` is an ARGB32 image surface of the writer's size.
  void add_frame(cairo_surface_t* frame);
  std::string finish();

 private:
  struct GifRelease {
    void operator()(GifFileType* gif) const;
  };

  void check(int gif_status, const char* what) const;
  void quantise(cairo_surface_t* frame, std::vector<GifPixelType>& indices);

  std::string path_;
  int width_;
  int height_;
  int delay_cs_;
  GifPalette palette_;
  std::string bytes_;              // declared before gif_: closing the GIF still writes here
  std::unique_ptr<GifFileType, GifRelease> gif_;
  std::vector<GifPixelType> previous_;
  std::vector<GifPixelType> current_;
};

}  // namespace ffr

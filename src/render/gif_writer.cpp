#include "render/gif_writer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>

#include "render/output.hpp"

namespace ffr {
namespace {

constexpr int kPaletteSize = 256;
constexpr int kCubeLevels = 6;
static_assert(colours::drawn.size() + kCubeLevels * kCubeLevels * kCubeLevels + 1 < kPaletteSize,
              "the drawn colours, the colour cube and the unchanged slot must leave room for a grey ramp");

int append_bytes(GifFileType* gif, const GifByteType* data, int length) {
  static_cast<std::string*>(gif->UserData)->append(reinterpret_cast<const char*>(data), length);
  return length;
}

std::uint8_t channel(int value) { return static_cast<std::uint8_t>(value); }

std::uint32_t colour_key(colours::Rgb c) {
  return std::uint32_t{c.r} << 16 | std::uint32_t{c.g} << 8 | std::uint32_t{c.b};
}

int squared_distance(colours::Rgb a, colours::Rgb b) {
  const int dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
  return dr * dr + dg * dg + db * db;
}

// One pixel of a cairo ARGB32 surface (native-endian, premultiplied alpha), composited over
// white so that transparent parts of a frame come out as the background.
colours::Rgb over_white(std::uint32_t argb) {
  const int uncovered = 255 - static_cast<int>(argb >> 24);
  auto part = [&](int shift) { return channel(static_cast<int>((argb >> shift) & 0xFFU) + uncovered); };
  return {part(16), part(8), part(0)};
}

}  // namespace

GifPalette::GifPalette() {
  colours_.assign(colours::drawn.begin(), colours::drawn.end());
  const int step = 255 / (kCubeLevels - 1);
  for (int r = 0; r < kCubeLevels; ++r) {
    for (int g = 0; g < kCubeLevels; ++g) {
      for (int b = 0; b < kCubeLevels; ++b) colours_.push_back({channel(r * step), channel(g * step), channel(b * step)});
    }
  }
  const int greys = kUnchanged - static_cast<int>(colours_.size());
  for (int k = 1; k <= greys; ++k) {
    const std::uint8_t level = channel(255 * k / (greys + 1));
    colours_.push_back({level, level, level});
  }
  colours_.push_back(colours::background);  // kUnchanged: shows through as transparent
}

std::uint8_t GifPalette::nearest(colours::Rgb colour) {
  const auto [entry, inserted] = cache_.try_emplace(colour_key(colour), 0);
  if (!inserted) return entry->second;
  int best = std::numeric_limits<int>::max();
  for (std::size_t k = 0; k < kUnchanged; ++k) {
    const int distance = squared_distance(colour, colours_[k]);
    if (distance < best) {
      best = distance;
      entry->second = static_cast<std::uint8_t>(k);
    }
  }
  return entry->second;
}

GifWriter::GifWriter(const std::string& path, int width, int height, int delay_cs)
    : path_(path), width_(width), height_(height), delay_cs_(delay_cs) {
  int error = 0;
  gif_.reset(EGifOpen(&bytes_, append_bytes, &error));
  if (!gif_) throw_render_error(path_, std::string("cannot start a GIF: ") + GifErrorString(error));
  // Streaming writes cannot know yet that extensions follow, so ask for GIF89a up front.
  EGifSetGifVersion(gif_.get(), true);

  std::array<GifColorType, kPaletteSize> table{};
  for (std::size_t k = 0; k < table.size(); ++k) {
    const colours::Rgb c = palette_.colours()[k];
    table[k] = {c.r, c.g, c.b};
  }
  ColorMapObject* map = GifMakeMapObject(kPaletteSize, table.data());
  if (map == nullptr) throw_render_error(path_, "cannot allocate the GIF palette");
  const int status = EGifPutScreenDesc(gif_.get(), width_, height_, 8, 0, map);
  GifFreeMapObject(map);  // giflib keeps its own copy
  check(status, "screen descriptor");

  // The NETSCAPE2.0 application extension: sub-block 1 holds the loop count, 0 = forever.
  static constexpr char kApplication[] = "NETSCAPE2.0";
  static constexpr std::array<GifByteType, 3> kLoopForever{1, 0, 0};
  check(EGifPutExtensionLeader(gif_.get(), APPLICATION_EXT_FUNC_CODE), "loop extension");
  check(EGifPutExtensionBlock(gif_.get(), sizeof kApplication - 1, kApplication), "loop extension");
  check(EGifPutExtensionBlock(gif_.get(), kLoopForever.size(), kLoopForever.data()), "loop extension");
  check(EGifPutExtensionTrailer(gif_.get()), "loop extension");
}

void GifWriter::GifRelease::operator()(GifFileType* gif) const {
  int ignored = 0;
  EGifCloseFile(gif, &ignored);
}

void GifWriter::check(int gif_status, const char* what) const {
  if (gif_status == GIF_OK) return;
  throw_render_error(path_, std::string("cannot write the GIF ") + what + ": " + GifErrorString(gif_->Error));
}

void GifWriter::quantise(cairo_surface_t* frame, std::vector<GifPixelType>& indices) {
  cairo_surface_flush(frame);
  const unsigned char* data = cairo_image_surface_get_data(frame);
  const int stride = cairo_image_surface_get_stride(frame);
  indices.resize(static_cast<std::size_t>(width_) * height_);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      std::uint32_t argb = 0;
      std::memcpy(&argb, data + y * stride + 4 * x, sizeof argb);
      indices[y * width_ + x] = palette_.nearest(over_white(argb));
    }
  }
}

void GifWriter::add_frame(cairo_surface_t* frame) {
  if (cairo_image_surface_get_format(frame) != CAIRO_FORMAT_ARGB32 ||
      cairo_image_surface_get_width(frame) != width_ || cairo_image_surface_get_height(frame) != height_) {
    throw_render_error(path_, "GIF frames must all be ARGB32 images of the first frame's size");
  }
  quantise(frame, current_);

  // Only the rectangle that differs from the previous frame is stored (the whole frame at
  // first), and within it the pixels that did not change are transparent: long runs of
  // one index that LZW packs into almost nothing.
  int left = width_, top = height_, right = -1, bottom = -1;
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width_ + x;
      if (!previous_.empty() && previous_[k] == current_[k]) continue;
      left = std::min(left, x);
      right = std::max(right, x);
      top = std::min(top, y);
      bottom = std::max(bottom, y);
    }
  }
  if (right < 0) left = top = right = bottom = 0;  // unchanged: GIF images cannot be empty

  GraphicsControlBlock control{};
  control.DisposalMode = DISPOSE_DO_NOT;  // the next frame paints over this one
  control.UserInputFlag = false;
  control.DelayTime = delay_cs_;
  control.TransparentColor = previous_.empty() ? NO_TRANSPARENT_COLOR : GifPalette::kUnchanged;
  std::array<GifByteType, 4> extension{};
  const auto length = static_cast<int>(EGifGCBToExtension(&control, extension.data()));
  check(EGifPutExtension(gif_.get(), GRAPHICS_EXT_FUNC_CODE, length, extension.data()), "frame delay");

  const int width = right - left + 1;
  check(EGifPutImageDesc(gif_.get(), left, top, width, bottom - top + 1, false, nullptr), "image descriptor");
  std::vector<GifPixelType> line(static_cast<std::size_t>(width));
  for (int y = top; y <= bottom; ++y) {
    for (int x = left; x <= right; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * width_ + x;
      line[x - left] = !previous_.empty() && previous_[k] == current_[k] ? GifPalette::kUnchanged : current_[k];
    }
    check(EGifPutLine(gif_.get(), line.data(), width), "pixels");
  }
  previous_.swap(current_);
}

std::string GifWriter::finish() {
  int error = 0;
  if (EGifCloseFile(gif_.release(), &error) != GIF_OK) {
    throw_render_error(path_, std::string("cannot finish the GIF: ") + GifErrorString(error));
  }
  return std::move(bytes_);
}

}  // namespace ffr

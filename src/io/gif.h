#pragma once
// Animated GIF files written frame by frame (giflib): exact palettes, frame differences, loop
// count and frame delays that keep the average frame rate.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "io/atomic_file.h"
#include "io/image.h"

namespace phasespace::io {

struct GifOptions {
    double fps = 30;  ///< frames per second, > 0
    /// NETSCAPE2.0 loop count: 0 = loop forever, n = play n + 1 times; -1 = no extension
    /// (played once)
    int loop = 0;
};

/// Delay of frame k in 1/100 s at `fps`, the rounding carried so that the first k frames
/// last floor(k * 100 / fps) centiseconds (30 fps: 3, 3, 4, 3, 3, 4, ...).
int gif_delay(std::int64_t k, double fps);

/// The palette of a set of colours (0xRRGGBB): every colour when there are at most
/// `max_colors`, else the `max_colors` most frequent ones exactly (ties by value), the others
/// mapped to the nearest of them. `counts` holds (colour, count) pairs, each colour once.
std::vector<std::uint32_t> gif_palette(std::vector<std::pair<std::uint32_t, std::uint32_t>> counts,
                                       std::size_t max_colors);

/// Writes an animated GIF to `destination` atomically: frames go out as they are added (one
/// previous frame is kept, for the difference), the file appears under its name at finish().
/// Each frame after the first holds only the bounding rectangle of the pixels that changed,
/// with the unchanged ones transparent; its local palette holds the rectangle's colours
/// exactly when there are <= 255 (256 for the first frame). No dithering.
/// Transparency: when the first frame has pixels with alpha < 128 (a transparent theme), those
/// pixels get the GIF's transparent index (in the Graphics Control Extension) in every frame,
/// and each frame, disposed to the transparent background after it is shown, holds the
/// rectangle around its other pixels, which are opaque (GIF has no partial alpha).
class GifWriter {
  public:
    GifWriter(std::filesystem::path destination, int width, int height, GifOptions options = {});
    ~GifWriter();
    GifWriter(const GifWriter&) = delete;
    GifWriter& operator=(const GifWriter&) = delete;

    /// Appends a frame of the writer's size.
    void add_frame(const Image& frame);
    /// Writes the trailer and renames the file into place.
    void finish();

    std::int64_t frames() const { return frames_; }

  private:
    struct Frame;
    struct State;
    std::unique_ptr<State> state_;
    std::int64_t frames_ = 0;
};

}  // namespace phasespace::io

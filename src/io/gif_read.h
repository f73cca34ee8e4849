#pragma once
// Reading animated GIF files (giflib): every frame composited as a browser shows it (frame
// rectangles, transparency, disposal), with its delay.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "io/image.h"

namespace phasespace::io {

/// A decoded animation: frames of the logical screen's size, RGBA8 (pixels no frame has drawn
/// are transparent black), and each frame's delay in 1/100 s.
struct GifAnimation {
    int width = 0, height = 0;
    std::vector<Image> frames;
    std::vector<int> delays;  ///< centiseconds, as stored (0 when a frame has no GCE)
};

/// True when the bytes start with "GIF87a" or "GIF89a".
bool is_gif(std::span<const std::byte> head);

/// Reads and composites every frame of a GIF: each frame's rectangle (clipped to the screen)
/// is drawn over the canvas, its transparent index left out; after it is shown the rectangle
/// is cleared to transparent (disposal 2) or the canvas restored (disposal 3). Throws
/// UnreadableImage (exit 3) naming `path` when it is missing, not a GIF or corrupt, or holds
/// more than 2^28 pixels over all its frames.
GifAnimation read_gif(const std::filesystem::path& path);

/// The bytes of a GIF file (at most 256 MiB); throws UnreadableImage naming `path`.
std::vector<std::byte> read_gif_bytes(const std::filesystem::path& path);

/// The same from the file's bytes; `name` in messages.
GifAnimation decode_gif(std::span<const std::byte> bytes, const std::string& name);

}  // namespace phasespace::io

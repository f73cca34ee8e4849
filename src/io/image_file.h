#pragma once
// Reading screenshots of other tools: PNG, JPEG (libjpeg-turbo's TurboJPEG API) and WebP
// (libwebp), chosen by the file's first bytes, all decoded to RGBA8.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

#include "io/image.h"

namespace phasespace::io {

enum class ImageFormat { png, jpeg, webp, unknown };

/// The format the bytes start with: the PNG signature, JPEG's SOI marker FF D8 FF, or
/// "RIFF" + size + "WEBP".
ImageFormat sniff_image_format(std::span<const std::byte> head);

/// Decodes JPEG bytes (baseline or progressive, grey, YCbCr or CMYK) to opaque RGBA8 with
/// libjpeg-turbo's default (accurate integer) IDCT and fancy upsampling; `name` in messages.
/// Throws UnreadableImage (corrupt) naming it, also for more than 2^28 pixels.
Image decode_jpeg(std::span<const std::byte> bytes, const std::string& name = "<memory>");

/// Decodes WebP bytes (lossy or lossless, with or without alpha; the first frame of an
/// animation is refused) to RGBA8; throws UnreadableImage naming `name`.
Image decode_webp(std::span<const std::byte> bytes, const std::string& name = "<memory>");

/// Reads a PNG, JPEG or WebP file into RGBA8 (PNG through read_png, with its bounded reading;
/// JPEG and WebP files up to 256 MiB). Throws UnreadableImage naming the file: missing, not
/// one of the three formats (the PNG reader's message, then "; nor a JPEG or WebP image"),
/// truncated or corrupt.
Image read_image(const std::filesystem::path& path);

}  // namespace phasespace::io

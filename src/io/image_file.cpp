#include "io/image_file.h"

#include <turbojpeg.h>
#include <webp/decode.h>

#include <cstring>
#include <fstream>
#include <memory>

#include "core/bounded_read.h"
#include "io/png.h"

namespace phasespace::io {
namespace {

constexpr std::size_t kMaxPixels = std::size_t{1} << 28;

[[noreturn]] void corrupt(const std::string& name, const std::string& what) {
    throw UnreadableImage(UnreadableImage::Reason::corrupt, name + ": " + what);
}

}  // namespace

ImageFormat sniff_image_format(std::span<const std::byte> head) {
    const auto at = [&](std::size_t i) { return std::to_integer<unsigned>(head[i]); };
    static constexpr unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (head.size() >= 8 && std::memcmp(head.data(), kPng, 8) == 0) return ImageFormat::png;
    if (head.size() >= 3 && at(0) == 0xff && at(1) == 0xd8 && at(2) == 0xff) {
        return ImageFormat::jpeg;
    }
    if (head.size() >= 12 && std::memcmp(head.data(), "RIFF", 4) == 0 &&
        std::memcmp(head.data() + 8, "WEBP", 4) == 0) {
        return ImageFormat::webp;
    }
    return ImageFormat::unknown;
}

Image decode_jpeg(std::span<const std::byte> bytes, const std::string& name) {
    const std::unique_ptr<void, int (*)(tjhandle)> tj(tjInitDecompress(), tjDestroy);
    if (!tj) corrupt(name, "cannot start the JPEG decoder");
    int width = 0, height = 0, subsampling = 0, colourspace = 0;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    if (tjDecompressHeader3(tj.get(), data, static_cast<unsigned long>(bytes.size()), &width,
                            &height, &subsampling, &colourspace) != 0) {
        corrupt(name, std::string("not a readable JPEG (") + tjGetErrorStr2(tj.get()) + ")");
    }
    if (width <= 0 || height <= 0 || std::size_t(width) * std::size_t(height) > kMaxPixels) {
        corrupt(name, "JPEG of " + std::to_string(width) + "x" + std::to_string(height) +
                          " pixels is too large (at most 2^28)");
    }
    Image image(width, height, uninitialized);
    if (tjDecompress2(tj.get(), data, static_cast<unsigned long>(bytes.size()),
                      image.bytes().data(), width, width * 4, height, TJPF_RGBA,
                      TJFLAG_STOPONWARNING) != 0) {
        corrupt(name, std::string("corrupt JPEG (") + tjGetErrorStr2(tj.get()) + ")");
    }
    return image;
}

Image decode_webp(std::span<const std::byte> bytes, const std::string& name) {
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
    WebPBitstreamFeatures features;
    if (WebPGetFeatures(data, bytes.size(), &features) != VP8_STATUS_OK) {
        corrupt(name, "not a readable WebP image");
    }
    if (features.has_animation) corrupt(name, "an animated WebP is not one image");
    const int width = features.width, height = features.height;
    if (width <= 0 || height <= 0 || std::size_t(width) * std::size_t(height) > kMaxPixels) {
        corrupt(name, "WebP image too large (at most 2^28 pixels)");
    }
    Image image(width, height, uninitialized);
    if (!WebPDecodeRGBAInto(data, bytes.size(), image.bytes().data(), image.bytes().size(),
                            width * 4)) {
        corrupt(name, "corrupt WebP image");
    }
    return image;
}

Image read_image(const std::filesystem::path& path) {
    std::error_code ec;
    // a FIFO or device is read once, as a PNG (read_png's bounded reading)
    if (!std::filesystem::is_regular_file(path, ec)) return read_png(path);
    std::byte head[12] = {};
    std::size_t got = 0;
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            throw UnreadableImage(UnreadableImage::Reason::missing,
                                  path.string() + ": cannot open the image");
        }
        in.read(reinterpret_cast<char*>(head), sizeof head);
        got = static_cast<std::size_t>(in.gcount());
    }
    const ImageFormat format = sniff_image_format(std::span(head, got));
    if (format == ImageFormat::png) return read_png(path);
    if (format == ImageFormat::unknown) {
        // the PNG reader's messages (empty, truncated signature, ...), and the other formats
        try {
            return read_png(path);
        } catch (const UnreadableImage& e) {
            if (e.reason() != UnreadableImage::Reason::not_png) throw;
            throw UnreadableImage(e.reason(), std::string(e.what()) + "; nor a JPEG or WebP image");
        }
    }
    const std::string what = format == ImageFormat::jpeg ? "JPEG" : "WebP";
    const std::string text = read_bounded(path, BoundedRead{what, std::size_t{256} << 20, 0, {}});
    const std::span bytes(reinterpret_cast<const std::byte*>(text.data()), text.size());
    return format == ImageFormat::jpeg ? decode_jpeg(bytes, path.string())
                                       : decode_webp(bytes, path.string());
}

}  // namespace phasespace::io

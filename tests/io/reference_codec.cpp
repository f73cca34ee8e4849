#include "reference_codec.h"

#include <libdeflate.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace {

/// stb_image_write's deflate hook: a zlib stream by libdeflate at level 1, malloc'ed as stb
/// frees it.
unsigned char* libdeflate_zlib(unsigned char* data, int data_len, int* out_len, int /*quality*/) {
    libdeflate_compressor* compressor = libdeflate_alloc_compressor(1);
    if (compressor == nullptr) return nullptr;
    const auto in = static_cast<std::size_t>(data_len);
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor, in);
    auto* out = static_cast<unsigned char*>(std::malloc(bound));
    std::size_t n = 0;
    if (out != nullptr) n = libdeflate_zlib_compress(compressor, data, in, out, bound);
    libdeflate_free_compressor(compressor);
    if (n == 0 || n > static_cast<std::size_t>(INT_MAX)) {
        std::free(out);
        return nullptr;
    }
    *out_len = static_cast<int>(n);
    return out;
}

}  // namespace

#define STBI_ONLY_PNG
#define STBI_NO_STDIO
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

#define STBI_WRITE_NO_STDIO
#define STB_IMAGE_WRITE_STATIC
#define STBIW_ZLIB_COMPRESS libdeflate_zlib
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

namespace phasespace::io::test {

std::vector<std::byte> stb_encode_png(const Image& image, bool rgb) {
    stbi_write_force_png_filter = 0;
    std::vector<std::uint8_t> pixels;
    const int n = rgb ? 3 : 4;
    for (std::size_t i = 0; i < image.bytes().size(); ++i) {
        if (!rgb || i % 4 != 3) pixels.push_back(image.bytes()[i]);
    }
    std::vector<std::byte> out;
    const auto append = [](void* context, void* data, int size) {
        auto* bytes = static_cast<std::vector<std::byte>*>(context);
        bytes->insert(bytes->end(), static_cast<std::byte*>(data),
                      static_cast<std::byte*>(data) + size);
    };
    if (stbi_write_png_to_func(append, &out, image.width(), image.height(), n, pixels.data(),
                               image.width() * n) == 0) {
        out.clear();
    }
    return out;
}

std::optional<Image> stb_decode_png(std::span<const std::byte> png) {
    int width = 0, height = 0, channels = 0;
    const std::unique_ptr<stbi_uc, decltype(&stbi_image_free)> pixels(
        stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(png.data()),
                              static_cast<int>(png.size()), &width, &height, &channels, 4),
        &stbi_image_free);
    if (!pixels) return std::nullopt;
    Image image(width, height);
    std::memcpy(image.bytes().data(), pixels.get(), image.bytes().size());
    return image;
}

}  // namespace phasespace::io::test

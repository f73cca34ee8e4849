#include "io/png.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/atomic_file.h"
#include "io/png_zlib.h"

namespace phasespace::io {
namespace {

// Chosen by a sweep of every filter x level pair over stbi_write_png_to_mem with this deflate
// hook, on the 1024x1024 figure-like image of tests/benchmarks/png_bench.cpp (3-channel input,
// best of 7): no row filter with libdeflate level 1 was both the fastest and the smallest
// (9 ms, 579 kB; Up 13 ms, 681 kB; Paeth 19 ms, 645 kB; stb's per-row adaptive choice 23 ms,
// 630 kB; levels 2-6 cost 20-50% more time for 1-3% fewer bytes). A banded-gradient background
// did not change the ranking. Flat backgrounds deflate best as long unfiltered runs.
constexpr int kDeflateLevel = 1;
constexpr int kRowFilter = 0;  // PNG filter type: 0 none, 1 sub, 2 up, 3 average, 4 paeth

/// The most pixels a PNG may have to be read: 16384 x 16384 (1 GiB as RGBA8), the largest
/// image phasespace renders.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

constexpr unsigned char kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};

/// Sets stb_image_write's process-wide row filter once, before the first encode; nothing else
/// in phasespace writes it, so concurrent encodes only read it.
void configure_stb_once() {
    static const bool configured = [] {
        stbi_write_force_png_filter = kRowFilter;
        return true;
    }();
    (void)configured;
}

std::uint32_t read_be32(const unsigned char* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
}

[[noreturn]] void unreadable(UnreadableImage::Reason reason, const std::string& name,
                             const std::string& why) {
    throw UnreadableImage(reason, "cannot read PNG '" + name + "': " + why);
}

/// `text` for a one-line message: printable ASCII as it is, any other byte as \xNN (chunk types
/// and stb_image's reasons carry the file's bytes).
std::string printable(std::string_view text) {
    std::string out;
    for (const char ch : text) {
        const auto u = static_cast<unsigned char>(ch);
        if (u >= 0x20 && u < 0x7f) {
            out += ch;
        } else {
            const char* hex = "0123456789abcdef";
            out += "\\x", out += hex[u >> 4], out += hex[u & 15];
        }
    }
    return out;
}

/// The IHDR fields that fix the size of the image data.
struct Header {
    std::uint32_t width = 0, height = 0;
    unsigned depth = 0, colour_type = 0;
};

/// zlib's maximum compression factor: no deflate stream inflates to more than 1032 times its
/// size (a 258-byte match per 2 bits).
constexpr std::uint64_t kMaxInflateRatio = 1032;

/// Refuses a header whose pixels cannot come from `image_data` bytes of deflate stream, before
/// stb_image allocates the whole image for them (a 100-byte file that says 16384 x 16384 would
/// cost a 1 GB allocation). Headers stb_image refuses anyway are left to it.
void check_image_data_size(const Header& h, std::uint64_t image_data, const std::string& name) {
    unsigned channels = 0;
    switch (h.colour_type) {
        case 0:
        case 3:
            channels = 1;
            break;
        case 2:
            channels = 3;
            break;
        case 4:
            channels = 2;
            break;
        case 6:
            channels = 4;
            break;
        default:
            return;
    }
    constexpr std::uint32_t kMaxSide = 1u << 24;  // stb_image's STBI_MAX_DIMENSIONS
    if (h.width == 0 || h.height == 0 || h.width > kMaxSide || h.height > kMaxSide ||
        h.depth == 0 || h.depth > 16) {
        return;
    }
    // every pass and row layout holds at least this many bytes of samples
    const std::uint64_t bits = std::uint64_t{h.width} * h.height * channels * h.depth;
    if (bits / 8 > image_data * kMaxInflateRatio + 1024) {
        unreadable(UnreadableImage::Reason::corrupt, name,
                   "corrupt (IHDR says " + std::to_string(h.width) + " x " +
                       std::to_string(h.height) + " pixels, more than its " +
                       std::to_string(image_data) + " bytes of image data can hold)");
    }
}

/// Walks the chunk structure: throws not_png, truncated or corrupt (bad CRC, IHDR not first,
/// more pixels than the image data can hold).
void check_structure(std::span<const unsigned char> png, const std::string& name) {
    using Reason = UnreadableImage::Reason;
    if (png.size() < sizeof kSignature || std::memcmp(png.data(), kSignature, 8) != 0) {
        unreadable(Reason::not_png, name, "not a PNG file (no PNG signature)");
    }
    std::size_t at = 8;
    bool first = true;
    Header header;
    std::uint64_t image_data = 0;  // bytes of all IDAT chunks
    while (true) {
        if (png.size() - at < 12) unreadable(Reason::truncated, name, "truncated (no IEND chunk)");
        const std::uint32_t length = read_be32(&png[at]);
        if (length > png.size() - at - 12) {
            unreadable(Reason::truncated, name, "truncated inside a chunk");
        }
        const unsigned char* type = &png[at + 4];
        if (first && std::memcmp(type, "IHDR", 4) != 0) {
            unreadable(Reason::corrupt, name, "corrupt (first chunk is not IHDR)");
        }
        const std::uint32_t crc = read_be32(&png[at + 8 + length]);
        if (libdeflate_crc32(0, type, length + 4) != crc) {
            unreadable(Reason::corrupt, name,
                       "corrupt (CRC mismatch in chunk '" +
                           printable(std::string_view(reinterpret_cast<const char*>(type), 4)) +
                           "')");
        }
        if (first && length >= 8) {
            // checked before decoding, so that a forged header cannot make us allocate it
            const std::uint32_t width = read_be32(&png[at + 8]), height = read_be32(&png[at + 12]);
            if (static_cast<double>(width) * height > static_cast<double>(kMaxPixels)) {
                unreadable(Reason::corrupt, name,
                           "too large (" + std::to_string(width) + " x " + std::to_string(height) +
                               " pixels; at most " + std::to_string(kMaxPixels) +
                               " pixels, 16384 x 16384, are read)");
            }
        }
        if (first && length >= 10) {
            header = {read_be32(&png[at + 8]), read_be32(&png[at + 12]), png[at + 16],
                      png[at + 17]};
        }
        if (std::memcmp(type, "IDAT", 4) == 0) image_data += length;
        if (std::memcmp(type, "IEND", 4) == 0) break;
        at += 12 + length;
        first = false;
    }
    check_image_data_size(header, image_data, name);
}

/// `png` without its zero-length IDAT chunks, or nullopt when it has none. stb_image appends
/// each IDAT chunk to its buffer with memcpy, a zero-length one before any data from a null
/// pointer (undefined behaviour, found by the PNG fuzzer); such chunks carry nothing. The
/// structure was checked by check_structure.
std::optional<std::vector<unsigned char>> without_empty_idat(std::span<const unsigned char> png) {
    std::optional<std::vector<unsigned char>> out;
    std::size_t at = 8, copied = 0;
    while (png.size() - at >= 12) {
        const std::uint32_t length = read_be32(&png[at]);
        const unsigned char* type = &png[at + 4];
        if (length == 0 && std::memcmp(type, "IDAT", 4) == 0) {
            if (!out) out.emplace();
            out->insert(out->end(), png.begin() + static_cast<std::ptrdiff_t>(copied),
                        png.begin() + static_cast<std::ptrdiff_t>(at));
            copied = at + 12;
        }
        if (std::memcmp(type, "IEND", 4) == 0) break;
        at += 12 + length;
    }
    if (out) out->insert(out->end(), png.begin() + static_cast<std::ptrdiff_t>(copied), png.end());
    return out;
}

}  // namespace

namespace detail {

unsigned char* zlib_compress(unsigned char* data, int data_len, int* out_len, int /*quality*/) {
    libdeflate_compressor* compressor = libdeflate_alloc_compressor(kDeflateLevel);
    if (compressor == nullptr) return nullptr;
    const std::size_t in = static_cast<std::size_t>(data_len);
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

unsigned int crc32(unsigned char* buffer, int len) {
    return libdeflate_crc32(0, buffer, static_cast<std::size_t>(len));
}

}  // namespace detail

std::vector<std::byte> encode_png(const Image& image, const PngOptions& options) {
    if (image.empty()) throw InvalidInput("cannot encode an empty image as PNG");
    if (static_cast<long long>(image.width()) * image.height() * 4 + image.height() >
        std::numeric_limits<int>::max() / 2) {
        throw InvalidInput("image " + std::to_string(image.width()) + " x " +
                           std::to_string(image.height()) + " is too large for PNG encoding");
    }
    configure_stb_once();
    const std::span<const std::uint8_t> rgba = image.bytes();
    int channels = 4;
    std::unique_ptr<std::uint8_t[]> rgb;  // not zero-filled: every byte is written below
    const std::uint8_t* pixels = rgba.data();
    if (options.rgb_when_opaque) {
        bool all_opaque = true;
        for (std::size_t i = 3; i < rgba.size(); i += 4) {
            if (rgba[i] != 255) {
                all_opaque = false;
                break;
            }
        }
        if (all_opaque) {
            rgb = std::make_unique_for_overwrite<std::uint8_t[]>(rgba.size() / 4 * 3);
            for (std::size_t i = 0, j = 0; i < rgba.size(); i += 4, j += 3) {
                rgb[j] = rgba[i], rgb[j + 1] = rgba[i + 1], rgb[j + 2] = rgba[i + 2];
            }
            channels = 3;
            pixels = rgb.get();
        }
    }
    std::vector<std::byte> png;
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<std::byte>*>(context);
        const auto* first = static_cast<const std::byte*>(data);
        out->insert(out->end(), first, first + size);
    };
    if (stbi_write_png_to_func(append, &png, image.width(), image.height(), channels, pixels,
                               image.width() * channels) == 0) {
        throw Error("PNG encoding failed (out of memory)");
    }
    return png;
}

void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options) {
    const std::vector<std::byte> bytes = encode_png(image, options);
    write_file_atomic(path, bytes);
}

Image decode_png(std::span<const std::byte> bytes, const std::string& name) {
    std::span<const unsigned char> png(reinterpret_cast<const unsigned char*>(bytes.data()),
                                       bytes.size());
    check_structure(png, name);
    const std::optional<std::vector<unsigned char>> cleaned = without_empty_idat(png);
    if (cleaned) png = *cleaned;
    if (png.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        unreadable(UnreadableImage::Reason::corrupt, name, "file too large");
    }
    int width = 0, height = 0, channels_in_file = 0;
    std::unique_ptr<stbi_uc, decltype(&stbi_image_free)> pixels(
        stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &width, &height,
                              &channels_in_file, 4),
        &stbi_image_free);
    if (!pixels) {
        // stb_image leaves the reason unset (null) on some failures inside the zlib stream
        const char* why = stbi_failure_reason();
        unreadable(UnreadableImage::Reason::corrupt, name,
                   "corrupt (" + printable(why ? why : "undecodable image data") + ")");
    }
    Image image(width, height);
    std::memcpy(image.bytes().data(), pixels.get(), image.bytes().size());
    return image;
}

Image read_png(const std::filesystem::path& path) {
    const auto fail = [&](const std::string& why) -> void {
        throw UnreadableImage(UnreadableImage::Reason::missing,
                              "cannot read PNG '" + path.string() + "': " + why);
    };
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(std::strerror(errno));
    if (!S_ISREG(st.st_mode)) fail("not a regular file");
    std::vector<std::byte> bytes(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail(std::strerror(errno));
        if (n == 0) break;
        done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
    return decode_png(bytes, path.string());
}

}  // namespace phasespace::io

#include "io/png.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <stb_image.h>
#include <sys/stat.h>
#include <unistd.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <array>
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
// hook (encode_into writes the same bytes without stb), on the 1024x1024 figure-like image of
// tests/benchmarks/png_bench.cpp (3-channel input, best of 7): no row filter with libdeflate level
// 1 was both the fastest and the smallest (9 ms, 579 kB; Up 13 ms, 681 kB; Paeth 19 ms, 645 kB;
// stb's per-row adaptive choice 23 ms, 630 kB; levels 2-6 cost 20-50% more time for 1-3% fewer
// bytes). A banded-gradient background did not change the ranking. Flat backgrounds deflate best as
// long unfiltered runs.
constexpr int kDeflateLevel = 1;
constexpr int kRowFilter = 0;  // PNG filter type: 0 none, 1 sub, 2 up, 3 average, 4 paeth

/// The most pixels a PNG may have to be read: 16384 x 16384 (1 GiB as RGBA8), the largest
/// image phasespace renders.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;

constexpr unsigned char kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};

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

// ---------------------------------------------------------------------------------------------
// The fast decoder: 8-bit, non-interlaced grey, grey+alpha, RGB, RGBA and palette images, the
// PNGs that renderers and screenshot tools write. It gathers the IDAT chunks, inflates them with
// libdeflate into a buffer of exactly the size the header implies, unfilters the rows and
// expands them to RGBA8 straight into an uninitialised Image. It declines (nullopt) anything
// else and any stream that does not inflate cleanly to exactly that size, and stb_image then
// decides with its own messages. It decodes to the same pixels as stb_image (tests/io and the
// PNG fuzzer check this), except that it refuses a palette index beyond the PLTE, where
// stb_image reads an uninitialised palette entry.

/// The chunks the fast decoder needs, or nullopt where it declines.
struct FastLayout {
    std::uint32_t width = 0, height = 0;
    unsigned colour_type = 0;
    unsigned bytes_per_pixel = 0;
    unsigned palette_entries = 0;
    std::array<std::uint8_t, 256 * 4> palette{};       // RGBA; entries past the PLTE stay zero
    std::vector<std::span<const unsigned char>> idat;  // non-empty IDAT chunk data, in order
};

/// Walks the chunks (check_structure passed) for the layouts the fast decoder takes; nullopt
/// for everything stb_image should decide: other depths, interlacing, unknown critical chunks,
/// repeated or misplaced IHDR, PLTE and tRNS, tRNS outside palette images, no image data.
std::optional<FastLayout> fast_layout(std::span<const unsigned char> png) {
    FastLayout layout;
    bool have_header = false, have_palette = false, have_transparency = false;
    std::size_t at = 8;
    while (png.size() - at >= 12) {
        const std::uint32_t length = read_be32(&png[at]);
        const unsigned char* type = &png[at + 4];
        const unsigned char* data = &png[at + 8];
        const auto is = [type](const char* name) { return std::memcmp(type, name, 4) == 0; };
        if (is("IEND")) break;
        if (is("IHDR")) {
            if (have_header || length != 13) return std::nullopt;
            have_header = true;
            layout.width = read_be32(data), layout.height = read_be32(data + 4);
            const unsigned depth = data[8], colour = data[9];
            if (depth != 8 || data[10] != 0 || data[11] != 0 || data[12] != 0) return std::nullopt;
            constexpr std::uint32_t kMaxSide = 1u << 24;  // stb_image's STBI_MAX_DIMENSIONS
            if (layout.width == 0 || layout.height == 0 || layout.width > kMaxSide ||
                layout.height > kMaxSide) {
                return std::nullopt;
            }
            switch (colour) {
                case 0:
                case 3:
                    layout.bytes_per_pixel = 1;
                    break;
                case 2:
                    layout.bytes_per_pixel = 3;
                    break;
                case 4:
                    layout.bytes_per_pixel = 2;
                    break;
                case 6:
                    layout.bytes_per_pixel = 4;
                    break;
                default:
                    return std::nullopt;
            }
            layout.colour_type = colour;
        } else if (!have_header) {
            return std::nullopt;
        } else if (is("PLTE")) {
            if (have_palette || !layout.idat.empty() || length % 3 != 0 || length > 256 * 3) {
                return std::nullopt;
            }
            have_palette = true;
            layout.palette_entries = length / 3;
            for (unsigned i = 0; i < layout.palette_entries; ++i) {
                std::memcpy(&layout.palette[4 * i], data + 3 * i, 3);
                layout.palette[4 * i + 3] = 255;
            }
        } else if (is("tRNS")) {
            if (layout.colour_type != 3 || !have_palette || have_transparency ||
                !layout.idat.empty() || length > layout.palette_entries) {
                return std::nullopt;
            }
            have_transparency = true;
            for (std::uint32_t i = 0; i < length; ++i) layout.palette[4 * i + 3] = data[i];
        } else if (is("IDAT")) {
            if (layout.colour_type == 3 && layout.palette_entries == 0) return std::nullopt;
            if (length > 0) layout.idat.emplace_back(data, length);
        } else if ((type[0] & 0x20) == 0) {
            return std::nullopt;  // a critical chunk it does not know (CgBI, ...)
        }
        at += 12 + length;
    }
    if (!have_header || layout.idat.empty()) return std::nullopt;
    return layout;
}

/// PNG's Paeth predictor, in the form of the specification (and of stb_image).
inline std::uint8_t paeth(int a, int b, int c) {
    const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
    if (pa <= pb && pa <= pc) return static_cast<std::uint8_t>(a);
    return static_cast<std::uint8_t>(pb <= pc ? b : c);
}

/// Unfilters one row of `n` bytes of `N`-byte pixels from `in` into `out`, which may be `in` or
/// overlap it from below (out <= in: each byte is read before anything is written over it),
/// given the unfiltered row above (`prior`, zeros for the first row, not overlapping `out`).
/// false for a filter type above 4.
template <unsigned N>
bool unfilter_row(unsigned filter, const std::uint8_t* in, std::uint8_t* out,
                  const std::uint8_t* prior, std::size_t n) {
    switch (filter) {
        case 0:
            if (in != out) std::memmove(out, in, n);  // in and out may overlap
            return true;
        case 1:
            for (std::size_t i = 0; i < N; ++i) out[i] = in[i];
            for (std::size_t i = N; i < n; ++i)
                out[i] = static_cast<std::uint8_t>(in[i] + out[i - N]);
            return true;
        case 2:
            for (std::size_t i = 0; i < n; ++i)
                out[i] = static_cast<std::uint8_t>(in[i] + prior[i]);
            return true;
        case 3:
            for (std::size_t i = 0; i < N; ++i) {
                out[i] = static_cast<std::uint8_t>(in[i] + (prior[i] >> 1));
            }
            for (std::size_t i = N; i < n; ++i) {
                out[i] = static_cast<std::uint8_t>(in[i] + ((out[i - N] + prior[i]) >> 1));
            }
            return true;
        case 4:
            for (std::size_t i = 0; i < N; ++i)
                out[i] = static_cast<std::uint8_t>(in[i] + prior[i]);
            for (std::size_t i = N; i < n; ++i) {
                out[i] =
                    static_cast<std::uint8_t>(in[i] + paeth(out[i - N], prior[i], prior[i - N]));
            }
            return true;
        default:
            return false;
    }
}

#if defined(__SSE2__)
/// Sub, Average and Paeth of 3- and 4-byte pixels with SSE2, one pixel's channels at once in
/// 16-bit lanes (each pixel depends on the one to its left, so pixels stay in sequence; the
/// scalar loops go channel by channel). Same results as unfilter_row; loads and stores exactly
/// N bytes per pixel.
template <unsigned N>
bool unfilter_row_sse2(unsigned filter, const std::uint8_t* in, std::uint8_t* out,
                       const std::uint8_t* prior, std::size_t n) {
    const __m128i zero = _mm_setzero_si128(), low = _mm_set1_epi16(0xff);
    const auto load = [zero](const std::uint8_t* p) {
        std::uint32_t v = 0;
        std::memcpy(&v, p, N);
        return _mm_unpacklo_epi8(_mm_cvtsi32_si128(static_cast<int>(v)), zero);
    };
    const auto store = [](std::uint8_t* p, __m128i v) {
        const auto w = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(v, v)));
        std::memcpy(p, &w, N);
    };
    const auto abs16 = [zero](__m128i x) { return _mm_max_epi16(x, _mm_sub_epi16(zero, x)); };
    const auto select = [](__m128i mask, __m128i yes, __m128i no) {
        return _mm_or_si128(_mm_and_si128(mask, yes), _mm_andnot_si128(mask, no));
    };
    __m128i a = zero, c = zero;  // the unfiltered pixel to the left, and above it
    switch (filter) {
        case 1:
            for (std::size_t i = 0; i < n; i += N) {
                a = _mm_and_si128(_mm_add_epi16(load(in + i), a), low);
                store(out + i, a);
            }
            return true;
        case 3:
            for (std::size_t i = 0; i < n; i += N) {
                const __m128i b = load(prior + i);
                const __m128i average = _mm_srli_epi16(_mm_add_epi16(a, b), 1);
                a = _mm_and_si128(_mm_add_epi16(load(in + i), average), low);
                store(out + i, a);
            }
            return true;
        case 4:
            for (std::size_t i = 0; i < n; i += N) {
                const __m128i b = load(prior + i);
                // p - a = b - c, p - b = a - c, p - c = (b - c) + (a - c)
                const __m128i pa_signed = _mm_sub_epi16(b, c), pb_signed = _mm_sub_epi16(a, c);
                const __m128i pa = abs16(pa_signed), pb = abs16(pb_signed);
                const __m128i pc = abs16(_mm_add_epi16(pa_signed, pb_signed));
                const __m128i smallest = _mm_min_epi16(pc, _mm_min_epi16(pa, pb));
                const __m128i predictor = select(_mm_cmpeq_epi16(smallest, pa), a,
                                                 select(_mm_cmpeq_epi16(smallest, pb), b, c));
                a = _mm_and_si128(_mm_add_epi16(load(in + i), predictor), low);
                store(out + i, a);
                c = b;
            }
            return true;
        default:
            return unfilter_row<N>(filter, in, out, prior, n);
    }
}
#endif

bool unfilter(unsigned bytes_per_pixel, unsigned filter, const std::uint8_t* in, std::uint8_t* out,
              const std::uint8_t* prior, std::size_t n) {
#if defined(__SSE2__)
    if (bytes_per_pixel == 4) return unfilter_row_sse2<4>(filter, in, out, prior, n);
    if (bytes_per_pixel == 3) return unfilter_row_sse2<3>(filter, in, out, prior, n);
#endif
    switch (bytes_per_pixel) {
        case 1:
            return unfilter_row<1>(filter, in, out, prior, n);
        case 2:
            return unfilter_row<2>(filter, in, out, prior, n);
        case 3:
            return unfilter_row<3>(filter, in, out, prior, n);
        default:
            return unfilter_row<4>(filter, in, out, prior, n);
    }
}

/// One unfiltered row of `width` pixels of `layout`'s colour type as RGBA8; returns the largest
/// palette index seen (0 for other colour types).
unsigned expand_row(const FastLayout& layout, const std::uint8_t* in, std::uint8_t* out,
                    std::size_t width) {
    switch (layout.colour_type) {
        case 0:
            for (std::size_t x = 0; x < width; ++x, out += 4) {
                out[0] = out[1] = out[2] = in[x], out[3] = 255;
            }
            return 0;
        case 4:
            for (std::size_t x = 0; x < width; ++x, out += 4, in += 2) {
                out[0] = out[1] = out[2] = in[0], out[3] = in[1];
            }
            return 0;
        case 2:
            for (std::size_t x = 0; x < width; ++x, out += 4, in += 3) {
                out[0] = in[0], out[1] = in[1], out[2] = in[2], out[3] = 255;
            }
            return 0;
        case 3: {
            unsigned largest = 0;
            for (std::size_t x = 0; x < width; ++x, out += 4) {
                largest = std::max<unsigned>(largest, in[x]);
                std::memcpy(out, &layout.palette[4 * std::size_t{in[x]}], 4);
            }
            return largest;
        }
        default:
            std::memcpy(out, in, width * 4);
            return 0;
    }
}

/// The fast decoder on a PNG whose structure check_structure passed.
std::optional<Image> decode_fast(std::span<const unsigned char> png, const std::string& name) {
    std::optional<FastLayout> layout = fast_layout(png);
    if (!layout) return std::nullopt;
    const std::size_t width = layout->width, height = layout->height;
    const std::size_t row_bytes = width * layout->bytes_per_pixel;
    const std::size_t raw_size = height * (row_bytes + 1);

    std::vector<unsigned char> joined;
    std::span<const unsigned char> stream = layout->idat.front();
    if (layout->idat.size() > 1) {
        std::size_t total = 0;
        for (const auto& chunk : layout->idat) total += chunk.size();
        joined.reserve(total);
        for (const auto& chunk : layout->idat)
            joined.insert(joined.end(), chunk.begin(), chunk.end());
        stream = joined;
    }
    const std::unique_ptr<libdeflate_decompressor, decltype(&libdeflate_free_decompressor)>
        inflater(libdeflate_alloc_decompressor(), &libdeflate_free_decompressor);
    if (!inflater) return std::nullopt;
    // The inflated rows (a filter byte, then the filtered bytes). An RGBA image is unfiltered in
    // place into the same buffer, each row moved down by the filter bytes before it (writes
    // stay behind the reads), and the buffer becomes the Image's: no second 16 MiB for a
    // 2048x2048 image, fresh pages being the dearest part of decoding.
    PixelBuffer raw;
    raw.resize(raw_size);
    // Exactly raw_size bytes or nothing: a short, long or bad stream is left to stb_image.
    if (libdeflate_zlib_decompress(inflater.get(), stream.data(), stream.size(), raw.data(),
                                   raw_size, nullptr) != LIBDEFLATE_SUCCESS) {
        return std::nullopt;
    }
    joined = {};
    const std::vector<std::uint8_t> zeros(row_bytes, 0);
    const std::uint8_t* prior = zeros.data();
    if (layout->colour_type == 6) {
        for (std::size_t y = 0; y < height; ++y) {
            const std::uint8_t* row = &raw[y * (row_bytes + 1)];
            std::uint8_t* out = &raw[y * row_bytes];
            if (!unfilter(4, row[0], row + 1, out, prior, row_bytes)) return std::nullopt;
            prior = out;
        }
        raw.resize(height * row_bytes);
        return Image::from_pixels(static_cast<int>(width), static_cast<int>(height),
                                  std::move(raw));
    }
    Image image(static_cast<int>(width), static_cast<int>(height), uninitialized);
    std::uint8_t* pixels = image.bytes().data();
    unsigned largest_index = 0;
    for (std::size_t y = 0; y < height; ++y) {
        std::uint8_t* row = &raw[y * (row_bytes + 1)];
        if (!unfilter(layout->bytes_per_pixel, row[0], row + 1, row + 1, prior, row_bytes)) {
            return std::nullopt;
        }
        prior = row + 1;
        largest_index =
            std::max(largest_index, expand_row(*layout, row + 1, pixels + y * width * 4, width));
    }
    if (layout->colour_type == 3 && largest_index >= layout->palette_entries) {
        unreadable(UnreadableImage::Reason::corrupt, name,
                   "corrupt (palette index " + std::to_string(largest_index) +
                       " but the PLTE has " + std::to_string(layout->palette_entries) +
                       " entries)");
    }
    return image;
}

/// stb_image on a PNG whose structure check_structure passed.
Image decode_stb(std::span<const unsigned char> png, const std::string& name) {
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
    Image image(width, height, uninitialized);
    std::memcpy(image.bytes().data(), pixels.get(), image.bytes().size());
    return image;
}

std::span<const unsigned char> as_bytes(std::span<const std::byte> bytes) {
    return {reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()};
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

namespace {

/// What encoding needs besides the image, kept per thread and reused from one encode to the
/// next (a stream of animation frames allocates and page-faults nothing after its first frame):
/// the deflate compressor, the filtered rows (the zlib stream's input) and the file bytes.
/// Buffers larger than kKeepBytes are released after their encode.
struct EncodeBuffers {
    struct FreeCompressor {
        void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
    };
    std::unique_ptr<libdeflate_compressor, FreeCompressor> compressor;
    std::unique_ptr<std::uint8_t[]> rows, png;
    std::size_t rows_capacity = 0, png_capacity = 0;

    static constexpr std::size_t kKeepBytes = std::size_t{64} << 20;

    static std::uint8_t* reserve(std::unique_ptr<std::uint8_t[]>& buffer, std::size_t& capacity,
                                 std::size_t bytes) {
        if (bytes > capacity) {
            buffer.reset();
            buffer = std::make_unique_for_overwrite<std::uint8_t[]>(bytes);
            capacity = bytes;
        }
        return buffer.get();
    }
    void trim() {
        if (rows_capacity > kKeepBytes) rows.reset(), rows_capacity = 0;
        if (png_capacity > kKeepBytes) png.reset(), png_capacity = 0;
    }
};

EncodeBuffers& encode_buffers() {
    thread_local EncodeBuffers buffers;
    return buffers;
}

void put_be32(std::uint8_t* p, std::uint32_t v) {
    p[0] = static_cast<std::uint8_t>(v >> 24), p[1] = static_cast<std::uint8_t>(v >> 16);
    p[2] = static_cast<std::uint8_t>(v >> 8), p[3] = static_cast<std::uint8_t>(v);
}

/// Whether every pixel's alpha is 255.
bool opaque(std::span<const std::uint8_t> rgba) {
    std::uint8_t all = 255;
    const std::size_t n = rgba.size();
    std::size_t i = 3;
    for (; i + 4 * 63 < n; i += 4 * 64) {  // blocks of 64 pixels, then an early exit
        for (std::size_t k = 0; k < 64; ++k) all &= rgba[i + 4 * k];
        if (all != 255) return false;
    }
    for (; i < n; i += 4) all &= rgba[i];
    return all == 255;
}

/// The PNG of `image` in `b`'s buffers (valid until the thread's next encode): signature, IHDR,
/// one IDAT holding the zlib stream of the rows (filter type 0, libdeflate at kDeflateLevel),
/// IEND; the bytes stb_image_write's PNG writer gives with that deflate (png_tests checks).
std::span<const std::byte> encode_into(const Image& image, const PngOptions& options,
                                       EncodeBuffers& b) {
    if (image.empty()) throw InvalidInput("cannot encode an empty image as PNG");
    if (static_cast<long long>(image.width()) * image.height() * 4 + image.height() >
        std::numeric_limits<int>::max() / 2) {
        throw InvalidInput("image " + std::to_string(image.width()) + " x " +
                           std::to_string(image.height()) + " is too large for PNG encoding");
    }
    const std::span<const std::uint8_t> rgba = image.bytes();
    const auto w = static_cast<std::size_t>(image.width());
    const auto h = static_cast<std::size_t>(image.height());
    const bool rgb = options.rgb_when_opaque && opaque(rgba);
    const std::size_t channels = rgb ? 3 : 4;
    const std::size_t row_bytes = 1 + w * channels;
    const std::size_t raw = row_bytes * h;
    std::uint8_t* rows = EncodeBuffers::reserve(b.rows, b.rows_capacity, raw);
    for (std::size_t y = 0; y < h; ++y) {
        std::uint8_t* out = rows + y * row_bytes;
        const std::uint8_t* in = rgba.data() + y * w * 4;
        *out++ = static_cast<std::uint8_t>(kRowFilter);
        if (!rgb) {
            std::memcpy(out, in, w * 4);
            continue;
        }
        for (std::size_t x = 0; x < w; ++x) {
            out[3 * x] = in[4 * x], out[3 * x + 1] = in[4 * x + 1], out[3 * x + 2] = in[4 * x + 2];
        }
    }
    if (!b.compressor) {
        b.compressor.reset(libdeflate_alloc_compressor(kDeflateLevel));
        if (!b.compressor) throw Error("PNG encoding failed (out of memory)");
    }
    const std::size_t bound = libdeflate_zlib_compress_bound(b.compressor.get(), raw);
    constexpr std::size_t kIdatData = 8 + 25 + 8;  // signature, IHDR chunk, IDAT length and type
    std::uint8_t* png = EncodeBuffers::reserve(b.png, b.png_capacity, kIdatData + bound + 4 + 12);
    std::memcpy(png, kSignature, 8);
    put_be32(png + 8, 13);
    std::memcpy(png + 12, "IHDR", 4);
    put_be32(png + 16, static_cast<std::uint32_t>(w));
    put_be32(png + 20, static_cast<std::uint32_t>(h));
    png[24] = 8;                      // bit depth
    png[25] = rgb ? 2 : 6;            // colour type: RGB or RGBA
    png[26] = png[27] = png[28] = 0;  // deflate, adaptive filtering, not interlaced
    put_be32(png + 29, libdeflate_crc32(0, png + 12, 17));
    const std::size_t n =
        libdeflate_zlib_compress(b.compressor.get(), rows, raw, png + kIdatData, bound);
    if (n == 0 || n > std::numeric_limits<std::uint32_t>::max() / 2) {
        throw Error("PNG encoding failed (deflate)");
    }
    put_be32(png + 33, static_cast<std::uint32_t>(n));
    std::memcpy(png + 37, "IDAT", 4);
    std::uint8_t* end = png + kIdatData + n;
    put_be32(end, libdeflate_crc32(0, png + 37, 4 + n));
    end += 4;
    put_be32(end, 0);
    std::memcpy(end + 4, "IEND", 4);
    put_be32(end + 8, libdeflate_crc32(0, end + 4, 4));
    end += 12;
    return std::as_bytes(std::span<const std::uint8_t>(png, end));
}

}  // namespace

std::vector<std::byte> encode_png(const Image& image, const PngOptions& options) {
    EncodeBuffers& b = encode_buffers();
    const std::span<const std::byte> png = encode_into(image, options, b);
    std::vector<std::byte> out(png.begin(), png.end());
    b.trim();
    return out;
}

void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options) {
    EncodeBuffers& b = encode_buffers();
    struct Trim {
        EncodeBuffers& b;
        ~Trim() { b.trim(); }
    } trim{b};
    write_file_atomic(path, encode_into(image, options, b));
}

Image decode_png(std::span<const std::byte> bytes, const std::string& name) {
    const std::span<const unsigned char> png = as_bytes(bytes);
    check_structure(png, name);
    if (std::optional<Image> image = decode_fast(png, name)) return std::move(*image);
    return decode_stb(png, name);
}

namespace detail {

std::optional<Image> decode_png_fast(std::span<const std::byte> bytes, const std::string& name) {
    const std::span<const unsigned char> png = as_bytes(bytes);
    check_structure(png, name);
    return decode_fast(png, name);
}

Image decode_png_stb(std::span<const std::byte> bytes, const std::string& name) {
    const std::span<const unsigned char> png = as_bytes(bytes);
    check_structure(png, name);
    return decode_stb(png, name);
}

}  // namespace detail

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

#include "io/png.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <spng.h>
#include <sys/stat.h>
#include <unistd.h>
#if defined(__SSSE3__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/bounded_read.h"
#include "core/check.h"
#include "core/limits.h"
#include "io/atomic_file.h"
#include "io/run_deflate.h"

namespace phasespace::io {
namespace {

// No row filter and libdeflate level 1: on figure-like images (flat backgrounds, thin lines;
// tests/benchmarks/png_bench.cpp) both the fastest and the smallest of the filter x level
// choices, flat areas deflating best as long unfiltered runs.
constexpr int kDeflateLevel = 1;
constexpr int kRowFilter = 0;  // PNG filter type: 0 none, 1 sub, 2 up, 3 average, 4 paeth

/// The most pixels a PNG may have to be read: 16384 x 16384 (1 GiB as RGBA8), the largest
/// image phasespace renders.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 28;
/// The widest and tallest PNG read (with at most kMaxPixels in all).
constexpr std::uint32_t kMaxSide = 1u << 24;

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
/// carry the file's bytes).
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
/// the whole image is allocated for them (a 100-byte file that says 16384 x 16384 would cost a
/// 1 GB allocation). Headers the decoder refuses anyway are left to it.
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

// ---------------------------------------------------------------------------------------------
// Decoding: check_structure gives the messages of a broken chunk structure, then libspng (fuzzed
// upstream, meant for untrusted files) decodes the pixels. The CRCs are checked already, so
// libspng is told not to check them again; SPNG_CRC_USE also skips the zlib stream's Adler-32,
// which decoders in the wild (stb_image, browsers) do not insist on either.

/// libspng's limits on what ancillary chunks may hold (text, ICC profiles): the pixels need
/// none of them, and a forged chunk must not make libspng inflate or cache gigabytes.
constexpr std::size_t kMaxChunkBytes = std::size_t{16} << 20;
constexpr std::size_t kMaxChunkCacheBytes = std::size_t{64} << 20;

struct FreeSpng {
    void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using Spng = std::unique_ptr<spng_ctx, FreeSpng>;

/// The first two bytes of the image data (the zlib header), or fewer if there are not two.
std::vector<unsigned char> zlib_header(std::span<const unsigned char> png) {
    std::vector<unsigned char> head;
    for (std::size_t at = 8; png.size() - at >= 12 && head.size() < 2;) {
        const std::uint32_t length = read_be32(&png[at]);
        if (std::memcmp(&png[at + 4], "IEND", 4) == 0) break;
        if (std::memcmp(&png[at + 4], "IDAT", 4) == 0) {
            for (std::uint32_t i = 0; i < length && head.size() < 2; ++i) {
                head.push_back(png[at + 8 + i]);
            }
        }
        at += 12 + std::size_t{length};
    }
    return head;
}

/// The type of the first critical chunk that PNG does not define, printable, or "".
std::string unknown_critical_chunk(std::span<const unsigned char> png) {
    for (std::size_t at = 8; png.size() - at >= 12;) {
        const std::string_view type(reinterpret_cast<const char*>(&png[at + 4]), 4);
        if (type == "IEND") break;
        if ((type[0] & 0x20) == 0 && type != "IHDR" && type != "PLTE" && type != "IDAT") {
            return printable(type);
        }
        at += 12 + std::size_t{read_be32(&png[at])};
    }
    return "";
}

/// The reason in "corrupt (...)" for libspng's error `err` on `png`: the short phrases the
/// documentation and tests name for the common cases, libspng's own text for the rest.
std::string corrupt_reason(int err, std::span<const unsigned char> png, const spng_ihdr& ihdr) {
    switch (err) {
        case SPNG_EWIDTH:
        case SPNG_EHEIGHT:
            if (ihdr.width == 0 || ihdr.height == 0) return "0-pixel image";
            break;
        case SPNG_EBIT_DEPTH:
            return "1/2/4/8/16-bit only";
        case SPNG_EIDAT_TOO_SHORT:
            return "not enough pixels";
        case SPNG_EFILTER:
            return "invalid filter";
        case SPNG_ECHUNK_UNKNOWN_CRITICAL:
            return "unknown critical chunk '" + unknown_critical_chunk(png) + "'";
        case SPNG_EZLIB:
        case SPNG_EIDAT_STREAM: {
            const std::vector<unsigned char> h = zlib_header(png);
            const bool header_ok = h.size() == 2 && (h[0] & 0x0f) == 8 && (h[0] >> 4) <= 7 &&
                                   (h[0] * 256 + h[1]) % 31 == 0 && (h[1] & 0x20) == 0;
            return header_ok ? "undecodable image data" : "bad zlib header";
        }
        default:
            break;
    }
    return printable(spng_strerror(err));
}

/// A libspng context reading `png` with phasespace's limits.
Spng open_spng(std::span<const unsigned char> png) {
    Spng ctx(spng_ctx_new(0));
    if (!ctx) throw std::bad_alloc();
    spng_set_crc_action(ctx.get(), SPNG_CRC_USE, SPNG_CRC_USE);
    spng_set_image_limits(ctx.get(), kMaxSide, kMaxSide);
    spng_set_chunk_limits(ctx.get(), kMaxChunkBytes, kMaxChunkCacheBytes);
    spng_set_png_buffer(ctx.get(), png.data(), png.size());
    return ctx;
}

/// The largest palette index in the image of `png` (a palette image of `depth` bits).
unsigned largest_palette_index(std::span<const unsigned char> png, const spng_ihdr& ihdr,
                               const std::string& name) {
    const Spng ctx = open_spng(png);
    std::size_t size = 0;
    int err = spng_decoded_image_size(ctx.get(), SPNG_FMT_PNG, &size);
    std::vector<unsigned char> indices(err == 0 ? size : 0);
    if (err == 0) err = spng_decode_image(ctx.get(), indices.data(), size, SPNG_FMT_PNG, 0);
    if (err != 0) {
        unreadable(UnreadableImage::Reason::corrupt, name,
                   "corrupt (" + corrupt_reason(err, png, ihdr) + ")");
    }
    // SPNG_FMT_PNG: the rows as the file packs them, each starting on a byte
    const unsigned depth = ihdr.bit_depth, mask = (1u << depth) - 1;
    const std::size_t row_bytes = (std::size_t{ihdr.width} * depth + 7) / 8;
    unsigned largest = 0;
    for (std::size_t y = 0; y < ihdr.height; ++y) {
        const unsigned char* row = &indices[y * row_bytes];
        for (std::size_t x = 0; x < ihdr.width; ++x) {
            const std::size_t bit = x * depth;
            largest = std::max(largest, (row[bit / 8] >> (8 - depth - bit % 8)) & mask);
        }
    }
    return largest;
}

/// libspng's decode of a PNG whose structure check_structure passed, into RGBA8.
Image decode_spng(std::span<const unsigned char> png, const std::string& name) {
    const Spng ctx = open_spng(png);
    spng_ihdr ihdr{};
    const auto fail = [&](int err) {
        unreadable(UnreadableImage::Reason::corrupt, name,
                   "corrupt (" + corrupt_reason(err, png, ihdr) + ")");
    };
    if (const int err = spng_get_ihdr(ctx.get(), &ihdr); err != 0) {
        // the fields as the file has them, for the reason of a header libspng refuses
        if (png.size() >= 24) ihdr.width = read_be32(&png[16]), ihdr.height = read_be32(&png[20]);
        fail(err);
    }
    std::size_t size = 0;
    if (const int err = spng_decoded_image_size(ctx.get(), SPNG_FMT_RGBA8, &size); err != 0) {
        fail(err);
    }
    Image image(static_cast<int>(ihdr.width), static_cast<int>(ihdr.height), uninitialized);
    PHASESPACE_CHECK(size == image.bytes().size());
    if (const int err = spng_decode_image(ctx.get(), image.bytes().data(), size, SPNG_FMT_RGBA8,
                                          SPNG_DECODE_TRNS);
        err != 0) {
        fail(err);
    }
    if (ihdr.color_type == SPNG_COLOR_TYPE_INDEXED) {
        // libspng draws an index beyond the PLTE as opaque black; such a file is corrupt
        spng_plte plte{};
        spng_get_plte(ctx.get(), &plte);
        if (plte.n_entries < (1u << ihdr.bit_depth)) {
            const unsigned largest = largest_palette_index(png, ihdr, name);
            if (largest >= plte.n_entries) {
                unreadable(UnreadableImage::Reason::corrupt, name,
                           "corrupt (palette index " + std::to_string(largest) +
                               " but the PLTE has " + std::to_string(plte.n_entries) + " entries)");
            }
        }
    }
    return image;
}

// ---------------------------------------------------------------------------------------------
// The fast path of the common file (8-bit RGB or RGBA, not interlaced, only IHDR, IDAT and IEND
// chunks, as phasespace, stb_image_write and PIL write them): the zlib stream inflated in one
// call by libdeflate, the rows unfiltered here a pixel at a time. Any other file, and any
// stream libdeflate refuses (a bad Adler-32, trailing bytes, a short or long stream) or a row
// with an unknown filter type, goes to libspng, which gives the pixels or the message it gave
// before. 1024² RGBA: libspng's byte-wise defilter and zlib were half a `golden run` case.

#if defined(__SSSE3__)
/// The Paeth unfilter of a row of `n` bytes of `bpp`-byte pixels (3 or 4) with SSE: a pixel at
/// a time (each depends on the one before) in 16-bit lanes, as libpng's
/// filter_sse2_intrinsics.c does; reads and writes exactly the row's bytes.
template <std::size_t bpp>
void unpaeth_sse(const std::uint8_t* in, const std::uint8_t* prev, std::uint8_t* out,
                 std::size_t n) {
    static_assert(bpp == 3 || bpp == 4);
    // four bytes where the row has them (a 3-byte copy through memory would stall the load
    // that follows it); the fourth of an RGB pixel is worked on and not stored
    const auto load = [n](const std::uint8_t* row, std::size_t i) {
        std::int32_t v;
        if (bpp == 4 || i + 4 <= n) {
            std::memcpy(&v, row + i, 4);
        } else {
            v = row[i] | row[i + 1] << 8 | row[i + 2] << 16;
        }
        return _mm_cvtsi32_si128(v);
    };
    const auto store = [](std::uint8_t* p, __m128i v) {
        const std::int32_t x = _mm_cvtsi128_si32(v);
        std::memcpy(p, &x, bpp);
    };
    const __m128i zero = _mm_setzero_si128();
    __m128i a = zero, c = zero;  // 16-bit lanes: left, upper left
    for (std::size_t i = 0; i < n; i += bpp) {
        const __m128i b = _mm_unpacklo_epi8(load(prev, i), zero);
        const __m128i d = _mm_unpacklo_epi8(load(in, i), zero);
        __m128i pa = _mm_sub_epi16(b, c), pb = _mm_sub_epi16(a, c);
        __m128i pc = _mm_add_epi16(pa, pb);
        pa = _mm_abs_epi16(pa), pb = _mm_abs_epi16(pb), pc = _mm_abs_epi16(pc);
        const __m128i smallest = _mm_min_epi16(pc, _mm_min_epi16(pa, pb));
        const __m128i is_a = _mm_cmpeq_epi16(smallest, pa);
        const __m128i is_b = _mm_cmpeq_epi16(smallest, pb);
        // a where pa is the smallest, else b where pb is, else c
        const __m128i b_or_c = _mm_or_si128(_mm_and_si128(is_b, b), _mm_andnot_si128(is_b, c));
        const __m128i nearest =
            _mm_or_si128(_mm_and_si128(is_a, a), _mm_andnot_si128(is_a, b_or_c));
        a = _mm_and_si128(_mm_add_epi16(d, nearest), _mm_set1_epi16(0xff));
        store(out + i, _mm_packus_epi16(a, zero));
        c = b;
    }
}
#endif

/// Unfilters one row of `n` bytes of `bpp`-byte pixels: `in` (may be `out`) with its filter
/// `type`, `prev` the previous row unfiltered (zeros for the first). False for a type above 4.
template <std::size_t bpp>
bool unfilter_row(unsigned type, const std::uint8_t* in, const std::uint8_t* prev,
                  std::uint8_t* out, std::size_t n) {
    switch (type) {
        case 0:
            if (in != out) std::memcpy(out, in, n);
            return true;
        case 1:
            for (std::size_t i = 0; i < bpp && i < n; ++i) out[i] = in[i];
            for (std::size_t i = bpp; i < n; ++i) out[i] = std::uint8_t(in[i] + out[i - bpp]);
            return true;
        case 2:
            for (std::size_t i = 0; i < n; ++i) out[i] = std::uint8_t(in[i] + prev[i]);
            return true;
        case 3:
            for (std::size_t i = 0; i < bpp && i < n; ++i) {
                out[i] = std::uint8_t(in[i] + (prev[i] >> 1));
            }
            for (std::size_t i = bpp; i < n; ++i) {
                out[i] = std::uint8_t(in[i] + ((out[i - bpp] + prev[i]) >> 1));
            }
            return true;
        case 4:
#if defined(__SSSE3__)
            if constexpr (bpp == 3) {
                unpaeth_sse<3>(in, prev, out, n);
                return true;
            }
#endif
            for (std::size_t i = 0; i < bpp && i < n; ++i) out[i] = std::uint8_t(in[i] + prev[i]);
            for (std::size_t i = bpp; i < n; ++i) {
                const int a = out[i - bpp], b = prev[i], c = prev[i - bpp];
                const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
                out[i] = std::uint8_t(in[i] + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c));
            }
            return true;
        default:
            return false;
    }
}

#if defined(__SSSE3__)
/// RGBA rows with SSE: a pixel (4 bytes) at a time where each depends on the one before (sub,
/// average, Paeth in 16-bit lanes: unpaeth_sse), 16 bytes at a time for up; the same bytes as
/// unfilter_row<4>.
template <>
bool unfilter_row<4>(unsigned type, const std::uint8_t* in, const std::uint8_t* prev,
                     std::uint8_t* out, std::size_t n) {
    const auto load4 = [](const std::uint8_t* p) {
        std::int32_t v;
        std::memcpy(&v, p, 4);
        return _mm_cvtsi32_si128(v);
    };
    const auto store4 = [](std::uint8_t* p, __m128i v) {
        const std::int32_t x = _mm_cvtsi128_si32(v);
        std::memcpy(p, &x, 4);
    };
    const __m128i zero = _mm_setzero_si128();
    switch (type) {
        case 0:
            if (in != out) std::memcpy(out, in, n);
            return true;
        case 1: {
            __m128i a = zero;
            for (std::size_t i = 0; i < n; i += 4) {
                a = _mm_add_epi8(a, load4(in + i));
                store4(out + i, a);
            }
            return true;
        }
        case 2: {
            std::size_t i = 0;
            for (; i + 16 <= n; i += 16) {
                const __m128i v =
                    _mm_add_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i)),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(prev + i)));
                _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), v);
            }
            for (; i < n; ++i) out[i] = std::uint8_t(in[i] + prev[i]);
            return true;
        }
        case 3: {
            // (a + b) >> 1 = avg_epu8(a, b) (which rounds up) less the odd bit of a ^ b
            const __m128i one = _mm_set1_epi8(1);
            __m128i a = zero;
            for (std::size_t i = 0; i < n; i += 4) {
                const __m128i b = load4(prev + i);
                const __m128i mean =
                    _mm_sub_epi8(_mm_avg_epu8(a, b), _mm_and_si128(_mm_xor_si128(a, b), one));
                a = _mm_add_epi8(load4(in + i), mean);
                store4(out + i, a);
            }
            return true;
        }
        case 4:
            unpaeth_sse<4>(in, prev, out, n);
            return true;
        default:
            return false;
    }
}
#endif

struct FreeDecompressor {
    void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};

/// The fast path's decode of `png` (structure checked), or nullopt: libspng's turn.
std::optional<Image> decode_common(std::span<const unsigned char> png) {
    if (png.size() < 33 || read_be32(&png[8]) != 13 || std::memcmp(&png[12], "IHDR", 4) != 0 ||
        png[24] != 8 || (png[25] != 2 && png[25] != 6) || png[26] != 0 || png[27] != 0 ||
        png[28] != 0) {
        return std::nullopt;  // (the chunks are read from offset 33: an IHDR of 13 bytes)
    }
    const std::uint32_t width = read_be32(&png[16]), height = read_be32(&png[20]);
    if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide) return std::nullopt;
    // IHDR, then IDAT chunks one after the other, then IEND: nothing else
    std::vector<std::span<const unsigned char>> idat;
    std::size_t at = 33, idat_bytes = 0;
    bool ended = false;
    while (png.size() - at >= 12) {
        const std::uint32_t length = read_be32(&png[at]);
        // a chunk past the file's end (libspng names the error; `at` stays within the file)
        if (length > png.size() - at - 12) return std::nullopt;
        const unsigned char* type = &png[at + 4];
        if (std::memcmp(type, "IDAT", 4) == 0 && !ended) {
            idat.emplace_back(&png[at + 8], length);
            idat_bytes += length;
        } else if (std::memcmp(type, "IEND", 4) == 0 && !idat.empty() && length == 0) {
            ended = true;
            break;
        } else {
            return std::nullopt;
        }
        at += 12 + std::size_t(length);
    }
    if (!ended) return std::nullopt;
    std::vector<unsigned char> joined;
    std::span<const unsigned char> stream = idat.front();
    if (idat.size() > 1) {
        joined.reserve(idat_bytes);
        for (const auto& part : idat) joined.insert(joined.end(), part.begin(), part.end());
        stream = joined;
    }
    const std::size_t channels = png[25] == 6 ? 4 : 3;
    const std::size_t w = width, h = height, row = w * channels;
    const std::size_t raw_bytes = (row + 1) * h;
    thread_local std::unique_ptr<libdeflate_decompressor, FreeDecompressor> decompressor;
    if (!decompressor) decompressor.reset(libdeflate_alloc_decompressor());
    if (!decompressor) return std::nullopt;
    const auto raw = std::make_unique_for_overwrite<std::uint8_t[]>(raw_bytes);
    std::size_t in_used = 0, out_made = 0;
    if (libdeflate_zlib_decompress_ex(decompressor.get(), stream.data(), stream.size(), raw.get(),
                                      raw_bytes, &in_used, &out_made) != LIBDEFLATE_SUCCESS ||
        in_used != stream.size() || out_made != raw_bytes) {
        return std::nullopt;
    }
    Image image(int(width), int(height), uninitialized);
    std::uint8_t* pixels = image.bytes().data();
    const std::vector<std::uint8_t> zeros(row, 0);
    for (std::size_t y = 0; y < h; ++y) {
        std::uint8_t* in = raw.get() + y * (row + 1);
        if (channels == 4) {
            // straight into the image's row, against the row above it
            const std::uint8_t* prev = y == 0 ? zeros.data() : pixels + (y - 1) * row;
            if (!unfilter_row<4>(in[0], in + 1, prev, pixels + y * row, row)) return std::nullopt;
        } else {
            // in place (the row above ends right before this row's filter byte), then widened
            const std::uint8_t* prev = y == 0 ? zeros.data() : in - row;
            std::uint8_t* u = in + 1;
            if (!unfilter_row<3>(in[0], u, prev, u, row)) return std::nullopt;
            std::uint8_t* out = pixels + y * w * 4;
            for (std::size_t x = 0; x < w; ++x) {
                out[4 * x] = u[3 * x], out[4 * x + 1] = u[3 * x + 1];
                out[4 * x + 2] = u[3 * x + 2], out[4 * x + 3] = 255;
            }
        }
    }
    return image;
}

std::span<const unsigned char> as_bytes(std::span<const std::byte> bytes) {
    return {reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()};
}

}  // namespace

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
    if (!limits::png_encodable(image.width(), image.height())) {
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
    if (!b.compressor && !options.run_deflate) {
        b.compressor.reset(libdeflate_alloc_compressor(kDeflateLevel));
        if (!b.compressor) throw Error("PNG encoding failed (out of memory)");
    }
    const std::size_t bound = options.run_deflate
                                  ? run_deflate_bound(raw)
                                  : libdeflate_zlib_compress_bound(b.compressor.get(), raw);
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
        options.run_deflate
            ? run_deflate_zlib(rows, raw, channels, row_bytes, png + kIdatData)
            : libdeflate_zlib_compress(b.compressor.get(), rows, raw, png + kIdatData, bound);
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
    try {
        if (std::optional<Image> common = decode_common(png)) return std::move(*common);
        return decode_spng(png, name);
    } catch (const std::bad_alloc&) {
        // the allocation's purpose is known here: name it, not "std::bad_alloc"
        std::string size = "?";
        if (png.size() >= 24) {
            size =
                std::to_string(read_be32(&png[16])) + " x " + std::to_string(read_be32(&png[20]));
        }
        throw Error("out of memory decoding PNG '" + name + "' (" + size + " pixels as RGBA8)",
                    exit_code::failure);
    }
}

namespace {

/// The most bytes a PNG file with this IHDR may have: its pixel rows as 16-bit RGBA (the most
/// any colour type needs) stored uncompressed, the framing of IDAT chunks and 16 MiB of
/// ancillary chunks (text, ICC profile). Refuses, before anything else is read, a file that
/// is not a PNG or whose header has more pixels than are read.
std::size_t file_cap_from_header(std::string_view head, const std::string& name) {
    const auto* png = reinterpret_cast<const unsigned char*>(head.data());
    if (head.size() < sizeof kSignature || std::memcmp(png, kSignature, 8) != 0) {
        unreadable(UnreadableImage::Reason::not_png, name, "not a PNG file (no PNG signature)");
    }
    constexpr std::size_t kUnknown = std::size_t{64} << 20;  // the decoder reports what is wrong
    if (head.size() < 33 || std::memcmp(png + 12, "IHDR", 4) != 0) return kUnknown;
    const std::uint64_t width = read_be32(png + 16), height = read_be32(png + 20);
    if (static_cast<double>(width) * static_cast<double>(height) >
        static_cast<double>(kMaxPixels)) {
        unreadable(UnreadableImage::Reason::corrupt, name,
                   "too large (" + std::to_string(width) + " x " + std::to_string(height) +
                       " pixels; at most " + std::to_string(kMaxPixels) +
                       " pixels, 16384 x 16384, are read)");
    }
    const std::uint64_t raw = height * (1 + (width * 4 * 16 + 7) / 8);  // RGBA at 16 bit
    // IDAT chunks of 192 bytes or more: their 12 bytes of framing are at most 1/16 of the data
    return static_cast<std::size_t>(raw + raw / 16 + 1024 + kMaxChunkBytes);
}

}  // namespace

std::vector<std::byte> read_png_bytes(const std::filesystem::path& path, const std::string& name) {
    const std::string shown = name.empty() ? path.string() : name;
    std::string bytes;
    try {
        bytes = read_bounded(
            path, BoundedRead{"PNG", input_cap(InputKind::image), 33, [&](std::string_view head) {
                                  return file_cap_from_header(head, shown);
                              }});
    } catch (const InputError& e) {
        unreadable(UnreadableImage::Reason::missing, shown, e.reason());
    }
    const auto* data = reinterpret_cast<const std::byte*>(bytes.data());
    return std::vector<std::byte>(data, data + bytes.size());
}

PngHeader read_png_header(const std::filesystem::path& path) {
    const std::string name = path.string();
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) unreadable(UnreadableImage::Reason::missing, name, std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        unreadable(UnreadableImage::Reason::missing, name, "it is a folder");
    }
    unsigned char head[33];
    std::size_t done = 0;
    while (done < sizeof head) {
        const ssize_t n = ::read(fd, head + done, sizeof head - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) unreadable(UnreadableImage::Reason::missing, name, std::strerror(errno));
        if (n == 0) break;
        done += static_cast<std::size_t>(n);
    }
    if (done < 8 || std::memcmp(head, kSignature, 8) != 0) {
        unreadable(UnreadableImage::Reason::not_png, name, "not a PNG file (no PNG signature)");
    }
    if (done < sizeof head) unreadable(UnreadableImage::Reason::truncated, name, "truncated");
    if (read_be32(head + 8) != 13 || std::memcmp(head + 12, "IHDR", 4) != 0) {
        unreadable(UnreadableImage::Reason::corrupt, name, "corrupt (first chunk is not IHDR)");
    }
    (void)file_cap_from_header(std::string_view(reinterpret_cast<const char*>(head), done), name);
    return {read_be32(head + 16), read_be32(head + 20), head[24], head[25]};
}

Image read_png(const std::filesystem::path& path) {
    return decode_png(read_png_bytes(path), path.string());
}

}  // namespace phasespace::io

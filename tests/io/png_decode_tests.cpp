// PNG decoding against pixels known by construction: every colour type, each of the five row
// filters, odd sizes, split image data, 1- to 16-bit samples, interlacing, transparency; the
// messages of truncated or corrupt streams; and stb_image's pixels on phasespace's baselines.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/png.h"
#include "reference_codec.h"

namespace phasespace::io {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

std::vector<std::byte> as_bytes(const Bytes& b) {
    std::vector<std::byte> out(b.size());
    if (!b.empty()) std::memcpy(out.data(), b.data(), b.size());
    return out;
}

void put32(Bytes& out, std::uint32_t v) {
    for (int s : {24, 16, 8, 0}) out.push_back(static_cast<unsigned char>(v >> s));
}

/// Appends a chunk with its CRC (zlib's crc32, independent of the code under test).
void chunk(Bytes& out, const char* type, const Bytes& data) {
    put32(out, static_cast<std::uint32_t>(data.size()));
    Bytes body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    put32(out, static_cast<std::uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))));
}

Bytes zlib(const Bytes& raw, int level = 6) {
    uLongf n = compressBound(static_cast<uLong>(raw.size()));
    Bytes z(n);
    EXPECT_EQ(compress2(z.data(), &n, raw.data(), static_cast<uLong>(raw.size()), level), Z_OK);
    z.resize(n);
    return z;
}

int channels_of(int colour_type) {
    switch (colour_type) {
        case 0:
        case 3:
            return 1;
        case 2:
            return 3;
        case 4:
            return 2;
        default:
            return 4;
    }
}

/// The PNG predictor of filter `f` from left a, above b, upper-left c (the specification's
/// definitions, written out here independently of the decoder).
int predict(int f, int a, int b, int c) {
    switch (f) {
        case 1:
            return a;
        case 2:
            return b;
        case 3:
            return (a + b) / 2;
        case 4: {
            const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b),
                      pc = std::abs(p - c);
            return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
        }
        default:
            return 0;
    }
}

/// An 8-bit image of `colour_type` as its samples, row after row.
struct Samples {
    int width = 0, height = 0, colour_type = 6;
    Bytes data;
};

/// Samples that vary in every channel and position (and cover the wrap-around of the filters).
Samples pattern(int width, int height, int colour_type, int palette_entries = 256) {
    Samples s{width, height, colour_type, {}};
    const int n = channels_of(colour_type);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            for (int c = 0; c < n; ++c) {
                const unsigned v = static_cast<unsigned>(37 * x + 101 * y + 59 * c + x * y * 13 +
                                                         ((x ^ y) & 3) * 71);
                s.data.push_back(colour_type == 3 ? static_cast<unsigned char>(v % palette_entries)
                                                  : static_cast<unsigned char>(v));
            }
        }
    }
    return s;
}

/// A palette of `entries` colours, and its tRNS alphas (fewer than the entries).
Bytes palette_of(int entries) {
    Bytes p;
    for (int i = 0; i < entries; ++i) {
        p.push_back(static_cast<unsigned char>(i * 7 + 1));
        p.push_back(static_cast<unsigned char>(255 - i));
        p.push_back(static_cast<unsigned char>(i * 31));
    }
    return p;
}
Bytes alphas_of(int entries) {
    Bytes t;
    for (int i = 0; i < entries / 2; ++i) t.push_back(static_cast<unsigned char>(i * 13 + 5));
    return t;
}

struct PngSpec {
    int filter = 0;          ///< 0..4, or 5: each row its own filter (y % 5)
    int idat_chunks = 1;     ///< the stream split into this many IDAT chunks
    bool ancillary = false;  ///< tEXt and tIME before the image data
    int palette_entries = 256;
    bool transparency = false;  ///< tRNS (palette images)
    int level = 6;
};

/// The raw (filtered) image data of `s`: each row its filter byte and its filtered bytes.
Bytes filtered(const Samples& s, int filter) {
    const int bpp = channels_of(s.colour_type);
    const std::size_t stride = static_cast<std::size_t>(s.width) * bpp;
    Bytes raw;
    for (int y = 0; y < s.height; ++y) {
        const int f = filter == 5 ? y % 5 : filter;
        raw.push_back(static_cast<unsigned char>(f));
        const unsigned char* cur = &s.data[y * stride];
        const unsigned char* up = y > 0 ? &s.data[(y - 1) * stride] : nullptr;
        for (std::size_t i = 0; i < stride; ++i) {
            const int a = i >= std::size_t(bpp) ? cur[i - bpp] : 0;
            const int b = up ? up[i] : 0;
            const int c = up && i >= std::size_t(bpp) ? up[i - bpp] : 0;
            raw.push_back(static_cast<unsigned char>(cur[i] - predict(f, a, b, c)));
        }
    }
    return raw;
}

Bytes ihdr(int width, int height, int depth, int colour_type, int interlace = 0) {
    Bytes h;
    put32(h, static_cast<std::uint32_t>(width));
    put32(h, static_cast<std::uint32_t>(height));
    h.push_back(static_cast<unsigned char>(depth));
    h.push_back(static_cast<unsigned char>(colour_type));
    h.insert(h.end(), {0, 0, static_cast<unsigned char>(interlace)});
    return h;
}

/// A whole PNG of `s` written as `spec` says, its image data `stream` (zlib of the filtered rows
/// unless given).
Bytes make_png(const Samples& s, const PngSpec& spec, std::optional<Bytes> stream = {}) {
    Bytes out = {137, 80, 78, 71, 13, 10, 26, 10};
    chunk(out, "IHDR", ihdr(s.width, s.height, 8, s.colour_type));
    if (spec.ancillary) {
        chunk(out, "tEXt", {'C', 'o', 'm', 'm', 'e', 'n', 't', 0, 'h', 'i'});
        chunk(out, "tIME", {7, 234, 12, 13, 22, 0, 0});
    }
    if (s.colour_type == 3) {
        chunk(out, "PLTE", palette_of(spec.palette_entries));
        if (spec.transparency) chunk(out, "tRNS", alphas_of(spec.palette_entries));
    }
    const Bytes z = stream ? *stream : zlib(filtered(s, spec.filter), spec.level);
    const std::size_t parts = static_cast<std::size_t>(spec.idat_chunks);
    for (std::size_t k = 0; k < parts; ++k) {
        const std::size_t from = z.size() * k / parts, to = z.size() * (k + 1) / parts;
        chunk(out, "IDAT", Bytes(z.begin() + std::ptrdiff_t(from), z.begin() + std::ptrdiff_t(to)));
    }
    chunk(out, "IEND", {});
    return out;
}

/// The RGBA8 image `s` stands for, expanded here independently of the decoder.
Image expected_image(const Samples& s, const PngSpec& spec) {
    Image image(s.width, s.height);
    const int n = channels_of(s.colour_type);
    const Bytes plte = palette_of(spec.palette_entries);
    const Bytes trns = spec.transparency ? alphas_of(spec.palette_entries) : Bytes{};
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            const unsigned char* p = &s.data[(std::size_t(y) * s.width + x) * n];
            Rgba8 c;
            switch (s.colour_type) {
                case 0:
                    c = {p[0], p[0], p[0], 255};
                    break;
                case 4:
                    c = {p[0], p[0], p[0], p[1]};
                    break;
                case 2:
                    c = {p[0], p[1], p[2], 255};
                    break;
                case 3:
                    c = {plte[3 * p[0]], plte[3 * p[0] + 1], plte[3 * p[0] + 2],
                         p[0] < trns.size() ? trns[p[0]] : std::uint8_t{255}};
                    break;
                default:
                    c = {p[0], p[1], p[2], p[3]};
            }
            image.set(x, y, c);
        }
    }
    return image;
}

std::string describe(const Samples& s, const PngSpec& spec) {
    return "colour type " + std::to_string(s.colour_type) + ", " + std::to_string(s.width) + "x" +
           std::to_string(s.height) + ", filter " + std::to_string(spec.filter) + ", " +
           std::to_string(spec.idat_chunks) + " IDAT";
}

/// The message of decode_png's UnreadableImage for `file` (which must be corrupt), or "".
std::string message_of(const Bytes& file) {
    try {
        decode_png(as_bytes(file), "bad.png");
        ADD_FAILURE() << "decoded";
    } catch (const UnreadableImage& e) {
        EXPECT_EQ(e.reason(), UnreadableImage::Reason::corrupt);
        EXPECT_EQ(e.exit_code(), 3);
        return e.what();
    }
    return "";
}

/// A PNG of one IHDR, the `before` chunks (type, data), one IDAT of zlib(`raw`) and IEND.
Bytes small_png(const Bytes& header, const std::vector<std::pair<const char*, Bytes>>& before,
                const Bytes& raw) {
    Bytes out = {137, 80, 78, 71, 13, 10, 26, 10};
    chunk(out, "IHDR", header);
    for (const auto& [type, data] : before) chunk(out, type, data);
    chunk(out, "IDAT", zlib(raw));
    chunk(out, "IEND", {});
    return out;
}

TEST(PngDecode, EveryColourTypeFilterAndOddSizeGivesTheSourcePixels) {
    int checked = 0;
    for (const int colour_type : {0, 2, 3, 4, 6}) {
        for (const auto& [w, h] : {std::pair{1, 1}, {1, 7}, {7, 1}, {3, 5}, {17, 13}, {64, 3}}) {
            for (int filter = 0; filter <= 5; ++filter) {
                for (const int parts : {1, 3}) {
                    PngSpec spec;
                    spec.filter = filter, spec.idat_chunks = parts, spec.ancillary = parts > 1;
                    spec.transparency = colour_type == 3 && parts > 1;
                    spec.palette_entries = colour_type == 3 ? 200 : 256;
                    const Samples s = pattern(w, h, colour_type, spec.palette_entries);
                    EXPECT_EQ(decode_png(as_bytes(make_png(s, spec)), "t.png"),
                              expected_image(s, spec))
                        << describe(s, spec);
                    ++checked;
                }
            }
        }
    }
    EXPECT_EQ(checked, 5 * 6 * 6 * 2);
}

TEST(PngDecode, LargeImageWithEachFilterGivesTheSourcePixels) {
    // Wide rows, with values that wrap in every filter.
    for (const int colour_type : {2, 6}) {
        const Samples s = pattern(1031, 67, colour_type);
        for (int filter = 0; filter <= 5; ++filter) {
            PngSpec spec;
            spec.filter = filter;
            EXPECT_EQ(decode_png(as_bytes(make_png(s, spec)), "big.png"), expected_image(s, spec))
                << describe(s, spec);
        }
    }
}

TEST(PngDecode, SplitImageDataWithoutAncillaryChunksGivesTheSourcePixels) {
    // IHDR, IDAT chunks and IEND only: the 8-bit RGB and RGBA fast path (libdeflate over the
    // joined stream, the rows unfiltered by decode_png itself), every filter, at odd widths
    for (const int colour_type : {2, 6}) {
        for (const int width : {1, 5, 333}) {
            const Samples s = pattern(width, 9, colour_type);
            for (int filter = 0; filter <= 5; ++filter) {
                PngSpec spec;
                spec.filter = filter, spec.idat_chunks = 4;
                EXPECT_EQ(decode_png(as_bytes(make_png(s, spec)), "split.png"),
                          expected_image(s, spec))
                    << describe(s, spec);
            }
        }
    }
}

/// Every PNG under tests/ (golden baselines, bad-input corpus, fuzz regressions) decodes or is
/// refused with a one-line message naming it; the golden baselines all decode, to the pixels
/// stb_image gives.
TEST(PngDecode, EveryPngUnderTestsDecodesOrIsRefusedInOneLine) {
    int files = 0, golden = 0;
    for (const auto& entry :
         fs::recursive_directory_iterator(fs::path(PHASESPACE_SOURCE_DIR) / "tests")) {
        if (!entry.is_regular_file() || entry.path().extension() != ".png") continue;
        ++files;
        std::ifstream in(entry.path(), std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
        std::vector<std::byte> png(text.size());
        if (!text.empty()) std::memcpy(png.data(), text.data(), text.size());  // an empty file too
        const std::string name = entry.path().string();
        std::optional<Image> image;
        try {
            image = decode_png(png, name);
        } catch (const UnreadableImage& e) {
            const std::string message = e.what();
            EXPECT_EQ(message.rfind("cannot read PNG '" + name + "': ", 0), 0u) << message;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
        // the project's golden baselines (tests/golden/baselines/SET/) must all decode
        if (name.find("/tests/golden/") != std::string::npos) {
            ++golden;
            ASSERT_TRUE(image.has_value()) << name;
            EXPECT_EQ(*image, test::stb_decode_png(png)) << name;
        }
    }
    EXPECT_GE(files, 20);
    EXPECT_GE(golden, 10);
}

TEST(PngDecode, DeepShallowInterlacedAndKeyedLayouts) {
    const auto check = [](const Bytes& file, const Image& want, const std::string& what) {
        EXPECT_EQ(decode_png(as_bytes(file), "x.png"), want) << what;
    };
    // 16-bit RGBA, 1x1: each sample's high byte
    check(small_png(ihdr(1, 1, 16, 6), {}, {0, 0xff, 0xff, 0x80, 0x00, 0x00, 0x10, 0x7f, 0xff}),
          Image(1, 1, Rgba8{255, 128, 0, 127}), "16-bit");
    // 1-bit grey, 3x1: 101
    {
        Image want(3, 1, Rgba8{255, 255, 255, 255});
        want.set(1, 0, {0, 0, 0, 255});
        check(small_png(ihdr(3, 1, 1, 0), {}, {0, 0xa0}), want, "1-bit grey");
    }
    // 2-bit grey, 4x1: 0 1 2 3 -> 0, 85, 170, 255
    {
        Image want(4, 1);
        for (int x = 0; x < 4; ++x) {
            const auto v = static_cast<std::uint8_t>(85 * x);
            want.set(x, 0, {v, v, v, 255});
        }
        check(small_png(ihdr(4, 1, 2, 0), {}, {0, 0x1b}), want, "2-bit grey");
    }
    // 4-bit palette, 3x1: indices 2 0 1 (the second byte's low nibble is padding)
    {
        const Bytes plte = {10, 20, 30, 40, 50, 60, 70, 80, 90};
        Image want(3, 1, Rgba8{70, 80, 90, 255});
        want.set(1, 0, {10, 20, 30, 128});
        want.set(2, 0, {40, 50, 60, 255});
        check(small_png(ihdr(3, 1, 4, 3), {{"PLTE", plte}, {"tRNS", {128}}}, {0, 0x20, 0x10}), want,
              "4-bit palette");
    }
    // interlaced 1x1 RGB (Adam7: only pass 1 has a pixel)
    check(small_png(ihdr(1, 1, 8, 2, 1), {}, {0, 9, 8, 7}), Image(1, 1, Rgba8{9, 8, 7, 255}),
          "interlaced");
    // RGB with a tRNS colour key: the keyed pixel is transparent
    {
        Image want(2, 1, Rgba8{9, 8, 7, 0});
        want.set(1, 0, {1, 2, 3, 255});
        check(small_png(ihdr(2, 1, 8, 2), {{"tRNS", {0, 9, 0, 8, 0, 7}}}, {0, 9, 8, 7, 1, 2, 3}),
              want, "RGB tRNS");
    }
    // a stream with bytes after its end: they are ignored
    {
        const Samples s = pattern(5, 4, 6);
        PngSpec spec;
        Bytes raw = filtered(s, 1);
        raw.insert(raw.end(), 9, 0);
        spec.filter = 1;
        check(make_png(s, spec, zlib(raw)), expected_image(s, spec), "extra data");
    }
    // a wrong Adler-32: not checked (the chunk CRCs are)
    {
        const Samples s = pattern(5, 4, 2);
        PngSpec spec;
        Bytes z = zlib(filtered(s, 4));
        z.back() ^= 0x55;
        spec.filter = 4;
        check(make_png(s, spec, z), expected_image(s, spec), "bad Adler-32");
    }
}

TEST(PngDecode, BadAdler32FallsBackToLibspngAndGivesThePixels) {
    // the fast path (RGB, RGBA: libdeflate checks the Adler-32 and refuses) hands the file to
    // libspng, which checks the chunk CRCs but not the Adler-32: the same pixels as a good
    // file, whatever the filter, width and IDAT split; so does libspng's own path (ancillary
    // chunks, a palette)
    int checked = 0;
    for (const int colour_type : {2, 6, 3}) {
        for (const int width : {1, 7, 333}) {
            for (int filter = 0; filter <= 5; ++filter) {
                for (const int parts : {1, 3}) {
                    PngSpec spec;
                    spec.filter = filter, spec.idat_chunks = parts, spec.ancillary = parts > 1;
                    const Samples s = pattern(width, 5, colour_type);
                    for (const int byte : {1, 2, 3, 4}) {  // each of the four Adler-32 bytes
                        Bytes z = zlib(filtered(s, filter));
                        z[z.size() - static_cast<std::size_t>(byte)] ^= 0x21;
                        EXPECT_EQ(decode_png(as_bytes(make_png(s, spec, z)), "adler.png"),
                                  expected_image(s, spec))
                            << describe(s, spec) << ", Adler-32 byte " << byte;
                        ++checked;
                    }
                }
            }
        }
    }
    EXPECT_EQ(checked, 3 * 3 * 6 * 2 * 4);
    // a bad Adler-32 does not excuse a short stream: still corrupt, in one line
    const Samples s = pattern(9, 6, 6);
    const Bytes raw = filtered(s, 4);
    Bytes z = zlib(Bytes(raw.begin(), raw.end() - 10));
    z.back() ^= 0x21;
    EXPECT_EQ(message_of(make_png(s, PngSpec{}, z)),
              "cannot read PNG 'bad.png': corrupt (not enough pixels)");
}

TEST(PngDecode, CorruptStreamsSayWhatIsWrong) {
    const Samples s = pattern(9, 6, 6);
    PngSpec spec;
    const Bytes raw = filtered(s, 0);
    // the stream cut short (the chunk structure intact): too few pixels
    Bytes z = zlib(raw);
    z.resize(z.size() / 2);
    EXPECT_EQ(message_of(make_png(s, spec, z)).rfind("cannot read PNG 'bad.png': corrupt (", 0),
              0u);
    // a stream that inflates to fewer bytes than the header implies
    EXPECT_EQ(message_of(make_png(s, spec, zlib(Bytes(raw.begin(), raw.end() - 10)))),
              "cannot read PNG 'bad.png': corrupt (not enough pixels)");
    // a filter type above 4
    Bytes bad_filter = raw;
    bad_filter[(9 * 4 + 1) * 2] = 5;
    EXPECT_EQ(message_of(make_png(s, spec, zlib(bad_filter))),
              "cannot read PNG 'bad.png': corrupt (invalid filter)");
    // not a zlib stream at all
    EXPECT_EQ(message_of(make_png(s, spec, Bytes{1, 2, 3, 4, 5, 6})),
              "cannot read PNG 'bad.png': corrupt (bad zlib header)");
    // a zlib header, then no valid deflate data
    Bytes garbage = {0x78, 0x9c};
    garbage.insert(garbage.end(), 40, 0xff);
    EXPECT_EQ(message_of(make_png(s, spec, garbage)),
              "cannot read PNG 'bad.png': corrupt (undecodable image data)");
    // the image data split by another chunk (IDAT chunks must be consecutive)
    Bytes split = {137, 80, 78, 71, 13, 10, 26, 10};
    chunk(split, "IHDR", ihdr(9, 6, 8, 6));
    const Bytes whole = zlib(raw);
    chunk(split, "IDAT", Bytes(whole.begin(), whole.begin() + 10));
    chunk(split, "tIME", {7, 234, 12, 13, 22, 0, 0});
    chunk(split, "IDAT", Bytes(whole.begin() + 10, whole.end()));
    chunk(split, "IEND", {});
    EXPECT_EQ(message_of(split), "cannot read PNG 'bad.png': corrupt (not enough pixels)");
    // header values out of range
    EXPECT_EQ(message_of(small_png(ihdr(0, 5, 8, 6), {}, {0})),
              "cannot read PNG 'bad.png': corrupt (0-pixel image)");
    EXPECT_EQ(message_of(small_png(ihdr(6, 5, 7, 6), {}, {0})),
              "cannot read PNG 'bad.png': corrupt (1/2/4/8/16-bit only)");
}

TEST(PngDecode, PaletteIndexBeyondThePlteIsCorrupt) {
    Samples s = pattern(4, 2, 3, 4);
    s.data[5] = 7;  // the PLTE has 4 entries
    PngSpec spec;
    spec.palette_entries = 4;
    EXPECT_EQ(message_of(make_png(s, spec)),
              "cannot read PNG 'bad.png': corrupt (palette index 7 but the PLTE has 4 entries)");
    // within the palette it decodes
    s.data[5] = 3;
    EXPECT_EQ(decode_png(as_bytes(make_png(s, spec)), "pal.png"), expected_image(s, spec));
    // in a 2-bit image (4 indices per byte): 0 3 1 2 under a PLTE of 3 entries
    const Bytes plte = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    EXPECT_EQ(message_of(small_png(ihdr(4, 1, 2, 3), {{"PLTE", plte}}, {0, 0x36})),
              "cannot read PNG 'bad.png': corrupt (palette index 3 but the PLTE has 3 entries)");
}

TEST(PngDecode, ThreadsDecodingAtOnceGetTheirOwnPixelsAndMessages) {
    const Samples s = pattern(33, 21, 6);
    const PngSpec spec;
    const auto good = as_bytes(make_png(s, spec));
    const Image want = expected_image(s, spec);
    const Bytes raw = filtered(s, 0);
    const Bytes short_file = make_png(s, spec, zlib(Bytes(raw.begin(), raw.end() - 10)));
    Bytes bad_filter = raw;
    bad_filter[1 + 33 * 4] = 9;
    const Bytes filter_file = make_png(s, spec, zlib(bad_filter));
    std::vector<std::string> failures(4);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < failures.size(); ++t) {
        threads.emplace_back([&, t] {
            const Bytes& bad = t % 2 ? short_file : filter_file;
            const std::string reason = t % 2 ? "not enough pixels" : "invalid filter";
            for (int i = 0; i < 50 && failures[t].empty(); ++i) {
                if (!(decode_png(good, "good.png") == want)) failures[t] = "wrong pixels";
                try {
                    decode_png(as_bytes(bad), "bad.png");
                    failures[t] = "decoded a bad file";
                } catch (const UnreadableImage& e) {
                    if (e.what() != "cannot read PNG 'bad.png': corrupt (" + reason + ")") {
                        failures[t] = e.what();
                    }
                }
            }
        });
    }
    for (std::thread& thread : threads) thread.join();
    for (const std::string& f : failures) EXPECT_EQ(f, "");
}

}  // namespace
}  // namespace phasespace::io

#include "io/png.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <random>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "reference_codec.h"

namespace phasespace::io {
namespace {

namespace fs = std::filesystem;

/// 6x5 with a different colour and alpha in every pixel: catches R/B swaps, flips and transposes.
Image asymmetric_6x5(bool opaque = false) {
    Image image(6, 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 6; ++x) {
            image.set(
                x, y,
                Rgba8{
                    static_cast<std::uint8_t>(40 * x + 3), static_cast<std::uint8_t>(50 * y),
                    static_cast<std::uint8_t>(255 - 7 * x * y),
                    opaque ? std::uint8_t{255} : static_cast<std::uint8_t>(255 - 9 * (x + 6 * y))});
        }
    return image;
}

/// A fresh empty folder under the test binary's temp dir.
fs::path scratch_dir(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("phasespace_png_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::byte> slurp(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> out(chars.size());
    std::memcpy(out.data(), chars.data(), chars.size());
    return out;
}

void spit(const fs::path& path, std::span<const std::byte> bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

std::uint32_t be32(const std::vector<std::byte>& b, std::size_t at) {
    return (std::to_integer<std::uint32_t>(b[at]) << 24) |
           (std::to_integer<std::uint32_t>(b[at + 1]) << 16) |
           (std::to_integer<std::uint32_t>(b[at + 2]) << 8) |
           std::to_integer<std::uint32_t>(b[at + 3]);
}

/// An independent PNG decoder for 8-bit RGB/RGBA non-interlaced files (zlib + the five PNG
/// filters written out here), checking every chunk CRC with zlib's crc32.
Image independent_decode(const std::vector<std::byte>& png) {
    const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    EXPECT_EQ(std::memcmp(png.data(), signature, 8), 0);
    std::size_t at = 8;
    int width = 0, height = 0, colour_type = -1;
    std::vector<unsigned char> idat;
    bool iend = false;
    while (at + 12 <= png.size() && !iend) {
        const std::uint32_t length = be32(png, at);
        const auto* type = reinterpret_cast<const char*>(&png[at + 4]);
        const auto* data = reinterpret_cast<const unsigned char*>(&png[at + 8]);
        const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type), length + 4);
        EXPECT_EQ(crc, be32(png, at + 8 + length)) << std::string(type, 4);
        const std::string name(type, 4);
        if (name == "IHDR") {
            EXPECT_EQ(length, 13u);
            width = static_cast<int>(be32(png, at + 8));
            height = static_cast<int>(be32(png, at + 12));
            EXPECT_EQ(data[8], 8) << "bit depth";
            colour_type = data[9];
            EXPECT_EQ(data[12], 0) << "interlace";
        } else if (name == "IDAT") {
            idat.insert(idat.end(), data, data + length);
        } else if (name == "IEND") {
            iend = true;
        }
        at += 12 + length;
    }
    EXPECT_TRUE(iend);
    EXPECT_EQ(at, png.size()) << "bytes after IEND";
    const int channels = colour_type == 6 ? 4 : colour_type == 2 ? 3 : 0;
    EXPECT_NE(channels, 0) << "colour type " << colour_type;
    if (channels == 0) return {};
    const std::size_t stride = static_cast<std::size_t>(width) * channels;
    std::vector<unsigned char> raw((stride + 1) * height);
    uLongf raw_len = raw.size();
    EXPECT_EQ(uncompress(raw.data(), &raw_len, idat.data(), idat.size()), Z_OK);
    EXPECT_EQ(raw_len, raw.size());
    std::vector<unsigned char> prev(stride, 0), cur(stride);
    Image image(width, height);
    for (int y = 0; y < height; ++y) {
        const unsigned char* line = &raw[y * (stride + 1)];
        const int filter = line[0];
        for (std::size_t i = 0; i < stride; ++i) {
            const int a = i >= static_cast<std::size_t>(channels) ? cur[i - channels] : 0;
            const int b = prev[i];
            const int c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
            int predictor = 0;
            switch (filter) {
                case 0:
                    predictor = 0;
                    break;
                case 1:
                    predictor = a;
                    break;
                case 2:
                    predictor = b;
                    break;
                case 3:
                    predictor = (a + b) / 2;
                    break;
                case 4: {
                    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b),
                              pc = std::abs(p - c);
                    predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
                    break;
                }
                default:
                    ADD_FAILURE() << "filter " << filter;
            }
            cur[i] = static_cast<unsigned char>(line[1 + i] + predictor);
        }
        for (int x = 0; x < width; ++x) {
            const unsigned char* p = &cur[static_cast<std::size_t>(x) * channels];
            image.set(x, y, Rgba8{p[0], p[1], p[2], channels == 4 ? p[3] : std::uint8_t{255}});
        }
        std::swap(prev, cur);
    }
    return image;
}

TEST(Png, RoundTripOf6x5WithAlphaIsByteExact) {
    const Image image = asymmetric_6x5();
    EXPECT_EQ(decode_png(encode_png(image)), image);
}

TEST(Png, OpaqueImageCanBeStoredAsRgbAndRoundTrips) {
    const Image image = asymmetric_6x5(/*opaque=*/true);
    const auto rgb = encode_png(image, PngOptions{.rgb_when_opaque = true});
    EXPECT_EQ(std::to_integer<int>(rgb[8 + 8 + 9]), 2) << "IHDR colour type RGB";
    EXPECT_EQ(decode_png(rgb), image);
    const auto rgba = encode_png(image);
    EXPECT_EQ(std::to_integer<int>(rgba[8 + 8 + 9]), 6) << "IHDR colour type RGBA by default";
    EXPECT_EQ(decode_png(rgba), image);
    const auto translucent = encode_png(asymmetric_6x5(), PngOptions{.rgb_when_opaque = true});
    EXPECT_EQ(std::to_integer<int>(translucent[8 + 8 + 9]), 6) << "alpha kept when not opaque";
}

TEST(Png, IndependentDecoderReadsTheSamePixels) {
    const Image translucent = asymmetric_6x5();
    EXPECT_EQ(independent_decode(encode_png(translucent)), translucent);
    const Image opaque = asymmetric_6x5(true);
    EXPECT_EQ(independent_decode(encode_png(opaque)), opaque);
    EXPECT_EQ(independent_decode(encode_png(opaque, {.rgb_when_opaque = true})), opaque);
    Image large(301, 97, Rgba8{250, 248, 245, 255});
    for (int x = 0; x < 301; ++x)
        large.set(x, (x * 7) % 97, Rgba8{static_cast<std::uint8_t>(x), 9, 200, 255});
    EXPECT_EQ(independent_decode(encode_png(large)), large);
}

TEST(Png, HeaderFieldsDescribeTheImage) {
    const auto png = encode_png(asymmetric_6x5());
    EXPECT_EQ(be32(png, 8), 13u);
    EXPECT_EQ(std::memcmp(&png[12], "IHDR", 4), 0);
    EXPECT_EQ(be32(png, 16), 6u);
    EXPECT_EQ(be32(png, 20), 5u);
}

TEST(Png, EncodingIsDeterministic) {
    Image image(257, 129, Rgba8{10, 20, 30, 255});
    for (int i = 0; i < 257; ++i)
        image.set(i, (i * 31) % 129, Rgba8{255, static_cast<std::uint8_t>(i), 0, 128});
    const auto a = encode_png(image);
    const auto b = encode_png(image);
    EXPECT_EQ(a, b);
    const fs::path dir = scratch_dir("determinism");
    write_png(dir / "a.png", image);
    write_png(dir / "b.png", image);
    EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "b.png"));
    EXPECT_EQ(slurp(dir / "a.png"), a);
    fs::remove_all(dir);
}

TEST(Png, ConcurrentEncodesGiveTheSameBytes) {
    Image image(97, 61, Rgba8{250, 248, 245, 255});
    for (int x = 0; x < 97; ++x) image.set(x, (x * 5) % 61, Rgba8{31, 119, 180, 255});
    const auto expected = encode_png(image);
    std::vector<std::vector<std::byte>> results(4);
    std::vector<std::thread> threads;
    for (auto& result : results) {
        threads.emplace_back([&image, &result] {
            for (int i = 0; i < 20; ++i) result = encode_png(image);
        });
    }
    for (auto& thread : threads) thread.join();
    for (const auto& result : results) EXPECT_EQ(result, expected);
}

TEST(Png, EncoderWritesTheBytesOfStbImageWrite) {
    // Sizes that grow and shrink, so the encoder's per-thread buffers are reused with stale
    // bytes in them; flat areas (long matches), noise (literals), opaque and translucent.
    std::mt19937 rng(7);
    for (const auto& [w, h] : {std::pair{1, 1}, {301, 97}, {6, 5}, {512, 512}, {3, 700}, {97, 2}}) {
        for (const bool translucent : {false, true}) {
            Image image(w, h, Rgba8{250, 248, 245, 255});
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    if ((x / 16 + y / 8) % 3 != 0) continue;
                    image.set(x, y,
                              Rgba8{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(x),
                                    static_cast<std::uint8_t>(y), 255});
                }
            if (translucent) image.set(w - 1, h - 1, Rgba8{1, 2, 3, 254});
            const std::string what = std::to_string(w) + "x" + std::to_string(h) +
                                     (translucent ? " translucent" : " opaque");
            EXPECT_EQ(encode_png(image), test::stb_encode_png(image, false)) << what;
            EXPECT_EQ(encode_png(image, {.rgb_when_opaque = true}),
                      test::stb_encode_png(image, !translucent))
                << what;
            EXPECT_EQ(decode_png(encode_png(image, {.rgb_when_opaque = true})), image) << what;
        }
    }
}

TEST(Png, RunDeflateGivesThePixelsToZlibAndSpng) {
    // zlib's inflate (independent_decode) and libspng (decode_png) read the same pixels back from
    // the run encoder's stream: flat areas (left and up copies, runs longer than 258), noise
    // (literals), rows wider than deflate's 32 KiB window (left copies only), odd sizes.
    std::mt19937 rng(11);
    for (const auto& [w, h] :
         {std::pair{1, 1}, {6, 5}, {2, 300}, {301, 97}, {8200, 3}, {640, 360}}) {
        for (const bool translucent : {false, true}) {
            Image image(w, h, Rgba8{250, 248, 245, 255});
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const int band = (x / 16 + y / 8) % 4;
                    if (band == 1) {
                        image.set(x, y,
                                  Rgba8{static_cast<std::uint8_t>(rng()),
                                        static_cast<std::uint8_t>(rng()),
                                        static_cast<std::uint8_t>(x), 255});
                    } else if (band == 2) {
                        image.set(x, y, Rgba8{31, 119, static_cast<std::uint8_t>(y), 255});
                    }
                }
            if (translucent) image.set(w - 1, h - 1, Rgba8{1, 2, 3, 254});
            const std::string what = std::to_string(w) + "x" + std::to_string(h) +
                                     (translucent ? " translucent" : " opaque");
            for (const bool rgb : {false, true}) {
                const auto png = encode_png(image, {.rgb_when_opaque = rgb, .run_deflate = true});
                EXPECT_EQ(independent_decode(png), image) << what << " rgb " << rgb;
                EXPECT_EQ(decode_png(png), image) << what << " rgb " << rgb;
                EXPECT_EQ(png, encode_png(image, {.rgb_when_opaque = rgb, .run_deflate = true}))
                    << "deterministic";
            }
        }
    }
}

TEST(Png, RunDeflateStoresAFlatImageInAFewBytes) {
    // a 1920 x 1080 flat frame is almost all copies of 258 bytes, 13 bits each (length symbol
    // 285: 8 bits, distance 3: 5 bits): its 6 221 880 bytes of rows in 24 116 x 13 bits = 39.2 KB
    // and a few copies of the row above at row ends
    const Image flat(1920, 1080, Rgba8{255, 255, 255, 255});
    const auto png = encode_png(flat, {.rgb_when_opaque = true, .run_deflate = true});
    EXPECT_GT(png.size(), 39189u);
    EXPECT_LT(png.size(), 42000u);
    EXPECT_EQ(independent_decode(png), flat);
}

TEST(Png, EmptyImageIsRejected) { EXPECT_THROW(encode_png(Image{}), InvalidInput); }

TEST(Png, WriteCreatesMissingFoldersAndReadsBack) {
    const fs::path dir = scratch_dir("folders");
    const fs::path path = dir / "x" / "y" / "figure.png";
    write_png(path, asymmetric_6x5());
    EXPECT_EQ(read_png(path), asymmetric_6x5());
    EXPECT_EQ(std::distance(fs::directory_iterator(path.parent_path()), fs::directory_iterator{}),
              1)
        << "no temporary file left beside the PNG";
    fs::remove_all(dir);
}

UnreadableImage::Reason reason_of(const fs::path& path, std::string* message = nullptr) {
    try {
        read_png(path);
    } catch (const UnreadableImage& e) {
        if (message) *message = e.what();
        EXPECT_EQ(e.exit_code(), 3);
        return e.reason();
    }
    ADD_FAILURE() << "read_png(" << path << ") did not throw";
    return UnreadableImage::Reason::corrupt;
}

TEST(Png, MissingFileThrowsUnreadableNamingIt) {
    std::string message;
    EXPECT_EQ(reason_of("/nonexistent/phasespace/none.png", &message),
              UnreadableImage::Reason::missing);
    EXPECT_NE(message.find("/nonexistent/phasespace/none.png"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(Png, DirectoryIsNotReadable) {
    EXPECT_EQ(reason_of(fs::temp_directory_path()), UnreadableImage::Reason::missing);
}

TEST(Png, NotAPngThrowsNotPng) {
    const fs::path dir = scratch_dir("notpng");
    const std::string text = "P6 6 5 255 this is not a PNG";
    spit(dir / "fake.png", std::as_bytes(std::span(text)));
    std::string message;
    EXPECT_EQ(reason_of(dir / "fake.png", &message), UnreadableImage::Reason::not_png);
    EXPECT_NE(message.find("fake.png"), std::string::npos) << message;
    spit(dir / "empty.png", {});
    EXPECT_EQ(reason_of(dir / "empty.png"), UnreadableImage::Reason::not_png);
    fs::remove_all(dir);
}

TEST(Png, TruncatedFileThrowsTruncatedAtEveryCut) {
    const fs::path dir = scratch_dir("truncated");
    const auto png = encode_png(asymmetric_6x5());
    for (std::size_t cut :
         {std::size_t{8}, std::size_t{20}, std::size_t{33}, png.size() / 2, png.size() - 1}) {
        spit(dir / "cut.png", std::span(png).first(cut));
        std::string message;
        EXPECT_EQ(reason_of(dir / "cut.png", &message), UnreadableImage::Reason::truncated) << cut;
        EXPECT_NE(message.find("cut.png"), std::string::npos) << message;
    }
    fs::remove_all(dir);
}

TEST(Png, CorruptDataThrowsCorrupt) {
    auto png = encode_png(asymmetric_6x5());
    png[45] ^= std::byte{0x5a};  // inside IDAT: the CRC no longer matches
    try {
        decode_png(png, "flipped.png");
        ADD_FAILURE() << "no throw";
    } catch (const UnreadableImage& e) {
        EXPECT_EQ(e.reason(), UnreadableImage::Reason::corrupt);
        EXPECT_NE(std::string(e.what()).find("flipped.png"), std::string::npos);
    }
}

TEST(Png, DecodesGreyPaletteAnd16BitFiles) {
    // Tiny reference files built by hand: 2x1 grey 8-bit, 2x1 palette, 1x1 RGBA 16-bit.
    const auto chunk = [](std::vector<unsigned char>& out, const char* type,
                          std::vector<unsigned char> data) {
        const std::uint32_t n = static_cast<std::uint32_t>(data.size());
        for (int s : {24, 16, 8, 0}) out.push_back(static_cast<unsigned char>(n >> s));
        std::vector<unsigned char> body(type, type + 4);
        body.insert(body.end(), data.begin(), data.end());
        out.insert(out.end(), body.begin(), body.end());
        const uLong crc = crc32(0, body.data(), static_cast<uInt>(body.size()));
        for (int s : {24, 16, 8, 0}) out.push_back(static_cast<unsigned char>(crc >> s));
    };
    const auto make = [&](int w, int h, int depth, int type, std::vector<unsigned char> raw,
                          std::vector<unsigned char> plte) {
        std::vector<unsigned char> out = {137, 80, 78, 71, 13, 10, 26, 10};
        chunk(out, "IHDR",
              {0, 0, 0, static_cast<unsigned char>(w), 0, 0, 0, static_cast<unsigned char>(h),
               static_cast<unsigned char>(depth), static_cast<unsigned char>(type), 0, 0, 0});
        if (!plte.empty()) chunk(out, "PLTE", plte);
        std::vector<unsigned char> z(compressBound(raw.size()));
        uLongf zn = z.size();
        compress(z.data(), &zn, raw.data(), raw.size());
        z.resize(zn);
        chunk(out, "IDAT", z);
        chunk(out, "IEND", {});
        std::vector<std::byte> bytes(out.size());
        std::memcpy(bytes.data(), out.data(), out.size());
        return bytes;
    };
    const Image grey = decode_png(make(2, 1, 8, 0, {0, 17, 230}, {}));
    EXPECT_EQ(grey.get(0, 0), (Rgba8{17, 17, 17, 255}));
    EXPECT_EQ(grey.get(1, 0), (Rgba8{230, 230, 230, 255}));
    const Image grey_alpha = decode_png(make(1, 1, 8, 4, {0, 90, 40}, {}));
    EXPECT_EQ(grey_alpha.get(0, 0), (Rgba8{90, 90, 90, 40}));
    const Image palette = decode_png(make(2, 1, 8, 3, {0, 1, 0}, {10, 20, 30, 200, 100, 50}));
    EXPECT_EQ(palette.get(0, 0), (Rgba8{200, 100, 50, 255}));
    EXPECT_EQ(palette.get(1, 0), (Rgba8{10, 20, 30, 255}));
    const Image deep =
        decode_png(make(1, 1, 16, 6, {0, 0xff, 0xff, 0x80, 0x00, 0x00, 0x10, 0x7f, 0xff}, {}));
    EXPECT_EQ(deep.get(0, 0), (Rgba8{255, 128, 0, 127}));
}

TEST(Png, WriteToFullDiskThrowsNamingThePath) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "/dev/full is not available";
    Image image(64, 64, Rgba8{1, 2, 3, 4});
    try {
        write_png("/dev/full", image);
        ADD_FAILURE() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    }
}

TEST(Png, UnwritableFolderThrowsAndLeavesNothing) {
    if (::geteuid() == 0) {
        // root ignores permission bits; /proc refuses new files even to root.
        try {
            write_png("/proc/phasespace_figure.png", asymmetric_6x5());
            ADD_FAILURE() << "no throw";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("/proc/phasespace_figure.png"), std::string::npos)
                << e.what();
        }
        return;
    }
    const fs::path dir = scratch_dir("readonly");
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    try {
        write_png(dir / "figure.png", asymmetric_6x5());
        ADD_FAILURE() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("figure.png"), std::string::npos) << e.what();
    }
    fs::permissions(dir, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST(Png, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
    const fs::path dir = scratch_dir("keep");
    write_png(dir / "figure.png", asymmetric_6x5());
    const auto before = slurp(dir / "figure.png");
    EXPECT_THROW(write_png(dir / "figure.png", Image{}), InvalidInput);
    EXPECT_EQ(slurp(dir / "figure.png"), before);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace phasespace::io

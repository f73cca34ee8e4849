#include "io/gif.h"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <unordered_map>

#include "core/error.h"

namespace phasespace::io {
namespace {

std::uint32_t rgb_at(const std::uint8_t* p) {
    return (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
}

int squared_distance(std::uint32_t a, std::uint32_t b) {
    const int dr = static_cast<int>((a >> 16) & 255) - static_cast<int>((b >> 16) & 255);
    const int dg = static_cast<int>((a >> 8) & 255) - static_cast<int>((b >> 8) & 255);
    const int db = static_cast<int>(a & 255) - static_cast<int>(b & 255);
    return dr * dr + dg * dg + db * db;
}

}  // namespace

int gif_delay(std::int64_t k, double fps) {
    const auto elapsed = [fps](std::int64_t n) {
        return static_cast<std::int64_t>(std::floor(static_cast<double>(n) * 100 / fps + 1e-9));
    };
    return static_cast<int>(elapsed(k + 1) - elapsed(k));
}

std::vector<std::uint32_t> gif_palette(std::vector<std::pair<std::uint32_t, std::uint32_t>> counts,
                                       std::size_t max_colors) {
    if (counts.size() > max_colors) {
        std::sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) {
            return a.second != b.second ? a.second > b.second : a.first < b.first;
        });
        counts.resize(max_colors);
    }
    std::vector<std::uint32_t> out;
    out.reserve(counts.size());
    for (const auto& [c, n] : counts) out.push_back(c);
    std::sort(out.begin(), out.end());
    return out;
}

struct GifWriter::State {
    AtomicFile file;
    GifFileType* gif = nullptr;
    int width = 0, height = 0;
    GifOptions options;
    std::vector<std::uint8_t> previous;  ///< the last frame's RGBA
    std::string write_error;             ///< set by the output callback
    std::vector<GifByteType> row;

    explicit State(std::filesystem::path destination) : file(std::move(destination)) {}

    [[noreturn]] void fail(const std::string& what, int code) const {
        std::string msg = file.destination().string() + ": cannot write the GIF (" + what;
        if (code != 0) msg += std::string(": ") + GifErrorString(code);
        if (!write_error.empty()) msg += ": " + write_error;
        throw Error(msg + ")");
    }
    void check(int result, const char* what) const {
        if (result == GIF_ERROR) fail(what, gif ? gif->Error : 0);
    }
};

GifWriter::GifWriter(std::filesystem::path destination, int width, int height, GifOptions options)
    : state_(std::make_unique<State>(std::move(destination))) {
    State& s = *state_;
    s.width = width, s.height = height, s.options = options;
    int error = 0;
    s.gif = EGifOpen(
        &s,
        [](GifFileType* gif, const GifByteType* bytes, int n) -> int {
            auto* st = static_cast<State*>(gif->UserData);
            try {
                st->file.write(std::span(reinterpret_cast<const std::byte*>(bytes),
                                         static_cast<std::size_t>(n)));
                return n;
            } catch (const std::exception& e) {
                st->write_error = e.what();
                return 0;
            }
        },
        &error);
    if (!s.gif) s.fail("opening the encoder", error);
    EGifSetGifVersion(s.gif, true);
    s.check(EGifPutScreenDesc(s.gif, width, height, 8, 0, nullptr), "writing the screen");
    if (options.loop >= 0) {
        s.check(EGifPutExtensionLeader(s.gif, APPLICATION_EXT_FUNC_CODE), "writing the loop");
        s.check(EGifPutExtensionBlock(s.gif, 11, "NETSCAPE2.0"), "writing the loop");
        const unsigned char loop[3] = {1, static_cast<unsigned char>(options.loop & 0xff),
                                       static_cast<unsigned char>((options.loop >> 8) & 0xff)};
        s.check(EGifPutExtensionBlock(s.gif, 3, loop), "writing the loop");
        s.check(EGifPutExtensionTrailer(s.gif), "writing the loop");
    }
}

GifWriter::~GifWriter() {
    if (state_ && state_->gif) {
        int error = 0;
        EGifCloseFile(state_->gif, &error);  // the uncommitted file is removed with `file`
    }
}

void GifWriter::add_frame(const Image& frame) {
    State& s = *state_;
    if (frame.width() != s.width || frame.height() != s.height) {
        throw Error(s.file.destination().string() + ": frame " + std::to_string(frames_ + 1) +
                    " is " + std::to_string(frame.width()) + "x" + std::to_string(frame.height()) +
                    ", not " + std::to_string(s.width) + "x" + std::to_string(s.height));
    }
    const std::uint8_t* px = frame.bytes().data();
    const auto at = [&](int x, int y) {
        return (static_cast<std::size_t>(y) * static_cast<std::size_t>(s.width) +
                static_cast<std::size_t>(x)) *
               4;
    };
    const bool first = s.previous.empty();
    const auto changed = [&](std::size_t i) {
        return first || std::memcmp(px + i, s.previous.data() + i, 3) != 0;
    };
    // the bounding rectangle of the changed pixels
    int x0 = s.width, y0 = s.height, x1 = -1, y1 = -1;
    if (first) {
        x0 = 0, y0 = 0, x1 = s.width - 1, y1 = s.height - 1;
    } else {
        for (int y = 0; y < s.height; ++y) {
            const std::uint8_t* a = px + at(0, y);
            const std::uint8_t* b = s.previous.data() + at(0, y);
            if (std::memcmp(a, b, static_cast<std::size_t>(s.width) * 4) == 0) continue;
            y0 = std::min(y0, y), y1 = y;
            for (int x = 0; x < s.width; ++x) {
                if (std::memcmp(a + 4 * x, b + 4 * x, 3) != 0) {
                    x0 = std::min(x0, x);
                    break;
                }
            }
            for (int x = s.width - 1; x >= 0; --x) {
                if (std::memcmp(a + 4 * x, b + 4 * x, 3) != 0) {
                    x1 = std::max(x1, x);
                    break;
                }
            }
        }
        if (x1 < 0) x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // nothing changed: one transparent pixel
    }
    // the rectangle's colours
    std::unordered_map<std::uint32_t, std::uint32_t> count;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x)
            if (changed(at(x, y))) ++count[rgb_at(px + at(x, y))];
    const std::size_t max_colors = first ? 256 : 255;
    std::vector<std::uint32_t> palette = gif_palette({count.begin(), count.end()}, max_colors);
    std::unordered_map<std::uint32_t, int> index;
    for (std::size_t i = 0; i < palette.size(); ++i) index[palette[i]] = static_cast<int>(i);
    for (const auto& [c, n] : count) {
        if (index.count(c)) continue;
        int best = 0;
        for (std::size_t i = 1; i < palette.size(); ++i)
            if (squared_distance(c, palette[i]) < squared_distance(c, palette[best]))
                best = static_cast<int>(i);
        index[c] = best;
    }
    const int transparent = first ? NO_TRANSPARENT_COLOR : static_cast<int>(palette.size());
    const std::size_t entries = palette.size() + (first ? 0 : 1);
    int bits = 1;
    while ((std::size_t{1} << bits) < entries) ++bits;
    ColorMapObject* map = GifMakeMapObject(1 << bits, nullptr);
    if (!map) throw Error(s.file.destination().string() + ": out of memory for a GIF palette");
    for (int i = 0; i < (1 << bits); ++i) {
        const std::uint32_t c = static_cast<std::size_t>(i) < palette.size() ? palette[i] : 0;
        map->Colors[i] = {static_cast<GifByteType>(c >> 16), static_cast<GifByteType>(c >> 8),
                          static_cast<GifByteType>(c)};
    }
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = gif_delay(frames_, s.options.fps);
    gcb.TransparentColor = transparent;
    GifByteType ext[4];
    const std::size_t ext_len = EGifGCBToExtension(&gcb, ext);
    int result = EGifPutExtension(s.gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(ext_len), ext);
    if (result != GIF_ERROR) {
        result = EGifPutImageDesc(s.gif, x0, y0, x1 - x0 + 1, y1 - y0 + 1, false, map);
    }
    GifFreeMapObject(map);
    s.check(result, "writing a frame");
    s.row.resize(static_cast<std::size_t>(x1 - x0 + 1));
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            const std::size_t i = at(x, y);
            s.row[static_cast<std::size_t>(x - x0)] =
                static_cast<GifByteType>(changed(i) ? index[rgb_at(px + i)] : transparent);
        }
        s.check(EGifPutLine(s.gif, s.row.data(), static_cast<int>(s.row.size())),
                "writing a frame");
    }
    s.previous.assign(px, px + frame.bytes().size());
    ++frames_;
}

void GifWriter::finish() {
    State& s = *state_;
    int error = 0;
    const int result = EGifCloseFile(s.gif, &error);
    s.gif = nullptr;
    if (result == GIF_ERROR) s.fail("closing", error);
    s.file.commit();
}

}  // namespace phasespace::io

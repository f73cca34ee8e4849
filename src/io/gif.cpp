#include "io/gif.h"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/limits.h"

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

namespace {

/// Colour -> value, open addressing; reused from frame to frame (clear() keeps the storage).
class ColorTable {
  public:
    void clear(std::size_t expected) {
        std::size_t cap = 1024;
        while (cap < expected * 2) cap *= 2;
        if (keys_.size() != cap)
            keys_.assign(cap, kEmpty), values_.assign(cap, 0);
        else
            std::fill(keys_.begin(), keys_.end(), kEmpty);
        used_.clear();
    }
    /// The value slot of colour c (0 when new).
    std::uint32_t& operator[](std::uint32_t c) {
        if (used_.size() * 2 >= keys_.size()) grow();
        std::size_t i = slot(c);
        if (keys_[i] == kEmpty) keys_[i] = c, values_[i] = 0, used_.push_back(c);
        return values_[i];
    }
    std::uint32_t at(std::uint32_t c) const { return values_[slot(c)]; }
    const std::vector<std::uint32_t>& colors() const { return used_; }

  private:
    static constexpr std::uint32_t kEmpty = 0xffffffffu;  // no 24-bit colour
    std::size_t slot(std::uint32_t c) const {
        const std::size_t mask = keys_.size() - 1;
        std::size_t i = (c * 2654435761u) & mask;
        while (keys_[i] != kEmpty && keys_[i] != c) i = (i + 1) & mask;
        return i;
    }
    void grow() {
        std::vector<std::uint32_t> colors = used_, values;
        for (std::uint32_t c : colors) values.push_back(at(c));
        keys_.assign(keys_.size() * 2, kEmpty), values_.assign(keys_.size(), 0), used_.clear();
        for (std::size_t j = 0; j < colors.size(); ++j) (*this)[colors[j]] = values[j];
    }
    std::vector<std::uint32_t> keys_{std::vector<std::uint32_t>(1024, kEmpty)};
    std::vector<std::uint32_t> values_ = std::vector<std::uint32_t>(1024, 0);
    std::vector<std::uint32_t> used_;
};

}  // namespace

struct GifWriter::Frame {
    ColorTable table;
};

struct GifWriter::State {
    AtomicFile file;
    GifFileType* gif = nullptr;
    int width = 0, height = 0;
    GifOptions options;
    std::vector<std::uint8_t> previous;  ///< the last frame's RGBA
    std::string write_error;             ///< set by the output callback
    std::vector<GifByteType> row;
    bool alpha = false;            ///< the GIF has transparent pixels (from its first frame)
    std::unique_ptr<Frame> frame;  ///< scratch of add_frame

    explicit State(std::filesystem::path destination) : file(std::move(destination)) {}

    [[noreturn]] void fail(const std::string& what, int code) const {
        std::string msg = file.destination().string() + ": cannot write the GIF (" + what;
        if (code != 0) msg += std::string(": ") + GifErrorString(code);
        if (!write_error.empty()) msg += ": " + write_error;
        throw WriteError(msg + ")");
    }
    void check(int result, const char* what) const {
        if (result == GIF_ERROR) fail(what, gif ? gif->Error : 0);
    }
    /// The Graphics Control Extension (disposal, delay in 1/100 s, transparent index) and the
    /// image descriptor of a frame's rectangle with its local colour map, which is freed.
    void put_frame_header(int delay, int transparent, int x, int y, int w, int h,
                          ColorMapObject* map) {
        GraphicsControlBlock gcb{};
        gcb.DisposalMode = alpha ? DISPOSE_BACKGROUND : DISPOSE_DO_NOT;
        gcb.UserInputFlag = false;
        gcb.DelayTime = delay;
        gcb.TransparentColor = transparent;
        GifByteType ext[4];
        const std::size_t ext_len = EGifGCBToExtension(&gcb, ext);
        int result = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(ext_len), ext);
        if (result != GIF_ERROR) result = EGifPutImageDesc(gif, x, y, w, h, false, map);
        GifFreeMapObject(map);
        check(result, "writing a frame");
    }
};

GifWriter::GifWriter(std::filesystem::path destination, int width, int height, GifOptions options)
    : state_(std::make_unique<State>(std::move(destination))) {
    State& s = *state_;
    if (width < 1 || height < 1 || width > limits::kMaxGifSide || height > limits::kMaxGifSide) {
        throw InvalidInput("a GIF of " + std::to_string(width) + " x " + std::to_string(height) +
                           " px: each side must be 1 ... 65535 px");
    }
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

namespace {

/// Which pixels of a frame go out: `changed` ones (all in the first frame and with
/// transparency, else those whose RGB differs from the previous frame's) that are not `clear`
/// (transparent, in a GIF with transparency).
struct FramePixels {
    const std::uint8_t* px;
    const std::uint8_t* previous;
    std::size_t row_bytes;
    bool first, alpha;

    std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y) * row_bytes + static_cast<std::size_t>(x) * 4;
    }
    bool clear(std::size_t i) const { return alpha && px[i + 3] < 128; }
    // Opaque GIFs send what changed since the last frame, the rest transparent (kept). With
    // transparency each frame is disposed to the (transparent) background after it is shown,
    // so the next sends all its opaque pixels.
    bool changed(std::size_t i) const {
        return first || alpha || std::memcmp(px + i, previous + i, 3) != 0;
    }
    bool sent(std::size_t i) const { return changed(i) && !clear(i); }
};

/// The rectangle [x0, x1] x [y0, y1] a frame sends: all of the first opaque frame, else the
/// bounding box of its changed (with transparency: opaque) pixels, else one pixel.
struct Rect {
    int x0, y0, x1, y1;
};

Rect frame_rect(const FramePixels& f, int width, int height) {
    if (f.first && !f.alpha) return {0, 0, width - 1, height - 1};
    Rect r{width, height, -1, -1};
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* a = f.px + f.at(0, y);
        if (!f.alpha && std::memcmp(a, f.previous + f.at(0, y), f.row_bytes) == 0) continue;
        const auto interesting = [&](int x) {
            const std::size_t i = f.at(x, y);
            return f.alpha ? !f.clear(i) : std::memcmp(f.px + i, f.previous + i, 3) != 0;
        };
        int left = 0;
        while (left < width && !interesting(left)) ++left;
        if (left == width) continue;
        int right = width - 1;
        while (!interesting(right)) --right;
        r.y0 = std::min(r.y0, y), r.y1 = y;
        r.x0 = std::min(r.x0, left), r.x1 = std::max(r.x1, right);
    }
    if (r.x1 < 0) r = {0, 0, 0, 0};  // nothing to send: one transparent pixel
    return r;
}

/// Counts the colours the rectangle sends into `table`.
void count_colors(const FramePixels& f, Rect r, ColorTable& table) {
    table.clear(1024);
    for (int y = r.y0; y <= r.y1; ++y) {
        std::uint32_t last = 0xffffffffu;
        std::uint32_t* count = nullptr;
        for (int x = r.x0; x <= r.x1; ++x) {
            const std::size_t i = f.at(x, y);
            if (!f.sent(i)) continue;
            const std::uint32_t c = rgb_at(f.px + i);
            if (c != last) count = &table[c], last = c;
            ++*count;
        }
    }
}

/// The palette of the counted colours; each colour's value in `table` becomes its index: its
/// own, else the nearest palette colour's.
std::vector<std::uint32_t> index_colors(ColorTable& table, std::size_t max_colors) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> counts;
    counts.reserve(table.colors().size());
    for (std::uint32_t c : table.colors()) counts.emplace_back(c, table.at(c));
    std::vector<std::uint32_t> palette = gif_palette(std::move(counts), max_colors);
    for (std::uint32_t c : table.colors()) table[c] = 0xffffffffu;
    for (std::size_t i = 0; i < palette.size(); ++i)
        table[palette[i]] = static_cast<std::uint32_t>(i);
    for (std::uint32_t c : table.colors()) {
        if (table.at(c) != 0xffffffffu) continue;
        std::size_t best = 0;
        for (std::size_t i = 1; i < palette.size(); ++i)
            if (squared_distance(c, palette[i]) < squared_distance(c, palette[best])) best = i;
        table[c] = static_cast<std::uint32_t>(best);
    }
    return palette;
}

/// A giflib colour map of `palette` padded to a power of two with room for `extra` entries;
/// nullptr when out of memory. The caller frees it (GifFreeMapObject).
ColorMapObject* color_map(const std::vector<std::uint32_t>& palette, std::size_t extra) {
    const std::size_t entries = palette.size() + extra;
    int bits = 1;
    while ((std::size_t{1} << bits) < entries) ++bits;
    ColorMapObject* map = GifMakeMapObject(1 << bits, nullptr);
    if (!map) return nullptr;
    for (int i = 0; i < (1 << bits); ++i) {
        const std::uint32_t c = static_cast<std::size_t>(i) < palette.size() ? palette[i] : 0;
        map->Colors[i] = {static_cast<GifByteType>(c >> 16), static_cast<GifByteType>(c >> 8),
                          static_cast<GifByteType>(c)};
    }
    return map;
}

}  // namespace

void GifWriter::add_frame(const Image& frame) {
    State& s = *state_;
    if (frame.width() != s.width || frame.height() != s.height) {
        throw Error(s.file.destination().string() + ": frame " + std::to_string(frames_ + 1) +
                    " is " + std::to_string(frame.width()) + "x" + std::to_string(frame.height()) +
                    ", not " + std::to_string(s.width) + "x" + std::to_string(s.height));
    }
    const std::uint8_t* px = frame.bytes().data();
    const bool first = s.previous.empty();
    if (first) {
        // a transparent first frame makes the whole GIF one with transparency
        for (std::size_t i = 3; i < frame.bytes().size() && !s.alpha; i += 4) s.alpha = px[i] < 128;
    }
    const FramePixels f{px, s.previous.data(), static_cast<std::size_t>(s.width) * 4, first,
                        s.alpha};
    const Rect r = frame_rect(f, s.width, s.height);
    if (!s.frame) s.frame = std::make_unique<Frame>();
    ColorTable& table = s.frame->table;
    count_colors(f, r, table);
    const bool transparency = !first || s.alpha;
    const std::vector<std::uint32_t> palette = index_colors(table, transparency ? 255 : 256);
    const int transparent = transparency ? static_cast<int>(palette.size()) : NO_TRANSPARENT_COLOR;
    ColorMapObject* map = color_map(palette, transparency ? 1 : 0);
    if (!map) throw Error(s.file.destination().string() + ": out of memory for a GIF palette");
    s.put_frame_header(gif_delay(frames_, s.options.fps), transparent, r.x0, r.y0, r.x1 - r.x0 + 1,
                       r.y1 - r.y0 + 1, map);
    s.row.resize(static_cast<std::size_t>(r.x1 - r.x0 + 1));
    for (int y = r.y0; y <= r.y1; ++y) {
        std::uint32_t last = 0xffffffffu;
        GifByteType index = 0;
        for (int x = r.x0; x <= r.x1; ++x) {
            const std::size_t i = f.at(x, y);
            GifByteType out = static_cast<GifByteType>(transparent);
            if (f.sent(i)) {
                const std::uint32_t c = rgb_at(px + i);
                if (c != last) index = static_cast<GifByteType>(table.at(c)), last = c;
                out = index;
            }
            s.row[static_cast<std::size_t>(x - r.x0)] = out;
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

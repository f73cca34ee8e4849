#include "io/gif_read.h"

#include <gif_lib.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

#include "core/bounded_read.h"
#include "io/png.h"

namespace phasespace::io {

namespace {

using Reason = UnreadableImage::Reason;

struct GifCloser {
    void operator()(GifFileType* f) const {
        int error = 0;
        DGifCloseFile(f, &error);
    }
};

struct Reader {
    std::span<const std::byte> bytes;
    std::size_t at = 0;
};

int read_bytes(GifFileType* gif, GifByteType* out, int n) {
    auto* r = static_cast<Reader*>(gif->UserData);
    const std::size_t k =
        std::min<std::size_t>(std::size_t(std::max(n, 0)), r->bytes.size() - r->at);
    std::memcpy(out, r->bytes.data() + r->at, k);
    r->at += k;
    return int(k);
}

}  // namespace

bool is_gif(std::span<const std::byte> head) {
    return head.size() >= 6 && (std::memcmp(head.data(), "GIF87a", 6) == 0 ||
                                std::memcmp(head.data(), "GIF89a", 6) == 0);
}

std::vector<std::byte> read_gif_bytes(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw UnreadableImage(Reason::missing, name + ": cannot read the GIF (no such file)");
    }
    BoundedRead how;
    how.what = "GIF";
    how.cap = std::size_t{256} << 20;
    std::string bytes;
    try {
        bytes = read_bounded(path, how);
    } catch (const InputError& e) {
        throw UnreadableImage(Reason::missing, name + ": cannot read the GIF (" + e.reason() + ")");
    }
    const auto* data = reinterpret_cast<const std::byte*>(bytes.data());
    return std::vector<std::byte>(data, data + bytes.size());
}

GifAnimation read_gif(const std::filesystem::path& path) {
    return decode_gif(read_gif_bytes(path), path.string());
}

GifAnimation decode_gif(std::span<const std::byte> bytes, const std::string& name) {
    int error = 0;
    Reader reader{bytes, 0};
    std::unique_ptr<GifFileType, GifCloser> gif(DGifOpen(&reader, read_bytes, &error));
    if (!gif) {
        throw UnreadableImage(error == D_GIF_ERR_NOT_GIF_FILE ? Reason::not_png : Reason::corrupt,
                              name + ": not a GIF (" + GifErrorString(error) + ")");
    }
    if (DGifSlurp(gif.get()) != GIF_OK) {
        throw UnreadableImage(Reason::truncated, name + ": truncated or corrupt GIF (" +
                                                     GifErrorString(gif->Error) + ")");
    }
    GifAnimation out;
    out.width = gif->SWidth, out.height = gif->SHeight;
    const std::int64_t pixels = std::int64_t{out.width} * out.height * gif->ImageCount;
    if (out.width <= 0 || out.height <= 0 || gif->ImageCount <= 0) {
        throw UnreadableImage(Reason::corrupt, name + ": a GIF without frames");
    }
    if (pixels > (std::int64_t{1} << 28)) {
        throw UnreadableImage(Reason::corrupt, name + ": " + std::to_string(gif->ImageCount) +
                                                   " frames of " + std::to_string(out.width) + "x" +
                                                   std::to_string(out.height) +
                                                   " are over 2^28 pixels");
    }
    Image canvas(out.width, out.height, Rgba8{0, 0, 0, 0});
    for (int k = 0; k < gif->ImageCount; ++k) {
        const SavedImage& frame = gif->SavedImages[k];
        GraphicsControlBlock gcb{DISPOSAL_UNSPECIFIED, false, 0, NO_TRANSPARENT_COLOR};
        DGifSavedExtensionToGCB(gif.get(), k, &gcb);
        const ColorMapObject* map =
            frame.ImageDesc.ColorMap ? frame.ImageDesc.ColorMap : gif->SColorMap;
        if (!map) throw UnreadableImage(Reason::corrupt, name + ": a frame without a palette");
        const Image before = gcb.DisposalMode == DISPOSE_PREVIOUS ? canvas : Image();
        const GifImageDesc& d = frame.ImageDesc;
        for (int y = 0; y < d.Height; ++y) {
            const int sy = d.Top + y;
            if (sy < 0 || sy >= out.height) continue;
            for (int x = 0; x < d.Width; ++x) {
                const int sx = d.Left + x;
                if (sx < 0 || sx >= out.width) continue;
                const int index = frame.RasterBits[std::size_t(y) * d.Width + x];
                if (index == gcb.TransparentColor || index >= map->ColorCount) continue;
                const GifColorType& c = map->Colors[index];
                canvas.set(sx, sy, {c.Red, c.Green, c.Blue, 255});
            }
        }
        out.frames.push_back(canvas);
        out.delays.push_back(gcb.DelayTime);
        if (gcb.DisposalMode == DISPOSE_BACKGROUND) {
            for (int y = std::max(0, d.Top); y < std::min(out.height, d.Top + d.Height); ++y) {
                for (int x = std::max(0, d.Left); x < std::min(out.width, d.Left + d.Width); ++x) {
                    canvas.set(x, y, {0, 0, 0, 0});
                }
            }
        } else if (gcb.DisposalMode == DISPOSE_PREVIOUS) {
            canvas = before;
        }
    }
    return out;
}

}  // namespace phasespace::io

#include "animation/yuv.h"

#include <algorithm>
#include <cstddef>

#include "core/check.h"

namespace phasespace::animation {
namespace {

/// A weight in 16.16 fixed point for values of 0 ... 255 (`scale` of the output range: 219 for
/// luma, 224 for chroma, over 255).
constexpr std::int32_t fixed(double weight, double scale) {
    const double x = weight * scale / 255.0 * 65536.0;
    return static_cast<std::int32_t>(x < 0 ? x - 0.5 : x + 0.5);
}

constexpr double kCbScale = 2 * (1 - kLumaBlue), kCrScale = 2 * (1 - kLumaRed);
constexpr std::int32_t kYr = fixed(kLumaRed, 219), kYg = fixed(kLumaGreen, 219),
                       kYb = fixed(kLumaBlue, 219);
constexpr std::int32_t kCbR = fixed(-kLumaRed / kCbScale, 224),
                       kCbG = fixed(-kLumaGreen / kCbScale, 224), kCbB = fixed(0.5, 224);
constexpr std::int32_t kCrR = fixed(0.5, 224), kCrG = fixed(-kLumaGreen / kCrScale, 224),
                       kCrB = fixed(-kLumaBlue / kCrScale, 224);

/// Y of one row of `n` RGBA pixels.
void luma_row(const std::uint8_t* rgba, std::uint8_t* y, int n) {
    for (int i = 0; i < n; ++i) {
        const std::int32_t r = rgba[4 * i], g = rgba[4 * i + 1], b = rgba[4 * i + 2];
        y[i] =
            static_cast<std::uint8_t>((kYr * r + kYg * g + kYb * b + (16 << 16) + (1 << 15)) >> 16);
    }
}

}  // namespace

namespace {

/// The samples of chroma columns [cx0, cx1) and rows [cy0, cy1) and of the luma under them
/// (padding included) into `out`, sized for `frame`.
void convert(const io::Image& frame, std::uint8_t* out, int cx0, int cy0, int cx1, int cy1) {
    const int w = frame.width(), h = frame.height();
    const int cw = (w + 1) / 2, ch = (h + 1) / 2, pw = 2 * cw, ph = 2 * ch;
    const std::size_t luma = std::size_t(pw) * ph, chroma = std::size_t(cw) * ch;
    std::uint8_t* const y_plane = out;
    std::uint8_t* const cb_plane = y_plane + luma;
    std::uint8_t* const cr_plane = cb_plane + chroma;
    const std::uint8_t* const pixels = frame.bytes().data();
    const std::size_t stride = 4 * std::size_t(w);
    const int lx0 = 2 * cx0, lx1 = std::min(2 * cx1, w);
    for (int row = 2 * cy0; row < std::min(2 * cy1, h); ++row) {
        std::uint8_t* y = y_plane + std::size_t(row) * pw;
        luma_row(pixels + row * stride + 4 * std::size_t(lx0), y + lx0, lx1 - lx0);
        if (2 * cx1 > w) y[w] = 16;  // black
    }
    if (2 * cy1 > h)
        std::fill_n(y_plane + std::size_t(h) * pw + lx0, 2 * (cx1 - cx0), std::uint8_t{16});
    // a padded row or column is black: R = G = B = 0 adds nothing to the sums
    std::vector<std::uint8_t> black;
    if (2 * cy1 > h) black.assign(stride, 0);
    const int pairs = w / 2;
    for (int cy = cy0; cy < cy1; ++cy) {
        const std::uint8_t* top = pixels + std::size_t(2 * cy) * stride;
        const std::uint8_t* bottom = 2 * cy + 1 < h ? top + stride : black.data();
        std::uint8_t* cb = cb_plane + std::size_t(cy) * cw;
        std::uint8_t* cr = cr_plane + std::size_t(cy) * cw;
        // sums of four: the weights' 16 fractional bits and two more for the mean
        const auto put = [&](int cx, std::int32_t r, std::int32_t g, std::int32_t b) {
            cb[cx] = static_cast<std::uint8_t>(
                (kCbR * r + kCbG * g + kCbB * b + (128 << 18) + (1 << 17)) >> 18);
            cr[cx] = static_cast<std::uint8_t>(
                (kCrR * r + kCrG * g + kCrB * b + (128 << 18) + (1 << 17)) >> 18);
        };
        for (int cx = cx0; cx < std::min(cx1, pairs); ++cx) {
            const std::uint8_t* t = top + 8 * cx;
            const std::uint8_t* u = bottom + 8 * cx;
            put(cx, t[0] + t[4] + u[0] + u[4], t[1] + t[5] + u[1] + u[5],
                t[2] + t[6] + u[2] + u[6]);
        }
        if (pairs < cw && cx1 > pairs) {  // an odd width: the last column and its black pad
            const std::uint8_t* t = top + 8 * pairs;
            const std::uint8_t* u = bottom + 8 * pairs;
            put(pairs, t[0] + u[0], t[1] + u[1], t[2] + u[2]);
        }
    }
}

}  // namespace

std::size_t yuv420_size(int width, int height) {
    const std::size_t cw = (width + 1) / 2, ch = (height + 1) / 2;
    return 4 * cw * ch + 2 * cw * ch;
}

void rgba_to_yuv420(const io::Image& frame, std::vector<std::uint8_t>& out) {
    out.resize(yuv420_size(frame.width(), frame.height()));
    convert(frame, out.data(), 0, 0, (frame.width() + 1) / 2, (frame.height() + 1) / 2);
}

void rgba_to_yuv420_rect(const io::Image& frame, std::vector<std::uint8_t>& out, int x0, int y0,
                         int x1, int y1) {
    PHASESPACE_CHECK(out.size() == yuv420_size(frame.width(), frame.height()));
    const int cw = (frame.width() + 1) / 2, ch = (frame.height() + 1) / 2;
    x0 = std::clamp(x0, 0, frame.width()), x1 = std::clamp(x1, 0, frame.width());
    y0 = std::clamp(y0, 0, frame.height()), y1 = std::clamp(y1, 0, frame.height());
    if (x1 <= x0 || y1 <= y0) return;
    const int cx0 = std::clamp(x0, 0, 2 * cw) / 2, cy0 = std::clamp(y0, 0, 2 * ch) / 2;
    const int cx1 = (std::clamp(x1, 0, 2 * cw) + 1) / 2, cy1 = (std::clamp(y1, 0, 2 * ch) + 1) / 2;
    if (cx1 > cx0 && cy1 > cy0) convert(frame, out.data(), cx0, cy0, cx1, cy1);
}

}  // namespace phasespace::animation

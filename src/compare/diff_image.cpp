#include "compare/diff_image.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>

namespace phasespace::compare {

namespace {

/// What storing `value` into a JavaScript Uint8Array (pixelmatch's output buffer) keeps.
std::uint8_t to_uint8(double value) {
    if (!std::isfinite(value)) return 0;
    double m = std::fmod(std::trunc(value), 256.0);
    if (m < 0) m += 256.0;
    return static_cast<std::uint8_t>(m);
}

io::Rgba8 opaque(Rgb8 c) { return {c.r, c.g, c.b, 255}; }

/// pixelmatch's drawGrayPixel: the expected pixel's luma faded towards white by `alpha`.
io::Rgba8 faded_grey(io::Rgba8 p, double alpha) {
    const double luma = p.r * 0.29889531 + p.g * 0.58662247 + p.b * 0.11448223;
    const std::uint8_t v = to_uint8(255 + (luma - 255) * alpha * p.a / 255);
    return {v, v, v, 255};
}

io::Rgba8 hot(int v) {
    const auto ramp = [](int t) { return static_cast<std::uint8_t>(std::clamp(t, 0, 255)); };
    return {ramp(3 * v), ramp(3 * v - 255), ramp(3 * v - 510), 255};
}

io::Image overlay(const io::Image& expected, std::span<const PixelClass> classes,
                  const DiffImageParams& params) {
    const int width = expected.width(), height = expected.height();
    io::Image out(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            io::Rgba8 c;
            switch (classes[i]) {
                case PixelClass::same:
                case PixelClass::similar:
                    c = faded_grey(expected.get(x, y), params.alpha);
                    break;
                case PixelClass::antialiased:
                    c = opaque(params.aa_color);
                    break;
                case PixelClass::different:
                    c = opaque(params.diff_color);
                    break;
                case PixelClass::different_darker:
                    c = opaque(params.diff_color_alt.value_or(params.diff_color));
                    break;
                case PixelClass::ignored:
                    c = opaque(hatch_at(x, y));
                    break;
            }
            out.set(x, y, c);
        }
    }
    return out;
}

io::Image heat(const io::Image& expected, const io::Image& actual,
               std::span<const PixelClass> classes, int gain) {
    const int width = expected.width(), height = expected.height();
    io::Image out(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            if (classes[i] == PixelClass::ignored) {
                out.set(x, y, opaque(hatch_at(x, y)));
                continue;
            }
            const io::Rgba8 a = expected.get(x, y), b = actual.get(x, y);
            const int d = std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b),
                                    std::abs(a.a - b.a)});
            out.set(x, y, hot(std::min(255, d * gain)));
        }
    }
    return out;
}

void paste(io::Image& into, const io::Image& from, int x0) {
    for (int y = 0; y < from.height(); ++y) {
        for (int x = 0; x < from.width(); ++x) into.set(x0 + x, y, from.get(x, y));
    }
}

}  // namespace

Rgb8 hatch_at(int x, int y) {
    return ((x + y) / 4) % 2 == 0 ? Rgb8{150, 150, 150} : Rgb8{215, 215, 215};
}

io::Image make_diff_image(const io::Image& expected, const io::Image& actual,
                          std::span<const PixelClass> classes, const DiffImageParams& params) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    assert(classes.size() == std::size_t(expected.width()) * std::size_t(expected.height()));
    switch (params.mode) {
        case DiffMode::overlay:
            return overlay(expected, classes, params);
        case DiffMode::heat:
            return heat(expected, actual, classes, params.heat_gain);
        case DiffMode::side: {
            const int w = expected.width();
            io::Image out(3 * w, expected.height());
            paste(out, expected, 0);
            paste(out, actual, w);
            paste(out, overlay(expected, classes, params), 2 * w);
            return out;
        }
    }
    return {};
}

}  // namespace phasespace::compare

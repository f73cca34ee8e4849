#include "compare/pixel_diff.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include "core/parallel.h"

namespace phasespace::compare {

namespace {

std::uint32_t word(const std::uint8_t* p) {
    std::uint32_t w;
    std::memcpy(&w, p, 4);
    return w;
}

/// JavaScript's `(value | 0)` for a finite double: truncate, then wrap to int32.
std::int32_t to_int32(double value) {
    const auto t = static_cast<std::int64_t>(value);
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(t));
}

struct Background {
    double r = 255, g = 255, b = 255;
};

Background background_at(std::size_t offset, AlphaBackground background) {
    if (background == AlphaBackground::white) return {};
    const double k = static_cast<double>(offset);
    return {48.0 + 159.0 * static_cast<double>(static_cast<std::int64_t>(offset % 2)),
            48.0 + 159.0 * static_cast<double>(to_int32(k / 1.618033988749895) % 2),
            48.0 + 159.0 * static_cast<double>(to_int32(k / 2.618033988749895) % 2)};
}

struct Rgb {
    double r, g, b;
};

/// The colour difference p1 - p2, blended against the background when either is not opaque.
Rgb channel_delta(const std::uint8_t* p1, const std::uint8_t* p2, std::size_t offset,
                  AlphaBackground background) {
    const int r1 = p1[0], g1 = p1[1], b1 = p1[2], a1 = p1[3];
    const int r2 = p2[0], g2 = p2[1], b2 = p2[2], a2 = p2[3];
    if (a1 == 255 && a2 == 255) return {double(r1 - r2), double(g1 - g2), double(b1 - b2)};
    const Background bg = background_at(offset, background);
    const int da = a1 - a2;
    // Every term is an integer below 2^53, so the sums are exact as in JavaScript.
    return {(double(r1 * a1 - r2 * a2) - bg.r * da) / 255,
            (double(g1 * a1 - g2 * a2) - bg.g * da) / 255,
            (double(b1 * a1 - b2 * a2) - bg.b * da) / 255};
}

double luma_of(const Rgb& d) { return d.r * 0.29889531 + d.g * 0.58662247 + d.b * 0.11448223; }

/// pixelmatch's brightnessDelta: the Y part of the YIQ difference, 0 for identical pixels.
double brightness_delta(const std::uint8_t* p1, const std::uint8_t* p2, std::size_t offset,
                        AlphaBackground background) {
    if (word(p1) == word(p2)) return 0;
    return luma_of(channel_delta(p1, p2, offset, background));
}

bool has_many_siblings(const std::uint8_t* img, int x1, int y1, int width, int height) {
    const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
    const int x2 = std::min(x1 + 1, width - 1), y2 = std::min(y1 + 1, height - 1);
    const auto at = [&](int x, int y) {
        return word(img + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                              4);
    };
    const std::uint32_t value = at(x1, y1);
    int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
    for (int x = x0; x <= x2; ++x) {
        for (int y = y0; y <= y2; ++y) {
            if (x == x1 && y == y1) continue;
            zeroes += value == at(x, y);
            if (zeroes > 2) return true;
        }
    }
    return false;
}

}  // namespace

double yiq_delta(const std::uint8_t* p1, const std::uint8_t* p2, std::size_t offset,
                 AlphaBackground background) {
    if (word(p1) == word(p2)) return 0;
    const Rgb d = channel_delta(p1, p2, offset, background);
    const double y = luma_of(d);
    const double i = d.r * 0.59597799 - d.g * 0.27417610 - d.b * 0.32180189;
    const double q = d.r * 0.21147017 - d.g * 0.52261711 + d.b * 0.31114694;
    const double delta = 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
    return y > 0 ? -delta : delta;
}

bool is_antialiased(std::span<const std::uint8_t> img, std::span<const std::uint8_t> other, int x1,
                    int y1, int width, int height, AlphaBackground background) {
    const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
    const int x2 = std::min(x1 + 1, width - 1), y2 = std::min(y1 + 1, height - 1);
    const auto offset = [&](int x, int y) {
        return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(x)) *
               4;
    };
    const std::size_t centre = offset(x1, y1);
    int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
    double min = 0, max = 0;
    int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
    // Column-major neighbour order as pixelmatch: the first darkest / brightest wins.
    for (int x = x0; x <= x2; ++x) {
        for (int y = y0; y <= y2; ++y) {
            if (x == x1 && y == y1) continue;
            const double delta =
                brightness_delta(&img[centre], &img[offset(x, y)], centre, background);
            if (delta == 0) {
                if (++zeroes > 2) return false;
            } else if (delta < min) {
                min = delta, min_x = x, min_y = y;
            } else if (delta > max) {
                max = delta, max_x = x, max_y = y;
            }
        }
    }
    if (min == 0 || max == 0) return false;
    const std::uint8_t* a = img.data();
    const std::uint8_t* b = other.data();
    return (has_many_siblings(a, min_x, min_y, width, height) &&
            has_many_siblings(b, min_x, min_y, width, height)) ||
           (has_many_siblings(a, max_x, max_y, width, height) &&
            has_many_siblings(b, max_x, max_y, width, height));
}

std::vector<PixelClass> classify_pixels(const io::Image& expected, const io::Image& actual,
                                        std::span<const std::uint8_t> ignore,
                                        const PixelDiffParams& params, int threads) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const int width = expected.width(), height = expected.height();
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    assert(ignore.empty() || ignore.size() == n);
    const std::span<const std::uint8_t> a = expected.bytes(), b = actual.bytes();
    const double max_delta = 35215 * params.threshold * params.threshold;
    std::vector<PixelClass> classes(n);  // each band writes every class of its rows
    const auto classify_rows = [&](int, int y0, int y1) {
        const std::size_t end = static_cast<std::size_t>(y1) * static_cast<std::size_t>(width);
        for (std::size_t i = static_cast<std::size_t>(y0) * static_cast<std::size_t>(width),
                         pos = 4 * i;
             i < end; ++i, pos += 4) {
            if (!ignore.empty() && ignore[i] != 0) {
                classes[i] = PixelClass::ignored;
                continue;
            }
            if (word(&a[pos]) == word(&b[pos])) {
                classes[i] = PixelClass::same;
                continue;
            }
            const double delta = yiq_delta(&a[pos], &b[pos], pos, params.background);
            if (!(std::abs(delta) > max_delta)) {
                classes[i] = PixelClass::similar;
                continue;
            }
            const int x = static_cast<int>(i % static_cast<std::size_t>(width));
            const int y = static_cast<int>(i / static_cast<std::size_t>(width));
            if (!params.include_aa &&
                (is_antialiased(a, b, x, y, width, height, params.background) ||
                 is_antialiased(b, a, x, y, width, height, params.background))) {
                classes[i] = PixelClass::antialiased;
            } else {
                classes[i] = delta < 0 ? PixelClass::different_darker : PixelClass::different;
            }
        }
    };
    core::for_row_bands(height, core::thread_count(threads, height), classify_rows);
    return classes;
}

}  // namespace phasespace::compare

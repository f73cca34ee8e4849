#include "compare/delta_e.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/parallel.h"

namespace phasespace::compare {
namespace {

constexpr double kPi = std::numbers::pi;

double degrees(double radians) { return radians * 180.0 / kPi; }
double radians(double deg) { return deg * kPi / 180.0; }

/// sRGB's transfer function undone: 8-bit value -> linear 0..1.
double linear(double c) {
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// CIE's f(t) with scikit-image's rounded constants (0.008856, 7.787), as its rgb2lab.
double lab_f(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }

/// A channel value composited over white.
double over_white(std::uint8_t c, std::uint8_t alpha) {
    const double a = alpha / 255.0;
    return c * a + 255.0 * (1.0 - a);
}

Lab lab_of(double r, double g, double b) {
    const double rl = linear(r), gl = linear(g), bl = linear(b);
    const double x = 0.412453 * rl + 0.357580 * gl + 0.180423 * bl;
    const double y = 0.212671 * rl + 0.715160 * gl + 0.072169 * bl;
    const double z = 0.019334 * rl + 0.119193 * gl + 0.950227 * bl;
    const double fx = lab_f(x / 0.95047), fy = lab_f(y / 1.0), fz = lab_f(z / 1.08883);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

Lab pixel_lab(const std::uint8_t* p) {
    return lab_of(over_white(p[0], p[3]), over_white(p[1], p[3]), over_white(p[2], p[3]));
}

}  // namespace

Lab srgb_to_lab(std::uint8_t r, std::uint8_t g, std::uint8_t b) { return lab_of(r, g, b); }

double ciede2000(const Lab& p, const Lab& q) {
    // Sharma, Wu, Dalal (2005), equations (2)-(22)
    const double c1 = std::hypot(p.a, p.b), c2 = std::hypot(q.a, q.b);
    const double c_mean7 = std::pow((c1 + c2) / 2, 7);
    const double g = 0.5 * (1 - std::sqrt(c_mean7 / (c_mean7 + std::pow(25.0, 7))));
    const double a1 = (1 + g) * p.a, a2 = (1 + g) * q.a;
    const double cp1 = std::hypot(a1, p.b), cp2 = std::hypot(a2, q.b);
    const auto hue = [](double b, double a) {
        if (a == 0 && b == 0) return 0.0;
        const double h = degrees(std::atan2(b, a));
        return h < 0 ? h + 360 : h;
    };
    const double h1 = hue(p.b, a1), h2 = hue(q.b, a2);
    const double dl = q.l - p.l, dc = cp2 - cp1;
    double dh = 0;
    if (cp1 * cp2 != 0) {
        dh = h2 - h1;
        if (dh > 180) dh -= 360;
        if (dh < -180) dh += 360;
    }
    const double d_hue = 2 * std::sqrt(cp1 * cp2) * std::sin(radians(dh / 2));
    const double l_mean = (p.l + q.l) / 2, cp_mean = (cp1 + cp2) / 2;
    double h_mean = h1 + h2;
    if (cp1 * cp2 != 0) {
        if (std::abs(h1 - h2) <= 180) {
            h_mean = (h1 + h2) / 2;
        } else {
            h_mean = h1 + h2 < 360 ? (h1 + h2 + 360) / 2 : (h1 + h2 - 360) / 2;
        }
    }
    const double t =
        1 - 0.17 * std::cos(radians(h_mean - 30)) + 0.24 * std::cos(radians(2 * h_mean)) +
        0.32 * std::cos(radians(3 * h_mean + 6)) - 0.20 * std::cos(radians(4 * h_mean - 63));
    const double d_theta = 30 * std::exp(-((h_mean - 275) / 25) * ((h_mean - 275) / 25));
    const double cp_mean7 = std::pow(cp_mean, 7);
    const double rc = 2 * std::sqrt(cp_mean7 / (cp_mean7 + std::pow(25.0, 7)));
    const double l50 = (l_mean - 50) * (l_mean - 50);
    const double sl = 1 + 0.015 * l50 / std::sqrt(20 + l50);
    const double sc = 1 + 0.045 * cp_mean, sh = 1 + 0.015 * cp_mean * t;
    const double rt = -std::sin(radians(2 * d_theta)) * rc;
    const double tl = dl / sl, tc = dc / sc, th = d_hue / sh;
    return std::sqrt(tl * tl + tc * tc + th * th + rt * tc * th);
}

DeltaEStats delta_e(const io::Image& expected, const io::Image& actual, double bound,
                    std::span<const std::uint8_t> ignore, int threads) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const std::uint8_t* a = expected.bytes().data();
    const std::uint8_t* b = actual.bytes().data();
    const std::size_t width = std::size_t(expected.width());
    const int bands = core::thread_count(threads, expected.height());
    std::vector<DeltaEStats> parts(static_cast<std::size_t>(bands));
    core::for_row_bands(expected.height(), bands, [&](int band, int y0, int y1) {
        DeltaEStats s;
        for (std::size_t i = std::size_t(y0) * width; i < std::size_t(y1) * width; ++i) {
            if (!ignore.empty() && ignore[i] != 0) continue;
            if (std::equal(a + 4 * i, a + 4 * i + 4, b + 4 * i)) continue;
            const double e = ciede2000(pixel_lab(a + 4 * i), pixel_lab(b + 4 * i));
            s.max = std::max(s.max, e);
            s.above += e > bound;
        }
        parts[std::size_t(band)] = s;
    });
    DeltaEStats total;
    for (const DeltaEStats& s : parts)
        total.max = std::max(total.max, s.max), total.above += s.above;
    return total;
}

}  // namespace phasespace::compare

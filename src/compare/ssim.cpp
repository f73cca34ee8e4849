#include "compare/ssim.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <vector>

#include "core/parallel.h"

namespace phasespace::compare {
namespace {

constexpr int kChannels = 3;
/// Per channel: the means of p, q, p^2, q^2 and p q under the window.
constexpr int kMoments = 5;

/// scipy.ndimage's _gaussian_kernel1d: exp(-x^2 / (2 sigma^2)), x = -radius..radius, sum 1.
std::vector<double> gaussian_kernel(double sigma, int radius) {
    std::vector<double> w(std::size_t(2 * radius + 1));
    double sum = 0;
    for (int x = -radius; x <= radius; ++x) {
        w[std::size_t(x + radius)] = std::exp(-0.5 / (sigma * sigma) * double(x) * double(x));
        sum += w[std::size_t(x + radius)];
    }
    for (double& v : w) v /= sum;
    return w;
}

/// scipy's `reflect` border (d c b a | a b c d | d c b a) for an index in -n..2n-1.
int reflect(int i, int n) {
    if (n == 1) return 0;
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - 1 - i;
    return i;
}

/// A channel value composited over white.
double over_white(std::uint8_t c, std::uint8_t alpha) {
    const double a = alpha / 255.0;
    return c * a + 255.0 * (1.0 - a);
}

}  // namespace

double gaussian_ssim(const io::Image& expected, const io::Image& actual,
                     std::span<const std::uint8_t> ignore, int threads,
                     const GaussianSsimParams& params) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const int width = expected.width(), height = expected.height(), r = params.radius;
    if (width == 0 || height == 0) return 1.0;
    const std::vector<double> w = gaussian_kernel(params.sigma, r);
    const double c1 = (params.k1 * params.data_range) * (params.k1 * params.data_range);
    const double c2 = (params.k2 * params.data_range) * (params.k2 * params.data_range);
    const std::uint8_t* a = expected.bytes().data();
    const std::uint8_t* b = actual.bytes().data();
    const std::size_t row_pixels = std::size_t(width);
    const auto pixel = [&](int x, int y) { return std::size_t(y) * row_pixels + std::size_t(x); };
    // skimage's crop: only pixels whose window lies inside the image (all of them if none do)
    const bool crop = width > 2 * r && height > 2 * r;
    const int x0 = crop ? r : 0, x1 = crop ? width - r : width;
    const int y0 = crop ? r : 0, y1 = crop ? height - r : height;

    // Rows whose pixels differ and the columns they span: a window over equal pixels has
    // SSIM exactly 1 (the numerator's and denominator's factors are the same doubles), so only
    // windows that reach a differing pixel are computed.
    std::vector<int> diff_x0(std::size_t(height), width), diff_x1(std::size_t(height), -1);
    core::for_row_bands(height, core::thread_count(threads, height), [&](int, int ya, int yb) {
        for (int y = ya; y < yb; ++y) {
            for (int x = 0; x < width; ++x) {
                const std::size_t i = pixel(x, y);
                if (!ignore.empty() && ignore[i] != 0) continue;
                if (std::equal(a + 4 * i, a + 4 * i + 4, b + 4 * i)) continue;
                diff_x0[std::size_t(y)] = std::min(diff_x0[std::size_t(y)], x);
                diff_x1[std::size_t(y)] = std::max(diff_x1[std::size_t(y)], x);
            }
        }
    });

    // Each output row's sum of SSIM per channel, summed in row order at the end.
    const int rows = y1 - y0, cols = x1 - x0;
    std::vector<std::array<double, kChannels>> row_sums(static_cast<std::size_t>(rows));
    const std::size_t stride = std::size_t(width) * kChannels * kMoments;
    core::for_row_bands(rows, core::thread_count(threads, rows), [&](int, int ja, int jb) {
        // a ring of the window's rows filtered horizontally, tagged with their row
        const int ring = 2 * r + 1;
        std::vector<double> filtered(std::size_t(ring) * stride);
        std::vector<int> tag(std::size_t(ring), -1);
        // a row's p, q, p^2, q^2, p q per channel, padded by `r` reflected pixels at each end,
        // so that the filter reads contiguous values (the same sums in the same order)
        constexpr std::size_t kValues = std::size_t(kChannels) * kMoments;
        const int padded = width + 2 * r;
        std::vector<double> values(std::size_t(padded) * kValues);
        std::vector<double> acc;
        const auto filter_row = [&](int y, double* out) {
            for (int xp = 0; xp < padded; ++xp) {
                const std::size_t i = pixel(reflect(xp - r, width), y);
                const bool same = !ignore.empty() && ignore[i] != 0;
                double* v = values.data() + std::size_t(xp) * kValues;
                for (int c = 0; c < kChannels; ++c) {
                    const double p = over_white(a[4 * i + std::size_t(c)], a[4 * i + 3]);
                    const double q = same ? p : over_white(b[4 * i + std::size_t(c)], b[4 * i + 3]);
                    double* m = v + std::size_t(c) * kMoments;
                    m[0] = p, m[1] = q, m[2] = p * p, m[3] = q * q, m[4] = p * q;
                }
            }
            const std::size_t n = std::size_t(width) * kValues;
            std::fill(out, out + n, 0.0);
            for (int k = -r; k <= r; ++k) {
                const double wk = w[std::size_t(k + r)];
                const double* v = values.data() + std::size_t(k + r) * kValues;
                for (std::size_t e = 0; e < n; ++e) out[e] += wk * v[e];
            }
        };
        const auto filtered_row = [&](int y) -> const double* {
            const std::size_t slot = std::size_t((y + ring) % ring);
            double* row = filtered.data() + slot * stride;
            if (tag[slot] != y) filter_row(y, row), tag[slot] = y;
            return row;
        };
        for (int j = ja; j < jb; ++j) {
            const int y = y0 + j;
            // the columns whose window reaches a differing pixel
            int lo = width, hi = -1;
            for (int k = -r; k <= r; ++k) {
                const std::size_t ys = std::size_t(reflect(y + k, height));
                lo = std::min(lo, diff_x0[ys]), hi = std::max(hi, diff_x1[ys]);
            }
            std::array<double, kChannels> sums{};
            if (hi < 0) {
                sums.fill(double(cols));
                row_sums[std::size_t(j)] = sums;
                continue;
            }
            std::array<const double*, 64> window{};
            assert(2 * r + 1 <= 64);
            for (int k = -r; k <= r; ++k) {
                window[std::size_t(k + r)] = filtered_row(reflect(y + k, height));
            }
            // the columns whose window reaches a differing pixel (all when a reflected border
            // can bring one from the far side: a window wider than the image)
            const bool all = 2 * r + 1 > width;
            const int xa = all ? x0 : std::max(x0, lo - r),
                      xb = all ? x1 : std::min(x1, hi + r + 1);
            if (xa < xb) {
                const std::size_t first = std::size_t(xa) * kValues;
                const std::size_t n = std::size_t(xb - xa) * kValues;
                acc.assign(n, 0.0);
                for (int k = -r; k <= r; ++k) {
                    const double wk = w[std::size_t(k + r)];
                    const double* v = window[std::size_t(k + r)] + first;
                    for (std::size_t e = 0; e < n; ++e) acc[e] += wk * v[e];
                }
            }
            for (int x = x0; x < x1; ++x) {
                if (x < xa || x >= xb) {
                    for (double& s : sums) s += 1.0;
                    continue;
                }
                for (int c = 0; c < kChannels; ++c) {
                    const double* m =
                        acc.data() + std::size_t(x - xa) * kValues + std::size_t(c) * kMoments;
                    const double ux = m[0], uy = m[1];
                    const double vx = m[2] - ux * ux, vy = m[3] - uy * uy, vxy = m[4] - ux * uy;
                    sums[std::size_t(c)] += ((2 * ux * uy + c1) * (2 * vxy + c2)) /
                                            ((ux * ux + uy * uy + c1) * (vx + vy + c2));
                }
            }
            row_sums[std::size_t(j)] = sums;
        }
    });
    double mean = 0;
    for (int c = 0; c < kChannels; ++c) {
        double total = 0;
        for (const auto& s : row_sums) total += s[std::size_t(c)];
        mean += total / (double(rows) * double(cols));
    }
    return mean / kChannels;
}

}  // namespace phasespace::compare

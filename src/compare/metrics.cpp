#include "compare/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace phasespace::compare {

double mean_squared_error(const io::Image& expected, const io::Image& actual,
                          std::span<const std::uint8_t> ignore) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const std::span<const std::uint8_t> a = expected.bytes(), b = actual.bytes();
    const std::size_t n = a.size() / 4;
    assert(ignore.empty() || ignore.size() == n);
    // Integer sums are exact: 2048 x 2048 x 4 x 255^2 fits easily in 64 bits.
    std::uint64_t sum = 0, values = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!ignore.empty() && ignore[i] != 0) continue;
        for (std::size_t c = 4 * i; c < 4 * i + 4; ++c) {
            const int d = int(a[c]) - int(b[c]);
            sum += static_cast<std::uint64_t>(d * d);
        }
        values += 4;
    }
    return values == 0 ? 0.0 : static_cast<double>(sum) / static_cast<double>(values);
}

double rms_error(double mse) { return std::sqrt(mse); }

double psnr_db(double mse) {
    if (mse == 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

namespace {

/// Luma of every pixel composited over white; ignored pixels take `fallback`'s value.
std::vector<double> luma_over_white(const io::Image& image, const io::Image& fallback,
                                    std::span<const std::uint8_t> ignore) {
    const std::size_t n = image.bytes().size() / 4;
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) {
        const bool use_fallback = !ignore.empty() && ignore[i] != 0;
        const std::uint8_t* p = &(use_fallback ? fallback : image).bytes()[4 * i];
        const double a = p[3] / 255.0;
        const auto over_white = [a](std::uint8_t c) { return c * a + 255.0 * (1.0 - a); };
        y[i] = 0.299 * over_white(p[0]) + 0.587 * over_white(p[1]) + 0.114 * over_white(p[2]);
    }
    return y;
}

}  // namespace

double ssim(const io::Image& expected, const io::Image& actual,
            std::span<const std::uint8_t> ignore) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const int width = expected.width(), height = expected.height();
    if (width == 0 || height == 0) return 1.0;
    const std::vector<double> ya = luma_over_white(expected, expected, ignore);
    const std::vector<double> yb = luma_over_white(actual, expected, ignore);
    const int wx = std::min(8, width), wy = std::min(8, height);
    constexpr int stride = 4;
    constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
    const double count = double(wx) * double(wy);
    double total = 0;
    long long windows = 0;
    for (int y0 = 0; y0 + wy <= height; y0 += stride) {
        for (int x0 = 0; x0 + wx <= width; x0 += stride) {
            double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
            for (int y = y0; y < y0 + wy; ++y) {
                const std::size_t row = static_cast<std::size_t>(y) * std::size_t(width);
                for (int x = x0; x < x0 + wx; ++x) {
                    const double p = ya[row + std::size_t(x)], q = yb[row + std::size_t(x)];
                    sa += p, sb += q, saa += p * p, sbb += q * q, sab += p * q;
                }
            }
            const double ma = sa / count, mb = sb / count;
            const double va = saa / count - ma * ma;
            const double vb = sbb / count - mb * mb;
            const double cov = sab / count - ma * mb;
            total +=
                ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            ++windows;
        }
    }
    return total / double(windows);
}

Clusters find_clusters(std::span<const PixelClass> classes, int width, int height, int max_boxes) {
    assert(classes.size() == std::size_t(width) * std::size_t(height));
    Clusters result;
    std::vector<std::uint8_t> seen(classes.size(), 0);
    std::vector<std::size_t> stack;
    std::vector<Cluster> all;
    for (std::size_t start = 0; start < classes.size(); ++start) {
        if (seen[start] || !is_different(classes[start])) continue;
        seen[start] = 1;
        stack.push_back(start);
        int x_min = width, y_min = height, x_max = -1, y_max = -1;
        long long pixels = 0;
        while (!stack.empty()) {
            const std::size_t i = stack.back();
            stack.pop_back();
            const int x = int(i % std::size_t(width)), y = int(i / std::size_t(width));
            ++pixels;
            x_min = std::min(x_min, x), x_max = std::max(x_max, x);
            y_min = std::min(y_min, y), y_max = std::max(y_max, y);
            for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, height - 1); ++ny) {
                for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, width - 1); ++nx) {
                    const std::size_t j = std::size_t(ny) * std::size_t(width) + std::size_t(nx);
                    if (!seen[j] && is_different(classes[j])) {
                        seen[j] = 1;
                        stack.push_back(j);
                    }
                }
            }
        }
        all.push_back({x_min, y_min, x_max - x_min + 1, y_max - y_min + 1, pixels});
    }
    result.count = static_cast<int>(all.size());
    std::stable_sort(all.begin(), all.end(),
                     [](const Cluster& p, const Cluster& q) { return p.pixels > q.pixels; });
    if (all.size() > std::size_t(std::max(max_boxes, 0))) all.resize(std::size_t(max_boxes));
    result.largest = std::move(all);
    return result;
}

}  // namespace phasespace::compare

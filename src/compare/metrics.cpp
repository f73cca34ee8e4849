#include "compare/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

#include "core/parallel.h"

namespace phasespace::compare {

double mean_squared_error(const io::Image& expected, const io::Image& actual,
                          std::span<const std::uint8_t> ignore, int threads) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const std::span<const std::uint8_t> a = expected.bytes(), b = actual.bytes();
    const std::size_t width = static_cast<std::size_t>(expected.width());
    assert(ignore.empty() || ignore.size() == a.size() / 4);
    // Integer sums are exact (2048 x 2048 x 4 x 255^2 fits easily in 64 bits), so the bands'
    // partial sums add up to the same total in any order.
    const int bands = core::thread_count(threads, expected.height());
    std::vector<std::uint64_t> sums(static_cast<std::size_t>(bands)), counts(sums.size());
    core::for_row_bands(expected.height(), bands, [&](int band, int y0, int y1) {
        std::uint64_t sum = 0, values = 0;
        if (ignore.empty()) {
            // no pixel ignored: one vectorised pass over the bytes, in blocks whose 32-bit sum
            // cannot overflow (16384 x 255^2 < 2^32)
            constexpr std::size_t kBlock = 16384;
            const std::size_t begin = std::size_t(y0) * width * 4,
                              end = std::size_t(y1) * width * 4;
            for (std::size_t at = begin; at < end; at += kBlock) {
                const std::size_t stop = std::min(end, at + kBlock);
                std::uint32_t block = 0;
                for (std::size_t c = at; c < stop; ++c) {
                    const int d = int(a[c]) - int(b[c]);
                    block += static_cast<std::uint32_t>(d * d);
                }
                sum += block;
            }
            sums[std::size_t(band)] = sum, counts[std::size_t(band)] = end - begin;
            return;
        }
        for (std::size_t i = std::size_t(y0) * width; i < std::size_t(y1) * width; ++i) {
            if (ignore[i] != 0) continue;
            for (std::size_t c = 4 * i; c < 4 * i + 4; ++c) {
                const int d = int(a[c]) - int(b[c]);
                sum += static_cast<std::uint64_t>(d * d);
            }
            values += 4;
        }
        sums[std::size_t(band)] = sum, counts[std::size_t(band)] = values;
    });
    std::uint64_t sum = 0, values = 0;
    for (std::size_t k = 0; k < sums.size(); ++k) sum += sums[k], values += counts[k];
    return values == 0 ? 0.0 : static_cast<double>(sum) / static_cast<double>(values);
}

double rms_error(double mse) { return std::sqrt(mse); }

double psnr_db(double mse) {
    if (mse == 0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

namespace {

/// Luma of an RGBA8 pixel composited over white.
double luma_over_white(const std::uint8_t* p) {
    const double a = p[3] / 255.0;
    const auto over_white = [a](std::uint8_t c) { return c * a + 255.0 * (1.0 - a); };
    return 0.299 * over_white(p[0]) + 0.587 * over_white(p[1]) + 0.114 * over_white(p[2]);
}

}  // namespace

namespace {

constexpr double ssim_c1 = (0.01 * 255) * (0.01 * 255), ssim_c2 = (0.03 * 255) * (0.03 * 255);

/// Sums of the luma p (expected), q (actual) and their products over some pixels.
struct Moments {
    double p = 0, q = 0, pp = 0, qq = 0, pq = 0;
    void add(double x, double y) { p += x, q += y, pp += x * x, qq += y * y, pq += x * y; }
    Moments& operator+=(const Moments& m) {
        p += m.p, q += m.q, pp += m.pp, qq += m.qq, pq += m.pq;
        return *this;
    }
};

/// SSIM of one window from its sums over `count` pixels (population statistics).
double window_ssim(const Moments& m, double count) {
    const double ma = m.p / count, mb = m.q / count;
    const double va = m.pp / count - ma * ma, vb = m.qq / count - mb * mb;
    const double cov = m.pq / count - ma * mb;
    return ((2 * ma * mb + ssim_c1) * (2 * cov + ssim_c2)) /
           ((ma * ma + mb * mb + ssim_c1) * (va + vb + ssim_c2));
}

}  // namespace

double box_ssim(const io::Image& expected, const io::Image& actual,
                std::span<const std::uint8_t> ignore, int threads) {
    assert(expected.width() == actual.width() && expected.height() == actual.height());
    const int width = expected.width(), height = expected.height();
    if (width == 0 || height == 0) return 1.0;
    const std::uint8_t* a = expected.bytes().data();
    const std::uint8_t* b = actual.bytes().data();
    const auto luma_pair = [&](std::size_t i) {
        const double p = luma_over_white(a + 4 * i);
        return std::pair{p, (!ignore.empty() && ignore[i] != 0) ? p : luma_over_white(b + 4 * i)};
    };
    if (width < 8 || height < 8) {
        // Windows as tall and wide as the image allows, still at stride 4.
        const int wx = std::min(8, width), wy = std::min(8, height);
        double total = 0;
        long long windows = 0;
        for (int y0 = 0; y0 + wy <= height; y0 += 4) {
            for (int x0 = 0; x0 + wx <= width; x0 += 4) {
                Moments m;
                for (int y = y0; y < y0 + wy; ++y) {
                    for (int x = x0; x < x0 + wx; ++x) {
                        const auto [p, q] = luma_pair(std::size_t(y) * std::size_t(width) + x);
                        m.add(p, q);
                    }
                }
                total += window_ssim(m, double(wx) * wy);
                ++windows;
            }
        }
        return total / double(windows);
    }
    // An 8x8 window at stride 4 is 2x2 blocks of 4x4 pixels: sum each block once. Each thread
    // takes a band of window rows and keeps two rows of blocks (a band's first row of blocks is
    // also summed by the band above: the same sums); every window value is computed as on one
    // thread, and the values are summed in row order afterwards, so the mean does not depend on
    // the thread count.
    const int bw = width / 4, bh = height / 4;
    const std::size_t wx = std::size_t(bw - 1);
    std::vector<double> windows(wx * std::size_t(bh - 1));
    const auto block_row = [&](int j, std::vector<Moments>& row) {
        std::fill(row.begin(), row.end(), Moments{});
        for (int y = 4 * j; y < 4 * j + 4; ++y) {
            for (int x = 0; x < 4 * bw; ++x) {
                const auto [p, q] = luma_pair(std::size_t(y) * std::size_t(width) + x);
                row[std::size_t(x / 4)].add(p, q);
            }
        }
    };
    core::for_row_bands(bh - 1, core::thread_count(threads, height), [&](int, int j0, int j1) {
        if (j0 >= j1) return;
        const std::size_t blocks = std::size_t(bw);
        std::vector<Moments> upper(blocks), lower(blocks);
        block_row(j0, upper);
        for (int j = j0; j < j1; ++j) {
            block_row(j + 1, lower);
            for (int i = 0; i + 1 < bw; ++i) {
                Moments m = upper[std::size_t(i)];
                m += upper[std::size_t(i) + 1];
                m += lower[std::size_t(i)];
                m += lower[std::size_t(i) + 1];
                windows[std::size_t(j) * wx + std::size_t(i)] = window_ssim(m, 64.0);
            }
            std::swap(upper, lower);
        }
    });
    double total = 0;
    for (const double w : windows) total += w;
    return total / (double(bw - 1) * double(bh - 1));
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

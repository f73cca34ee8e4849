// plot::DensityBins, in a file of its own: it is compiled with -fno-trapping-math
// (src/plot/CMakeLists.txt), without which GCC does not vectorise the binning loop (the
// comparisons of a NaN could trap). That changes no value: the same IEEE operations run, only
// some of them speculatively.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "plot/figure.h"

namespace phasespace::plot {
namespace {

using glm::dvec2;

/// A data value on a linear or log axis (as figure.cpp maps it).
double axis_value(double v, bool log) { return log ? std::log10(v) : v; }

}  // namespace

DensityGrid density_shape(const PanelGeometry& g, float scale) {
    DensityGrid grid;
    const float s = scale;
    // the output pixels i whose centres i + 1/2 lie in [min, max)
    grid.x0 = static_cast<int>(std::ceil(g.min.x * s - 0.5));
    grid.y0 = static_cast<int>(std::ceil(g.min.y * s - 0.5));
    grid.width = std::max(0, static_cast<int>(std::ceil(g.max.x * s - 0.5)) - grid.x0);
    grid.height = std::max(0, static_cast<int>(std::ceil(g.max.y * s - 0.5)) - grid.y0);
    return grid;
}

DensityBins::DensityBins(const PanelGeometry& g, float scale, std::size_t workers)
    : shape_(density_shape(g, scale)) {
    const DensityGrid& grid = shape_;
    s_ = scale;
    x_log_ = g.x_log, y_log_ = g.y_log;
    xa_ = axis_value(g.x.first, g.x_log);
    dx_ = axis_value(g.x.second, g.x_log) - xa_;
    ya_ = axis_value(g.y.first, g.y_log);
    dy_ = axis_value(g.y.second, g.y_log) - ya_;
    // the widths in float, as PanelGeometry's vec2 subtracts them
    min_x_ = g.min.x, w_ = g.max.x - g.min.x;
    max_y_ = g.max.y, h_ = g.max.y - g.min.y;
    counts_.assign(
        std::max<std::size_t>(workers, 1),
        std::vector<std::uint32_t>(static_cast<std::size_t>(grid.width) * grid.height + 1, 0));
}

template <bool XLog, bool YLog, class Get>
void DensityBins::add_with(std::size_t worker, std::size_t n, Get get) {
    std::uint32_t* c = counts_[worker].data();
    // the last bin, as a double: exact (below 2^53), as is every bin index y * width + x
    const double outside = static_cast<double>(counts_[worker].size() - 1);
    const double width = shape_.width, height = shape_.height;
    const double x0 = shape_.x0, y0 = shape_.y0;
    const double s = s_, xa = xa_, dx = dx_, ya = ya_, dy = dy_, min_x = min_x_, wx = w_,
                 max_y = max_y_, hy = h_;
    constexpr std::size_t kBlock = 256;
    std::int64_t index[kBlock];
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t count = std::min(kBlock, n - first);
        // the bin of each state (the compiler vectorises this loop), then the increments
        for (std::size_t i = 0; i < count; ++i) {
            const auto [q, v] = get(first + i);
            const double u = ((XLog ? std::log10(q) : q) - xa) / dx;
            const double w = ((YLog ? std::log10(v) : v) - ya) / dy;
            const double ix = std::floor((min_x + u * wx) * s) - x0;
            const double iy = std::floor((max_y - w * hy) * s) - y0;
            // NaN fails every comparison: non-finite states go to the last bin too; no branch
            const bool in = (ix >= 0) & (iy >= 0) & (ix < width) & (iy < height);
            index[i] = static_cast<std::int64_t>(in ? iy * width + ix : outside);
        }
        for (std::size_t i = 0; i < count; ++i) ++c[index[i]];
    }
}

template <class Get>
void DensityBins::add_any(std::size_t worker, std::size_t n, Get get) {
    // one loop per pair of axis kinds: the linear one has no call in it and vectorises
    if (x_log_ && y_log_)
        add_with<true, true>(worker, n, get);
    else if (x_log_)
        add_with<true, false>(worker, n, get);
    else if (y_log_)
        add_with<false, true>(worker, n, get);
    else
        add_with<false, false>(worker, n, get);
}

void DensityBins::add(std::size_t worker, const double* q, const double* v, std::size_t n) {
    add_any(worker, n, [q, v](std::size_t i) { return std::pair{q[i], v[i]}; });
}

void DensityBins::add_points(std::size_t worker, const dvec2* points, std::size_t n) {
    add_any(worker, n, [points](std::size_t i) { return std::pair{points[i].x, points[i].y}; });
}

}  // namespace phasespace::plot

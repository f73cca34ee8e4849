#include "analysis/stability.h"

#include <cassert>
#include <cmath>
#include <cstddef>

#include "analysis/step_matrix.h"

namespace phasespace::analysis {
namespace {

using glm::dvec2;

/// The crossings of the zero level on the edges of one grid cell: `v` are the values at its
/// corners `c`, counter-clockwise; each edge whose ends lie on opposite sides (<= 0 against > 0)
/// crosses once, at the linear interpolation.
int cell_crossings(const double (&v)[4], const dvec2 (&c)[4], dvec2 (&hit)[4]) {
    int n = 0;
    for (int e = 0; e < 4; ++e) {
        const double a = v[e], b = v[(e + 1) % 4];
        if ((a <= 0) != (b <= 0)) {
            const double f = a / (a - b);
            hit[n++] = c[e] + (c[(e + 1) % 4] - c[e]) * f;
        }
    }
    return n;
}

}  // namespace

double amplification(const sim::Scheme& scheme, double x, double y) {
    return analyse_step(scheme, 1.0, 1.0, x * x + y * y, -2 * x).spectral_radius;
}

std::vector<dvec2> stability_boundary(const sim::Scheme& scheme, std::pair<double, double> xl,
                                      std::pair<double, double> yl, int nx, int ny) {
    assert(nx >= 2 && ny >= 2);
    auto X = [&](int i) { return xl.first + (xl.second - xl.first) * i / (nx - 1); };
    auto Y = [&](int j) { return yl.first + (yl.second - yl.first) * j / (ny - 1); };
    std::vector<double> g(static_cast<std::size_t>(nx * ny));
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            g[static_cast<std::size_t>(j * nx + i)] = amplification(scheme, X(i), Y(j)) - 1;
    std::vector<dvec2> out;
    const dvec2 nan(std::nan(""), std::nan(""));
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const double v[4] = {g[static_cast<std::size_t>(j * nx + i)],
                                 g[static_cast<std::size_t>(j * nx + i + 1)],
                                 g[static_cast<std::size_t>((j + 1) * nx + i + 1)],
                                 g[static_cast<std::size_t>((j + 1) * nx + i)]};
            const dvec2 c[4] = {
                {X(i), Y(j)}, {X(i + 1), Y(j)}, {X(i + 1), Y(j + 1)}, {X(i), Y(j + 1)}};
            dvec2 hit[4];
            const int n = cell_crossings(v, c, hit);
            for (int h = 0; h + 1 < n; h += 2) {
                out.push_back(hit[h]);
                out.push_back(hit[h + 1]);
                out.push_back(nan);
            }
        }
    return out;
}

}  // namespace phasespace::analysis

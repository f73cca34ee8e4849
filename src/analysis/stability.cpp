#include "analysis/stability.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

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
    // the double-precision step (the kernel on a tile), fast enough for image grids
    sim::Pack q[sim::kTilePacks] = {}, v[sim::kTilePacks] = {};
    sim::TileParams params{};
    for (std::size_t j = 0; j < sim::kTilePacks; ++j) {
        params.w2[j] = sim::splat(x * x + y * y);
        params.g[j] = sim::splat(-2 * x);
    }
    v[0][0] = 1;  // lane 0: Y = (1, 0)
    q[0][1] = 1;  // lane 1: Y = (0, 1)
    scheme.advance(q, v, params, 1.0, 1, nullptr);
    const double a = v[0][0], b = v[0][1], c = q[0][0], d = q[0][1];
    const double t = 0.5 * (a + d), det = a * d - b * c, disc = t * t - det;
    if (disc < 0) return std::sqrt(det);
    return std::abs(t) + std::sqrt(disc);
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

namespace {

/// M - A M A^-1 style test: |M A - A M| against |M| |A| at one spring.
bool commutes(const sim::Scheme& scheme, double dt, double w2, double g) {
    const Eigen::Matrix2d M = step_matrix(scheme, dt, 1, w2, g);
    Eigen::Matrix2d A;
    A << -g, -w2, 1, 0;  // Y = (v, q): v' = -w2 q - g v, q' = v
    const double scale = M.cwiseAbs().maxCoeff() * A.cwiseAbs().maxCoeff();
    return (M * A - A * M).cwiseAbs().maxCoeff() <= 1e-12 * scale;
}

constexpr double kSamples[][3] = {{0.3, 1, 0}, {0.7, 2, 0.3}, {1.1, 1.5, 0}, {2.5, 1, 0.1}};

bool stable_at(const sim::Scheme& scheme, double x, double y) {
    return amplification(scheme, x, y) <= 1;
}

}  // namespace

bool has_stability_function(const sim::Scheme& scheme) {
    return std::all_of(std::begin(kSamples), std::end(kSamples),
                       [&](const auto& s) { return commutes(scheme, s[0], s[1], s[2]); });
}

bool same_linear_step(const sim::Scheme& a, const sim::Scheme& b) {
    for (const auto& s : kSamples) {
        const Eigen::Matrix2d ma = step_matrix(a, s[0], 1, s[1], s[2]);
        const Eigen::Matrix2d mb = step_matrix(b, s[0], 1, s[1], s[2]);
        if ((ma - mb).cwiseAbs().maxCoeff() > 1e-12 * ma.cwiseAbs().maxCoeff()) return false;
    }
    return true;
}

std::vector<std::vector<std::size_t>> coincident_groups(
    std::span<const sim::Scheme* const> schemes) {
    std::vector<std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < schemes.size(); ++i) {
        auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& grp) {
            return same_linear_step(*schemes[grp.front()], *schemes[i]);
        });
        if (g == groups.end()) {
            groups.push_back({i});
        } else {
            g->push_back(i);
        }
    }
    return groups;
}

namespace {

/// Stable flags at the cell centres, row-major (j * nx + i).
std::vector<char> stable_grid(const sim::Scheme& scheme, std::pair<double, double> xl,
                              std::pair<double, double> yl, int nx, int ny) {
    std::vector<char> in(static_cast<std::size_t>(nx * ny));
    const double dx = (xl.second - xl.first) / nx, dy = (yl.second - yl.first) / ny;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            in[static_cast<std::size_t>(j * nx + i)] =
                stable_at(scheme, xl.first + (i + 0.5) * dx, yl.first + (j + 0.5) * dy);
    return in;
}

}  // namespace

std::vector<std::vector<dvec2>> stable_polygons(const sim::Scheme& scheme,
                                                std::pair<double, double> xl,
                                                std::pair<double, double> yl, int columns,
                                                int rows) {
    assert(columns >= 2 && rows >= 1);
    const double dy = (yl.second - yl.first) / rows;
    auto X = [&](int i) { return xl.first + (xl.second - xl.first) * i / (columns - 1); };
    struct Run {
        double a, b;
    };
    struct Chain {
        std::vector<Run> runs;
        int first_row = 0;
    };
    std::vector<Chain> chains;
    std::vector<std::size_t> open;  // chains that reached the previous row
    for (int j = 0; j < rows; ++j) {
        const double y = yl.first + (j + 0.5) * dy;
        auto refine = [&](double in, double out) {  // in stable, out not
            for (int it = 0; it < 40; ++it) {
                const double mid = 0.5 * (in + out);
                (stable_at(scheme, mid, y) ? in : out) = mid;
            }
            return in;
        };
        std::vector<Run> runs;
        bool prev = stable_at(scheme, X(0), y);
        double start = X(0);
        for (int i = 1; i < columns; ++i) {
            const bool cur = stable_at(scheme, X(i), y);
            if (cur && !prev) start = refine(X(i), X(i - 1));
            if (!cur && prev) runs.push_back({start, refine(X(i - 1), X(i))});
            prev = cur;
        }
        if (prev) runs.push_back({start, X(columns - 1)});
        // one-to-one overlaps continue a chain; anything else starts new chains
        std::vector<std::size_t> next;
        for (const Run& r : runs) {
            std::size_t hits = 0, hit = 0;
            for (std::size_t c : open) {
                const Run& last = chains[c].runs.back();
                if (last.a <= r.b && r.a <= last.b) ++hits, hit = c;
            }
            bool unique = hits == 1;
            if (unique) {  // the chain's last run must overlap this run only
                const Run& last = chains[hit].runs.back();
                for (const Run& o : runs)
                    if (&o != &r && last.a <= o.b && o.a <= last.b) unique = false;
            }
            if (unique) {
                chains[hit].runs.push_back(r);
                next.push_back(hit);
            } else {
                chains.push_back({{r}, j});
                next.push_back(chains.size() - 1);
            }
        }
        open = std::move(next);
    }
    std::vector<std::vector<dvec2>> out;
    for (const Chain& c : chains) {
        const int n = static_cast<int>(c.runs.size());
        auto row_y = [&](int k) { return yl.first + (c.first_row + k + 0.5) * dy; };
        std::vector<dvec2> poly;
        poly.push_back({c.runs[0].a, row_y(0) - 0.5 * dy});
        for (int k = 0; k < n; ++k)
            poly.push_back({c.runs[static_cast<std::size_t>(k)].a, row_y(k)});
        poly.push_back({c.runs[static_cast<std::size_t>(n - 1)].a, row_y(n - 1) + 0.5 * dy});
        poly.push_back({c.runs[static_cast<std::size_t>(n - 1)].b, row_y(n - 1) + 0.5 * dy});
        for (int k = n - 1; k >= 0; --k)
            poly.push_back({c.runs[static_cast<std::size_t>(k)].b, row_y(k)});
        poly.push_back({c.runs[0].b, row_y(0) - 0.5 * dy});
        out.push_back(std::move(poly));
    }
    return out;
}

std::optional<glm::dvec2> stable_label_point(const sim::Scheme& scheme,
                                             std::pair<double, double> xl,
                                             std::pair<double, double> yl, int nx, int ny) {
    const std::vector<char> in = stable_grid(scheme, xl, yl, nx, ny);
    // city-block distance to the nearest unstable cell or the edge, two passes
    const int big = nx + ny;
    std::vector<int> d(in.size());
    auto at = [&](int i, int j) -> int& { return d[static_cast<std::size_t>(j * nx + i)]; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            int v = in[static_cast<std::size_t>(j * nx + i)] ? big : 0;
            v = std::min(v, std::min(i, j) + 1);
            if (i > 0) v = std::min(v, at(i - 1, j) + 1);
            if (j > 0) v = std::min(v, at(i, j - 1) + 1);
            at(i, j) = v;
        }
    int best = 0, bi = -1, bj = -1;
    for (int j = ny - 1; j >= 0; --j)
        for (int i = nx - 1; i >= 0; --i) {
            int v = at(i, j);
            v = std::min(v, std::min(nx - i, ny - j));
            if (i + 1 < nx) v = std::min(v, at(i + 1, j) + 1);
            if (j + 1 < ny) v = std::min(v, at(i, j + 1) + 1);
            at(i, j) = v;
            // ties: the larger j (upper half, clear of the real axis labels) wins on equal
            // distance because rows are visited top-down and only a strictly larger one wins
            if (v > best) best = v, bi = i, bj = j;
        }
    if (bi < 0) return std::nullopt;
    const double dx = (xl.second - xl.first) / nx, dy = (yl.second - yl.first) / ny;
    return glm::dvec2(xl.first + (bi + 0.5) * dx, yl.first + (bj + 0.5) * dy);
}

namespace {

bool stable_verdict(const sim::Scheme& scheme, double x) {
    if (x <= 0) return true;
    const Verdict v = analyse_step(scheme, x, 1, 1, 0).verdict;
    return v == Verdict::closed || v == Verdict::spirals_in;
}

}  // namespace

std::optional<double> stability_limit(const sim::Scheme& scheme, double search_to) {
    constexpr int kScan = 400;
    double lo = 0;
    for (int i = 1; i <= kScan; ++i) {
        const double x = search_to * i / kScan;
        if (!stable_verdict(scheme, x)) {
            if (i == 1 && !stable_verdict(scheme, x * 1e-6)) return 0.0;
            double hi = x;
            for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
                const double mid = 0.5 * (lo + hi);
                (stable_verdict(scheme, mid) ? lo : hi) = mid;
            }
            return lo;
        }
        lo = x;
    }
    return std::nullopt;
}

std::array<std::complex<double>, 2> eigenvalues(const sim::Scheme& scheme, double omega_dt) {
    const Eigen::Matrix2d M = step_matrix(scheme, omega_dt, 1, 1, 0);
    const double t = 0.5 * M.trace(), det = M.determinant();
    const std::complex<double> s = std::sqrt(std::complex<double>(t * t - det, 0));
    return {t + s, t - s};
}

}  // namespace phasespace::analysis

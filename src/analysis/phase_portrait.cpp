#include "analysis/phase_portrait.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <unordered_map>

namespace phasespace::analysis {
namespace {

using glm::dvec2;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The root of h on [a, b] (h(a), h(b) of opposite signs) by the Illinois variant of regula
/// falsi, to a few ulps of the interval.
double edge_root(const std::function<double(double)>& h, double a, double b, double ha, double hb) {
    int side = 0;
    double x = a;
    for (int it = 0; it < 60; ++it) {
        x = (a * hb - b * ha) / (hb - ha);
        if (!(x > std::min(a, b) && x < std::max(a, b))) x = 0.5 * (a + b);
        const double hx = h(x);
        if (hx == 0 || std::fabs(b - a) <= 1e-14 * (std::fabs(a) + std::fabs(b) + 1e-300)) break;
        if (std::signbit(hx) == std::signbit(hb)) {
            b = x, hb = hx;
            if (side == -1) ha *= 0.5;
            side = -1;
        } else {
            a = x, ha = hx;
            if (side == 1) hb *= 0.5;
            side = 1;
        }
    }
    return x;
}

/// Joins segments between edge ids into chains: open chains first (from their lowest free end),
/// then closed ones, as points broken by NaN.
std::vector<dvec2> join_segments(const std::vector<std::pair<std::size_t, std::size_t>>& segs,
                                 const std::unordered_map<std::size_t, dvec2>& at) {
    std::unordered_map<std::size_t, std::vector<std::size_t>> touching;  // edge -> segments
    for (std::size_t s = 0; s < segs.size(); ++s) {
        touching[segs[s].first].push_back(s);
        touching[segs[s].second].push_back(s);
    }
    std::vector<bool> used(segs.size(), false);
    std::vector<dvec2> out;
    auto walk = [&](std::size_t edge) {
        if (!out.empty()) out.push_back({kNaN, kNaN});
        out.push_back(at.at(edge));
        for (;;) {
            std::size_t next = segs.size();
            for (std::size_t s : touching[edge])
                if (!used[s]) {
                    next = s;
                    break;
                }
            if (next == segs.size()) break;
            used[next] = true;
            edge = segs[next].first == edge ? segs[next].second : segs[next].first;
            out.push_back(at.at(edge));
        }
    };
    std::vector<std::size_t> ends;
    for (const auto& [edge, ss] : touching)
        if (ss.size() == 1) ends.push_back(edge);
    std::sort(ends.begin(), ends.end());
    for (std::size_t edge : ends)
        if (!used[touching[edge][0]]) walk(edge);
    for (std::size_t s = 0; s < segs.size(); ++s)
        if (!used[s]) walk(segs[s].first);
    return out;
}

/// A uniform grid over the unit square holding the points of accepted streamlines.
class PointGrid {
  public:
    explicit PointGrid(double cell) : cell_(cell), n_(static_cast<int>(std::ceil(1 / cell)) + 2) {
        cells_.resize(static_cast<std::size_t>(n_ * n_));
    }
    struct Entry {
        dvec2 p;
        std::size_t line;
        double arc;
    };
    void add(const Entry& e) { cells_[index(e.p)].push_back(e); }
    /// Whether a point of another line than `line` lies within r of p, or one of `line` whose
    /// arc position differs from `arc` by more than `self_gap`.
    bool near(dvec2 p, double r, std::size_t line, double arc, double self_gap) const {
        const int ci = coord(p.x), cj = coord(p.y);
        const int reach = static_cast<int>(std::ceil(r / cell_));
        for (int j = cj - reach; j <= cj + reach; ++j)
            for (int i = ci - reach; i <= ci + reach; ++i) {
                if (i < 0 || j < 0 || i >= n_ || j >= n_) continue;
                for (const Entry& e : cells_[static_cast<std::size_t>(j * n_ + i)]) {
                    const dvec2 d = e.p - p;
                    if (d.x * d.x + d.y * d.y >= r * r) continue;
                    if (e.line != line || std::fabs(e.arc - arc) > self_gap) return true;
                }
            }
        return false;
    }
    void remove_line(std::size_t line) {
        for (auto& c : cells_)
            c.erase(
                std::remove_if(c.begin(), c.end(), [&](const Entry& e) { return e.line == line; }),
                c.end());
    }

  private:
    int coord(double x) const {
        return std::clamp(static_cast<int>(std::floor(x / cell_)) + 1, 0, n_ - 1);
    }
    std::size_t index(dvec2 p) const {
        return static_cast<std::size_t>(coord(p.y) * n_ + coord(p.x));
    }
    double cell_;
    int n_;
    std::vector<std::vector<Entry>> cells_;
};

}  // namespace

SpringLaw::SpringLaw(const sim::Ensemble& e, std::size_t i)
    : law_(e.force ? e.force : sim::ForceLaw::make("linear")),
      x_(spring_variables(e, i, 0, 0, 0)),
      m_(e.m[i]) {}

double SpringLaw::force(double t, double q, double v) const {
    x_[sim::kSlotT] = t, x_[sim::kSlotQ] = q, x_[sim::kSlotV] = v;
    return sim::evaluate(*law_->tree(), x_);
}

dvec2 SpringLaw::rate(double t, double q, double v) const { return {v, force(t, q, v) / m_}; }

std::optional<double> SpringLaw::potential(double q) const {
    if (law_->preset() != sim::ForcePreset::expression) return law_->potential(q, x_);
    // an expression's V is a quadrature: grid columns and vertical edges share their q
    if (const auto it = potential_cache_.find(q); it != potential_cache_.end()) return it->second;
    const std::optional<double> p = law_->potential(q, x_);
    if (potential_cache_.size() > 1000000) potential_cache_.clear();
    potential_cache_.emplace(q, p);
    return p;
}

std::optional<double> SpringLaw::energy(double q, double v) const {
    const std::optional<double> p = potential(q);
    if (!p) return std::nullopt;
    return 0.5 * m_ * v * v + *p;
}

std::vector<dvec2> level_set(const std::function<double(double, double)>& g, const PhaseWindow& w,
                             int nx, int ny, double level) {
    const auto X = [&](int i) { return w.q0 + (w.q1 - w.q0) * i / (nx - 1); };
    const auto Y = [&](int j) { return w.v0 + (w.v1 - w.v0) * j / (ny - 1); };
    std::vector<double> val(static_cast<std::size_t>(nx * ny));
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            val[static_cast<std::size_t>(j * nx + i)] = g(X(i), Y(j)) - level;
    const auto V = [&](int i, int j) { return val[static_cast<std::size_t>(j * nx + i)]; };
    const std::size_t horizontal = static_cast<std::size_t>((nx - 1) * ny);
    std::unordered_map<std::size_t, dvec2> at;
    // the crossing on the edge from grid node (i, j) rightwards (right) or upwards
    auto crossing = [&](int i, int j, bool right) -> std::size_t {
        const std::size_t id = right ? static_cast<std::size_t>(j * (nx - 1) + i)
                                     : horizontal + static_cast<std::size_t>(j * nx + i);
        if (at.count(id)) return id;
        const double ha = V(i, j), hb = right ? V(i + 1, j) : V(i, j + 1);
        if (right) {
            const double y = Y(j);
            const double x =
                edge_root([&](double s) { return g(s, y) - level; }, X(i), X(i + 1), ha, hb);
            at[id] = {x, y};
        } else {
            const double x = X(i);
            const double y =
                edge_root([&](double s) { return g(x, s) - level; }, Y(j), Y(j + 1), ha, hb);
            at[id] = {x, y};
        }
        return id;
    };
    std::vector<std::pair<std::size_t, std::size_t>> segs;
    for (int j = 0; j + 1 < ny; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const double c[4] = {V(i, j), V(i + 1, j), V(i + 1, j + 1), V(i, j + 1)};
            if (!std::all_of(c, c + 4, [](double x) { return std::isfinite(x); })) continue;
            bool up[4];
            for (int k = 0; k < 4; ++k) up[k] = c[k] >= 0;
            // edges 0 bottom, 1 right, 2 top, 3 left
            bool cut[4];
            for (int k = 0; k < 4; ++k) cut[k] = up[k] != up[(k + 1) % 4];
            const int n_cut = cut[0] + cut[1] + cut[2] + cut[3];
            if (n_cut == 0) continue;
            auto edge = [&](int k) {
                switch (k) {
                    case 0:
                        return crossing(i, j, true);
                    case 1:
                        return crossing(i + 1, j, false);
                    case 2:
                        return crossing(i, j + 1, true);
                    default:
                        return crossing(i, j, false);
                }
            };
            if (n_cut == 2) {
                int a = -1, b = -1;
                for (int k = 0; k < 4; ++k)
                    if (cut[k]) (a < 0 ? a : b) = k;
                segs.push_back({edge(a), edge(b)});
                continue;
            }
            // a saddle cell: the centre decides which corners the level cuts off
            const double centre = g(0.5 * (X(i) + X(i + 1)), 0.5 * (Y(j) + Y(j + 1))) - level;
            const bool centre_up = centre >= 0;
            // corner k lies between edges k - 1 and k; cut off the corners unlike the centre
            for (int k = 0; k < 4; ++k)
                if (up[k] != centre_up) segs.push_back({edge((k + 3) % 4), edge(k)});
        }
    return join_segments(segs, at);
}

Nullclines nullclines(const SpringLaw& law, double t, const PhaseWindow& w, int nx, int ny) {
    Nullclines out;
    out.v_zero = {{w.q0, 0}, {w.q1, 0}};
    out.f_zero = level_set([&](double q, double v) { return law.force(t, q, v); }, w, nx, ny, 0);
    return out;
}

std::vector<std::vector<dvec2>> streamlines(const SpringLaw& law, double t, const PhaseWindow& w,
                                            const StreamlineParams& prm) {
    const double sq = w.q1 - w.q0, sv = w.v1 - w.v0;
    const double d_sep = prm.separation, d_test = prm.separation * prm.stop_ratio;
    const double self_gap = 3 * d_sep;
    // the unit direction of the field at a point of the unit square; zero at a rest point
    auto dir = [&](dvec2 u) -> dvec2 {
        const dvec2 r = law.rate(t, w.q0 + u.x * sq, w.v0 + u.y * sv);
        const dvec2 d{r.x / sq, r.y / sv};
        const double n = std::hypot(d.x, d.y);
        if (!(n > 1e-12) || !std::isfinite(n)) return {0, 0};
        return d / n;
    };
    auto inside = [](dvec2 u) { return u.x >= 0 && u.x <= 1 && u.y >= 0 && u.y <= 1; };
    PointGrid grid(d_sep);
    std::vector<std::vector<dvec2>> lines_u;
    auto trace = [&](dvec2 seed, std::size_t id) {
        std::vector<dvec2> halves[2];
        for (int side = 0; side < 2; ++side) {
            const double sign = side == 0 ? 1 : -1;
            dvec2 p = seed, last_d = dir(seed) * sign;
            double arc = 0;
            for (std::size_t n = 0; n < prm.max_points; ++n) {
                const dvec2 d1 = dir(p) * sign;
                if (d1 == dvec2{0, 0}) break;
                const dvec2 d2 = dir(p + d1 * (0.5 * prm.step)) * sign;
                if (d2 == dvec2{0, 0} || d2.x * last_d.x + d2.y * last_d.y < 0) break;
                const dvec2 next = p + d2 * prm.step;
                arc += prm.step;
                const double a = sign * arc;
                if (!inside(next) || grid.near(next, d_test, id, a, self_gap)) break;
                grid.add({next, id, a});
                halves[side].push_back(next);
                p = next, last_d = d2;
            }
        }
        std::vector<dvec2> line(halves[1].rbegin(), halves[1].rend());
        line.push_back(seed);
        line.insert(line.end(), halves[0].begin(), halves[0].end());
        return line;
    };
    std::deque<dvec2> queue{{0.5, 0.5}};
    std::vector<dvec2> grid_seeds;
    const int g = static_cast<int>(std::floor(1 / d_sep));
    for (int j = 0; j < g; ++j)
        for (int i = 0; i < g; ++i) grid_seeds.push_back({(i + 0.5) / g, (j + 0.5) / g});
    std::size_t next_grid = 0;
    while (lines_u.size() < prm.max_lines) {
        dvec2 seed;
        if (!queue.empty()) {
            seed = queue.front();
            queue.pop_front();
        } else if (next_grid < grid_seeds.size()) {
            seed = grid_seeds[next_grid++];
        } else {
            break;
        }
        const std::size_t id = lines_u.size();
        if (!inside(seed) || dir(seed) == dvec2{0, 0} ||
            grid.near(seed, d_sep, id, 0, std::numeric_limits<double>::infinity()))
            continue;
        grid.add({seed, id, 0});
        std::vector<dvec2> line = trace(seed, id);
        if (line.size() < 3) {
            grid.remove_line(id);
            continue;
        }
        // new seeds beside the line, every separation along it
        const std::size_t every =
            std::max<std::size_t>(1, static_cast<std::size_t>(d_sep / prm.step));
        for (std::size_t k = 0; k + 1 < line.size(); k += every) {
            const dvec2 d = line[k + 1] - line[k];
            const double n = std::hypot(d.x, d.y);
            if (!(n > 0)) continue;
            const dvec2 normal{-d.y / n, d.x / n};
            queue.push_back(line[k] + normal * d_sep);
            queue.push_back(line[k] - normal * d_sep);
        }
        lines_u.push_back(std::move(line));
    }
    std::vector<std::vector<dvec2>> out;
    out.reserve(lines_u.size());
    for (const auto& line : lines_u) {
        std::vector<dvec2> l;
        l.reserve(line.size());
        for (const dvec2 u : line) l.push_back({w.q0 + u.x * sq, w.v0 + u.y * sv});
        out.push_back(std::move(l));
    }
    return out;
}

std::vector<double> energy_levels(const SpringLaw& law, const PhaseWindow& w, int count) {
    if (!law.energy(0, 0)) return {};
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const int n = 64;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double e =
                *law.energy(w.q0 + (w.q1 - w.q0) * i / (n - 1), w.v0 + (w.v1 - w.v0) * j / (n - 1));
            if (std::isfinite(e)) lo = std::min(lo, e), hi = std::max(hi, e);
        }
    std::vector<double> out;
    if (!(hi > lo)) return out;
    for (int j = 1; j <= count; ++j) {
        const double s = static_cast<double>(j) / (count + 1);
        out.push_back(lo + (hi - lo) * s * s);
    }
    return out;
}

std::vector<dvec2> energy_level_set(const SpringLaw& law, const PhaseWindow& w, double level,
                                    int nx, int ny) {
    if (!law.energy(0, 0)) return {};
    return level_set([&](double q, double v) { return *law.energy(q, v); }, w, nx, ny, level);
}

std::vector<Separatrix> separatrices(const sim::Ensemble& e, std::size_t i, const PhaseWindow& w,
                                     int nx, int ny) {
    const SpringLaw law(e, i);
    std::vector<Separatrix> out;
    if (!law.energy(0, 0)) return out;
    for (const Equilibrium& eq : equilibria(e, i, w.q0, w.q1)) {
        if (eq.kind != EquilibriumKind::saddle) continue;
        const double en = *law.energy(eq.q, 0);
        auto same = std::find_if(out.begin(), out.end(), [&](const Separatrix& s) {
            return std::fabs(s.energy - en) <= 1e-9 * (1 + std::fabs(en));
        });
        if (same != out.end()) {
            same->saddles.push_back(eq.q);
            continue;
        }
        out.push_back({en, {eq.q}, {}});
    }
    for (Separatrix& s : out) s.points = energy_level_set(law, w, s.energy, nx, ny);
    return out;
}

double wrap_angle(double q) {
    const double r = std::remainder(q, 2 * std::numbers::pi);
    return r <= -std::numbers::pi ? r + 2 * std::numbers::pi : r;
}

std::vector<dvec2> wrap_orbit(const std::vector<dvec2>& orbit) {
    std::vector<dvec2> out;
    out.reserve(orbit.size());
    for (std::size_t s = 0; s < orbit.size(); ++s) {
        const dvec2 p{wrap_angle(orbit[s].x), orbit[s].y};
        if (!out.empty() && std::isfinite(p.x) && std::isfinite(out.back().x) &&
            std::fabs(p.x - out.back().x) > std::numbers::pi)
            out.push_back({kNaN, kNaN});
        out.push_back(std::isfinite(orbit[s].x) ? p : orbit[s]);
    }
    return out;
}

namespace {

/// RK4 steps of the law from (q, v) at t: `steps` of dt.
void rk4(const SpringLaw& law, double& t, double& q, double& v, double dt, std::int64_t steps) {
    for (std::int64_t n = 0; n < steps; ++n) {
        const dvec2 k1 = law.rate(t, q, v);
        const dvec2 k2 = law.rate(t + dt / 2, q + dt / 2 * k1.x, v + dt / 2 * k1.y);
        const dvec2 k3 = law.rate(t + dt / 2, q + dt / 2 * k2.x, v + dt / 2 * k2.y);
        const dvec2 k4 = law.rate(t + dt, q + dt * k3.x, v + dt * k3.y);
        q += dt / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
        v += dt / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
        t += dt;
    }
}

}  // namespace

Reference reference_solution(const sim::Ensemble& e, std::size_t i, double q0, double v0,
                             double duration, const PhaseWindow& w, const ReferenceParams& prm) {
    const SpringLaw law(e, i);
    const std::size_t samples = std::max<std::size_t>(prm.samples, 2);
    const double sample_dt = duration / static_cast<double>(samples - 1);
    auto per = static_cast<std::int64_t>(std::ceil(sample_dt / prm.dt_start - 1e-9));
    per = std::max<std::int64_t>(per, 1);
    auto orbit = [&](std::int64_t steps_per_sample) {
        std::vector<dvec2> out{{q0, v0}};
        double t = 0, q = q0, v = v0;
        const double dt = sample_dt / static_cast<double>(steps_per_sample);
        for (std::size_t s = 1; s < samples; ++s) {
            rk4(law, t, q, v, dt, steps_per_sample);
            t = sample_dt * static_cast<double>(s);  // no drift of the sample times
            out.push_back({q, v});
        }
        return out;
    };
    Reference ref;
    std::vector<dvec2> coarse = orbit(per);
    const double sq = w.q1 - w.q0, sv = w.v1 - w.v0;
    for (int h = 0; h < prm.max_halvings; ++h) {
        if (static_cast<double>(per) * 2 * static_cast<double>(samples - 1) > prm.max_steps) break;
        std::vector<dvec2> fine = orbit(per * 2);
        double dev = 0;
        for (std::size_t s = 0; s < samples; ++s) {
            const dvec2 d = fine[s] - coarse[s];
            const double x = std::max(std::fabs(d.x) / sq, std::fabs(d.y) / sv);
            dev = std::isfinite(x) ? std::max(dev, x) : std::numeric_limits<double>::infinity();
        }
        per *= 2;
        coarse = std::move(fine);
        ref.deviation = dev;
        if (dev <= prm.tolerance) {
            ref.converged = true;
            break;
        }
    }
    ref.orbit = std::move(coarse);
    ref.dt = sample_dt / static_cast<double>(per);
    return ref;
}

std::vector<dvec2> poincare_section(const sim::Ensemble& e, std::size_t i, double q0, double v0,
                                    double omega, std::size_t skip, std::size_t count,
                                    int steps_per_period) {
    const SpringLaw law(e, i);
    const double period = 2 * std::numbers::pi / omega;
    const double dt = period / steps_per_period;
    double t = 0, q = q0, v = v0;
    std::vector<dvec2> out;
    for (std::size_t n = 0; n < skip + count; ++n) {
        if (n >= skip) out.push_back({q, v});
        rk4(law, t, q, v, dt, steps_per_period);
        t = period * static_cast<double>(n + 1);
    }
    return out;
}

}  // namespace phasespace::analysis

#include "sim/initial_conditions.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "core/error.h"
#include "core/format.h"
#include "core/huge_pages.h"
#include "core/text.h"

namespace phasespace::sim {
namespace {

/// Largest number of points a generator accepts (2 GiB of points), checked before allocating.
constexpr std::size_t kMaxPoints = std::size_t{1} << 27;

void check_count(std::size_t n, const char* what) {
    if (n == 0) throw InvalidInput(std::string(what) + ": the number of points must be >= 1");
    if (n > kMaxPoints) {
        throw InvalidInput(std::string(what) + ": " + std::to_string(n) +
                           " points is too many (at most 2^27)");
    }
}

double lerp(double a, double b, std::size_t i, std::size_t n) {
    return n == 1 ? 0.5 * (a + b)
                  : a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
}

double to_double(std::string_view field, std::string_view spec, const char* name) {
    double x = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), x);
    if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
        throw InvalidInput("'" + std::string(spec) + "': " + name + " '" + std::string(field) +
                           "' is not a number");
    }
    if (!std::isfinite(x)) {
        throw InvalidInput("'" + std::string(spec) + "': " + name + " = " + std::string(field) +
                           " must be finite");
    }
    return x;
}

std::uint64_t to_count(std::string_view field, std::string_view spec, const char* name) {
    std::uint64_t n = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), n);
    if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
        throw InvalidInput("'" + std::string(spec) + "': " + name + " '" + std::string(field) +
                           "' is not a non-negative integer");
    }
    return n;
}

}  // namespace

std::vector<PhasePoint> grid_points(std::size_t nq, std::size_t nv, const PhaseBox& box) {
    check_count(nq, "grid (q)");
    check_count(nv, "grid (v)");
    if (nq > kMaxPoints / nv) throw InvalidInput("grid: too many points (at most 2^27)");
    std::vector<PhasePoint> out;
    out.reserve(nq * nv);
    for (std::size_t j = 0; j < nv; ++j)
        for (std::size_t i = 0; i < nq; ++i)
            out.push_back({lerp(box.q_min, box.q_max, i, nq), lerp(box.v_min, box.v_max, j, nv)});
    return out;
}

std::vector<PhasePoint> ring_points(std::size_t n, PhasePoint centre, double rq, double rv) {
    check_count(n, "ring");
    std::vector<PhasePoint> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
        out.push_back({centre.q + rq * std::cos(a), centre.v + rv * std::sin(a)});
    }
    return out;
}

std::vector<PhasePoint> disk_points(std::size_t n, PhasePoint centre, double rq, double rv) {
    check_count(n, "disk");
    const double golden_angle = std::numbers::pi * (3 - std::sqrt(5.0));
    std::vector<PhasePoint> out;
    out.reserve(n);
    core::advise_huge_pages(out.data(), n * sizeof(PhasePoint));
    for (std::size_t i = 0; i < n; ++i) {
        const double r = std::sqrt((static_cast<double>(i) + 0.5) / static_cast<double>(n));
        const double a = golden_angle * static_cast<double>(i);
        out.push_back({centre.q + rq * r * std::cos(a), centre.v + rv * r * std::sin(a)});
    }
    return out;
}

std::vector<PhasePoint> segment_points(std::size_t n, PhasePoint a, PhasePoint b) {
    check_count(n, "line");
    std::vector<PhasePoint> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double s = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
        out.push_back({a.q + (b.q - a.q) * s, a.v + (b.v - a.v) * s});
    }
    return out;
}

std::vector<PhasePoint> random_points(std::size_t n, std::uint64_t seed, const PhaseBox& box) {
    check_count(n, "random");
    std::mt19937_64 rng(seed);
    // 53 random bits -> [0, 1), independent of the standard library's distributions
    auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    std::vector<PhasePoint> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double u = unit(), w = unit();
        out.push_back(
            {box.q_min + (box.q_max - box.q_min) * u, box.v_min + (box.v_max - box.v_min) * w});
    }
    return out;
}

double default_radius_v(double radius, double m, double k) { return radius * std::sqrt(k / m); }

std::vector<PhasePoint> parse_initial_conditions(std::string_view spec, PhasePoint centre, double m,
                                                 double k, std::size_t max_points) {
    const std::vector<std::string_view> f = split(spec, ':');
    const std::string_view kind = f[0];
    auto need = [&](std::size_t lo, std::size_t hi, const char* form) {
        if (f.size() < lo || f.size() > hi) {
            throw InvalidInput("ensemble '" + std::string(spec) + "': expected " + form);
        }
    };
    auto num = [&](std::size_t i, const char* name) { return to_double(f[i], spec, name); };
    auto at_most = [&](double n) {
        if (n > static_cast<double>(max_points)) {
            throw InvalidInput("ensemble '" + std::string(spec) + "': " + format_count(n) +
                               " points, over the " +
                               format_count(static_cast<double>(max_points)) +
                               " the memory budget allows; use fewer points or raise the budget");
        }
    };
    auto count = [&](std::size_t i, const char* name) {
        const auto n = static_cast<std::size_t>(to_count(f[i], spec, name));
        at_most(static_cast<double>(n));
        return n;
    };
    auto radius = [&](std::size_t i, const char* name) {
        const double r = num(i, name);
        if (!(r >= 0)) {
            throw InvalidInput("ensemble '" + std::string(spec) + "': " + name + " = " +
                               format_number(r) + " must be >= 0");
        }
        return r;
    };
    auto box = [&](std::size_t i) {
        PhaseBox b{num(i, "QMIN"), num(i + 1, "QMAX"), num(i + 2, "VMIN"), num(i + 3, "VMAX")};
        if (!(b.q_min <= b.q_max && b.v_min <= b.v_max)) {
            throw InvalidInput("ensemble '" + std::string(spec) +
                               "': the box needs QMIN <= QMAX and VMIN <= VMAX");
        }
        return b;
    };
    if (kind == "single") {
        need(1, 1, "'single'");
        return {centre};
    }
    if (kind == "ring" || kind == "disk") {
        need(3, 4, "ring|disk:N:RADIUS[:RADIUS_V]");
        const std::size_t n = count(1, "N");
        const double rq = radius(2, "RADIUS");
        const double rv = f.size() == 4 ? radius(3, "RADIUS_V") : default_radius_v(rq, m, k);
        if (!std::isfinite(rv)) {
            throw InvalidInput("ensemble '" + std::string(spec) +
                               "': RADIUS x sqrt(k/m) of the first spring is not finite; give "
                               "RADIUS_V");
        }
        return kind == "ring" ? ring_points(n, centre, rq, rv) : disk_points(n, centre, rq, rv);
    }
    if (kind == "grid") {
        need(7, 7, "grid:NQ:NV:QMIN:QMAX:VMIN:VMAX");
        at_most(static_cast<double>(count(1, "NQ")) * static_cast<double>(count(2, "NV")));
        return grid_points(count(1, "NQ"), count(2, "NV"), box(3));
    }
    if (kind == "line") {
        need(6, 6, "line:N:QA:VA:QB:VB");
        return segment_points(count(1, "N"), {num(2, "QA"), num(3, "VA")},
                              {num(4, "QB"), num(5, "VB")});
    }
    if (kind == "random") {
        need(7, 7, "random:N:SEED:QMIN:QMAX:VMIN:VMAX");
        return random_points(count(1, "N"), to_count(f[2], spec, "SEED"), box(3));
    }
    throw InvalidInput("ensemble '" + std::string(spec) +
                       "': unknown kind (expected single, ring, disk, grid, line or random)");
}

std::vector<double> parse_parameter_values(std::string_view spec, std::string_view what,
                                           std::size_t max_values) {
    const std::string label = std::string(what) + " '" + std::string(spec) + "'";
    auto num = [&](std::string_view field) {
        double x = 0;
        const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), x);
        if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
            throw InvalidInput(label + ": '" + std::string(field) + "' is not a number");
        }
        return x;
    };
    if (spec.starts_with("lin:") || spec.starts_with("log:")) {
        const std::vector<std::string_view> f = split(spec, ':');
        if (f.size() != 4) throw InvalidInput(label + ": expected lin:A:B:N or log:A:B:N");
        const double a = num(f[1]), b = num(f[2]);
        const std::uint64_t n = to_count(f[3], spec, "N");
        if (n == 0 || n > kMaxPoints) throw InvalidInput(label + ": N must be between 1 and 2^36");
        if (n > max_values) {
            throw InvalidInput(label + ": " + std::to_string(n) + " values, over the " +
                               std::to_string(max_values) +
                               " the memory budget allows; use fewer values or raise the budget");
        }
        const bool geometric = f[0] == "log";
        if (geometric && !(a > 0 && b > 0)) {
            throw InvalidInput(label + ": log spacing needs A > 0 and B > 0");
        }
        std::vector<double> out;
        out.reserve(n);
        for (std::uint64_t i = 0; i < n; ++i) {
            const double s = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
            out.push_back(geometric ? a * std::pow(b / a, s) : a + (b - a) * s);
        }
        return out;
    }
    std::vector<double> out;
    for (std::string_view field : split(spec, ',')) out.push_back(num(field));
    return out;
}

Ensemble make_ensemble(const std::vector<PhasePoint>& states, const std::vector<double>& m,
                       const std::vector<double>& k, const std::vector<double>& c,
                       std::size_t memory_budget) {
    if (states.empty() || m.empty() || k.empty() || c.empty()) {
        throw InvalidInput("the ensemble has no springs (an empty list of states, m, k or c)");
    }
    const double n = static_cast<double>(states.size()) * static_cast<double>(m.size()) *
                     static_cast<double>(k.size()) * static_cast<double>(c.size());
    if (ensemble_bytes(n) > static_cast<double>(memory_budget)) {
        throw InvalidInput("an ensemble of " + format_count(n) + " springs needs " +
                           format_bytes(ensemble_bytes(n)) + ", over the memory budget of " +
                           format_bytes(static_cast<double>(memory_budget)) +
                           "; use fewer initial states or parameter values");
    }
    Ensemble e;
    e.reserve(static_cast<std::size_t>(n));
    for (const PhasePoint& p : states)
        for (double mi : m)
            for (double ki : k)
                for (double ci : c) e.add(p.q, p.v, mi, ki, ci);
    return e;
}

Ensemble make_ensemble(const std::vector<PhasePoint>& states, const std::vector<double>& m,
                       const std::vector<double>& k, const std::vector<double>& c,
                       const ForcePtr& force, const std::vector<std::vector<double>>& params,
                       std::size_t memory_budget) {
    if (!force || force->is_linear()) return make_ensemble(states, m, k, c, memory_budget);
    if (params.size() != force->params().size()) {
        throw InvalidInput("the force law " + force->name() + " has " +
                           std::to_string(force->params().size()) + " parameters, got values for " +
                           std::to_string(params.size()));
    }
    double combos = 1;
    for (std::size_t j = 0; j < params.size(); ++j) {
        if (params[j].empty()) {
            throw InvalidInput("parameter " + force->params()[j].name + " has no values");
        }
        combos *= static_cast<double>(params[j].size());
    }
    const double n = static_cast<double>(states.size()) * static_cast<double>(m.size()) *
                     static_cast<double>(k.size()) * static_cast<double>(c.size()) * combos;
    const double bytes =
        ensemble_bytes(n) + n * static_cast<double>(params.size()) * sizeof(double);
    if (bytes > static_cast<double>(memory_budget)) {
        throw InvalidInput("an ensemble of " + format_count(n) + " springs needs " +
                           format_bytes(bytes) + ", over the memory budget of " +
                           format_bytes(static_cast<double>(memory_budget)) +
                           "; use fewer initial states or parameter values");
    }
    const Ensemble base = make_ensemble(states, m, k, c, memory_budget);
    const auto per = static_cast<std::size_t>(combos);
    Ensemble e;
    e.reserve(base.size() * per);
    e.force = force;
    e.p.assign(params.size(), {});
    for (auto& col : e.p) col.reserve(base.size() * per);
    for (std::size_t i = 0; i < base.size(); ++i) {
        for (std::size_t combo = 0; combo < per; ++combo) {
            e.add(base.q[i], base.v[i], base.m[i], base.k[i], base.c[i]);
            std::size_t rest = combo;
            for (std::size_t j = params.size(); j-- > 0;) {
                e.p[j].push_back(params[j][rest % params[j].size()]);
                rest /= params[j].size();
            }
        }
    }
    return e;
}

}  // namespace phasespace::sim

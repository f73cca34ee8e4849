#include "sim/schemes/butcher.h"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/text.h"
#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

constexpr int kMaxStages = 16;

std::string_view trim(std::string_view s) { return phasespace::trim(s, " "); }

double parse_number(std::string_view text, std::string_view spec) {
    text = trim(text);
    auto fail = [&] {
        return InvalidInput("tableau '" + std::string(spec) + "': '" + std::string(text) +
                            "' is not a number or fraction");
    };
    const std::size_t slash = text.find('/');
    auto parse = [&](std::string_view s) {
        double x = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
        if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x)) {
            throw fail();
        }
        return x;
    };
    if (slash == std::string_view::npos) return parse(text);
    const double den = parse(text.substr(slash + 1));
    if (den == 0) throw fail();
    return parse(text.substr(0, slash)) / den;
}

/// Explicit RK kernel driven by a tableau of S stages (fixed at compile time, so the stage
/// loops unroll and the stages stay in registers). Zero coefficients are not skipped: for
/// finite values x + 0 * k == x exactly, so the sums equal those of the hand-written schemes.
template <int S>
struct Tableau {
    template <class T>
    struct Kernel {
        std::array<double, S * S> a{};
        std::array<double, S> b{};
        struct Coeffs {
            T nw2, g;  // -k/m, c/m
            Scalar<T> dt;
        };
        Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {-w2, g, dt}; }
        template <class D>
        void step(T& q, T& v, const Coeffs& c) const {
            T kv[S], kq[S];
#pragma GCC unroll 16
            for (int i = 0; i < S; ++i) {
                T vi = v, qi = q;
                if (i > 0) {
                    T dv = a[static_cast<std::size_t>(i * S)] * kv[0];
                    T dq = a[static_cast<std::size_t>(i * S)] * kq[0];
#pragma GCC unroll 16
                    for (int j = 1; j < i; ++j) {
                        dv = dv + a[static_cast<std::size_t>(i * S + j)] * kv[j];
                        dq = dq + a[static_cast<std::size_t>(i * S + j)] * kq[j];
                    }
                    vi = v + c.dt * dv;
                    qi = q + c.dt * dq;
                }
                kv[i] = acceleration<D>(qi, vi, c.nw2, c.g);
                kq[i] = vi;
            }
            T dv = b[0] * kv[0], dq = b[0] * kq[0];
#pragma GCC unroll 16
            for (int i = 1; i < S; ++i) {
                dv = dv + b[static_cast<std::size_t>(i)] * kv[i];
                dq = dq + b[static_cast<std::size_t>(i)] * kq[i];
            }
            v = v + c.dt * dv;
            q = q + c.dt * dq;
        }
    };
};

template <int S>
std::unique_ptr<Scheme> make_fixed(SchemeInfo info, const ButcherTableau& t) {
    typename Tableau<S>::template Kernel<Pack> k;
    typename Tableau<S>::template Kernel<Real> r;
    for (int i = 0; i < S; ++i) {
        k.b[static_cast<std::size_t>(i)] = r.b[static_cast<std::size_t>(i)] =
            t.b[static_cast<std::size_t>(i)];
        for (int j = 0; j < S; ++j)
            k.a[static_cast<std::size_t>(i * S + j)] = r.a[static_cast<std::size_t>(i * S + j)] =
                t.at(i, j);
    }
    return std::make_unique<TileScheme<Tableau<S>::template Kernel>>(std::move(info), k, r);
}

/// The kernel for `stages` stages, 1 to kMaxStages.
template <int S = 1>
std::unique_ptr<Scheme> make_kernel(int stages, SchemeInfo info, const ButcherTableau& t) {
    if constexpr (S <= kMaxStages) {
        if (stages == S) return make_fixed<S>(std::move(info), t);
        return make_kernel<S + 1>(stages, std::move(info), t);
    } else {
        throw InvalidInput("tableau with " + std::to_string(stages) + " stages: at most " +
                           std::to_string(kMaxStages) + " are supported");
    }
}

}  // namespace

ButcherTableau parse_butcher_tableau(std::string_view spec) {
    const std::size_t colon = spec.rfind(':');
    if (colon == std::string_view::npos) {
        throw InvalidInput("tableau '" + std::string(spec) +
                           "': expected 'A-rows:b', e.g. '1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6'");
    }
    ButcherTableau t;
    for (std::string_view w : split(spec.substr(colon + 1), ','))
        t.b.push_back(parse_number(w, spec));
    t.stages = static_cast<int>(t.b.size());
    if (t.stages > kMaxStages) {
        throw InvalidInput("tableau '" + std::string(spec) + "': " + std::to_string(t.stages) +
                           " stages, at most " + std::to_string(kMaxStages) + " are supported");
    }
    t.a.assign(static_cast<std::size_t>(t.stages * t.stages), 0.0);
    const std::string_view rows_text = trim(spec.substr(0, colon));
    const std::vector<std::string_view> rows =
        rows_text.empty() ? std::vector<std::string_view>{} : split(rows_text, ';');
    if (static_cast<int>(rows.size()) != t.stages - 1) {
        throw InvalidInput("tableau '" + std::string(spec) + "': " + std::to_string(t.stages) +
                           " weights need " + std::to_string(t.stages - 1) + " rows of A, got " +
                           std::to_string(rows.size()));
    }
    for (int i = 1; i < t.stages; ++i) {
        const std::vector<std::string_view> entries =
            split(rows[static_cast<std::size_t>(i - 1)], ',');
        if (static_cast<int>(entries.size()) != i) {
            throw InvalidInput("tableau '" + std::string(spec) + "': row " + std::to_string(i) +
                               " of A needs " + std::to_string(i) + " entries, got " +
                               std::to_string(entries.size()));
        }
        for (int j = 0; j < i; ++j) {
            t.a[static_cast<std::size_t>(i * t.stages + j)] =
                parse_number(entries[static_cast<std::size_t>(j)], spec);
        }
    }
    return t;
}

int butcher_order(const ButcherTableau& t) {
    const int s = t.stages;
    std::vector<double> c(static_cast<std::size_t>(s), 0.0);
    for (int i = 0; i < s; ++i)
        for (int j = 0; j < i; ++j) c[static_cast<std::size_t>(i)] += t.at(i, j);
    auto sum = [&](auto term) {
        double total = 0;
        for (int i = 0; i < s; ++i) total += term(i);
        return total;
    };
    auto b = [&](int i) { return t.b[static_cast<std::size_t>(i)]; };
    auto ci = [&](int i) { return c[static_cast<std::size_t>(i)]; };
    auto ac = [&](int i, auto f) {  // sum_j a_ij f(j)
        double total = 0;
        for (int j = 0; j < i; ++j) total += t.at(i, j) * f(j);
        return total;
    };
    auto near = [](double x, double want) { return std::abs(x - want) <= 1e-12; };
    if (!near(sum([&](int i) { return b(i); }), 1.0)) return 0;
    if (!near(sum([&](int i) { return b(i) * ci(i); }), 0.5)) return 1;
    if (!near(sum([&](int i) { return b(i) * ci(i) * ci(i); }), 1.0 / 3) ||
        !near(sum([&](int i) { return b(i) * ac(i, ci); }), 1.0 / 6)) {
        return 2;
    }
    auto acc = [&](int j) { return ac(j, ci); };
    if (!near(sum([&](int i) { return b(i) * ci(i) * ci(i) * ci(i); }), 0.25) ||
        !near(sum([&](int i) { return b(i) * ci(i) * ac(i, ci); }), 1.0 / 8) ||
        !near(sum([&](int i) { return b(i) * ac(i, [&](int j) { return ci(j) * ci(j); }); }),
              1.0 / 12) ||
        !near(sum([&](int i) { return b(i) * ac(i, acc); }), 1.0 / 24)) {
        return 3;
    }
    return 4;
}

ForceMethod runge_kutta_method(const ButcherTableau& tableau) {
    return {.kind = ForceMethod::Kind::runge_kutta,
            .stages = tableau.stages,
            .a = tableau.a,
            .b = tableau.b};
}

std::unique_ptr<Scheme> make_explicit_runge_kutta(std::string name, std::string title,
                                                  const ButcherTableau& tableau, int color_slot) {
    const int order = butcher_order(tableau);
    if (order < 1) {
        throw InvalidInput("tableau '" + name + "': weights b must sum to 1 (consistency)");
    }
    SchemeInfo info{.name = std::move(name),
                    .title = std::move(title),
                    .order = order,
                    .implicit = false,
                    .symplectic = false,
                    .force_evaluations = tableau.stages,
                    .stages = tableau.stages,
                    .damping = "explicit: the force -k q - c v at every stage",
                    .color_slot = color_slot,
                    .method = runge_kutta_method(tableau)};
    return make_kernel(tableau.stages, std::move(info), tableau);
}

}  // namespace phasespace::sim

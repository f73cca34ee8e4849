#include "analysis/force_analysis.h"

#include <cmath>
#include <complex>

#include "sim/force_step.h"

namespace phasespace::analysis {

std::vector<double> spring_variables(const sim::Ensemble& e, std::size_t i, double t, double q,
                                     double v) {
    std::vector<double> x = {t, q, v, e.m[i], e.k[i], e.c[i]};
    for (const std::vector<double>& col : e.p) x.push_back(col[i]);
    return x;
}

std::optional<double> spring_energy(const sim::Ensemble& e, std::size_t i, double q, double v) {
    if (!e.general_force()) return 0.5 * e.m[i] * v * v + 0.5 * e.k[i] * q * q;
    const std::optional<double> potential = e.force->potential(q, spring_variables(e, i, 0, q, 0));
    if (!potential) return std::nullopt;
    return 0.5 * e.m[i] * v * v + *potential;
}

std::string_view equilibrium_name(EquilibriumKind kind) {
    switch (kind) {
        case EquilibriumKind::centre:
            return "centre";
        case EquilibriumKind::saddle:
            return "saddle";
        case EquilibriumKind::stable_focus:
            return "stable focus";
        case EquilibriumKind::unstable_focus:
            return "unstable focus";
        case EquilibriumKind::stable_node:
            return "stable node";
        case EquilibriumKind::unstable_node:
            return "unstable node";
        case EquilibriumKind::degenerate:
            break;
    }
    return "degenerate";
}

std::vector<Equilibrium> equilibria(const sim::Ensemble& e, std::size_t i, double q_min,
                                    double q_max) {
    std::vector<Equilibrium> out;
    if (e.force && e.force->depends_on_t()) return out;
    const sim::ForcePtr law = e.force ? e.force : sim::ForceLaw::make("linear");
    std::vector<double> x = spring_variables(e, i, 0, 0, 0);
    auto f = [&](double q) {
        x[sim::kSlotQ] = q;
        return sim::evaluate(*law->tree(), x);
    };
    constexpr int kIntervals = 4096;
    auto add = [&](double q) {
        if (!out.empty() && std::fabs(out.back().q - q) <= 1e-9 * (1 + std::fabs(q))) return;
        x[sim::kSlotQ] = q;
        Equilibrium eq;
        eq.q = q;
        eq.fq = sim::evaluate(*law->tree_dq(), x);
        eq.fv = sim::evaluate(*law->tree_dv(), x);
        const double m = e.m[i], tr = eq.fv / m, det = -eq.fq / m, disc = tr * tr - 4 * det;
        if (det < 0) {
            eq.kind = EquilibriumKind::saddle;
        } else if (det == 0) {
            eq.kind = EquilibriumKind::degenerate;
        } else if (tr == 0) {
            eq.kind = EquilibriumKind::centre;
        } else if (disc < 0) {
            eq.kind = tr < 0 ? EquilibriumKind::stable_focus : EquilibriumKind::unstable_focus;
        } else {
            eq.kind = tr < 0 ? EquilibriumKind::stable_node : EquilibriumKind::unstable_node;
        }
        out.push_back(eq);
    };
    double a = q_min, fa = f(a);
    for (int j = 1; j <= kIntervals; ++j) {
        const double b = q_min + (q_max - q_min) * j / kIntervals, fb = f(b);
        if (fa == 0) {
            add(a);
        } else if (fb != 0 && std::signbit(fa) != std::signbit(fb) && std::isfinite(fa) &&
                   std::isfinite(fb)) {
            double lo = a, hi = b, flo = fa;
            for (int it = 0; it < 200; ++it) {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi) break;
                const double fm = f(mid);
                if (fm == 0) {
                    lo = hi = mid;
                    break;
                }
                if (std::signbit(fm) == std::signbit(flo)) {
                    lo = mid, flo = fm;
                } else {
                    hi = mid;
                }
            }
            add(0.5 * (lo + hi));
        }
        a = b, fa = fb;
    }
    if (fa == 0) add(a);
    return out;
}

LinearisedStep linearised_step(const sim::Scheme& scheme, double dt, double m, double fq,
                               double fv) {
    // the law f = -k q - c v with k = -fq, c = -fv, through the general stepper (a zero drive)
    const sim::ForcePtr law = sim::ForceLaw::make("linear", {}, true);
    const double ms[2] = {m, m}, ks[2] = {-fq, -fq}, cs[2] = {-fv, -fv}, zero[2] = {0, 0},
                 one[2] = {1, 1};
    sim::ForceColumns cols{.m = ms, .k = ks, .c = cs, .p = {zero, one}};
    const std::unique_ptr<sim::ForceEvaluator> eval = law->evaluator();
    eval->bind(cols, 2);
    double q[2] = {1, 0}, v[2] = {0, 1};
    std::int64_t nonfinite[2] = {-1, -1};
    const sim::ForceStepParams p{.dt = dt, .first_step = 0, .steps = 1};
    (void)sim::advance_force_block(scheme.info().method, *eval, ms, 2, q, v, p, nullptr, nonfinite);
    LinearisedStep out;
    out.matrix << q[0], q[1], v[0], v[1];
    const Eigen::Matrix2d& a = out.matrix;
    const double tr = a(0, 0) + a(1, 1), det = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
    const std::complex<double> root = std::sqrt(std::complex<double>(tr * tr / 4 - det));
    out.spectral_radius = std::max(std::abs(tr / 2 + root), std::abs(tr / 2 - root));
    return out;
}

}  // namespace phasespace::analysis

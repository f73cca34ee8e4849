#include "analysis/step_matrix.h"

#include <cmath>
#include <numbers>

namespace phasespace::analysis {

Eigen::Matrix2d step_matrix(const sim::Scheme& scheme, double dt, double m, double k, double c) {
    sim::Pack q[sim::kTilePacks] = {}, v[sim::kTilePacks] = {};
    sim::TileParams params{};
    for (std::size_t j = 0; j < sim::kTilePacks; ++j) {
        params.w2[j] = sim::splat(k / m);
        params.g[j] = sim::splat(c / m);
    }
    v[0][0] = 1;  // lane 0: Y = (1, 0)
    q[0][1] = 1;  // lane 1: Y = (0, 1)
    scheme.advance(q, v, params, dt, 1, nullptr);
    Eigen::Matrix2d mat;
    mat << v[0][0], v[0][1], q[0][0], q[0][1];
    return mat;
}

std::string_view verdict_name(Verdict verdict) { return kVerdictNames.name_of(verdict); }

StepAnalysis analyse_step(const sim::Scheme& scheme, double dt, double m, double k, double c,
                          double tolerance) {
    StepAnalysis a;
    a.matrix = step_matrix(scheme, dt, m, k, c);
    a.determinant = a.matrix.determinant();
    const double half_trace = 0.5 * a.matrix.trace();
    const double disc = half_trace * half_trace - a.determinant;
    if (disc < 0) {
        a.spectral_radius = std::sqrt(a.determinant);
        a.phase_per_step = std::atan2(std::sqrt(-disc), half_trace);
    } else {
        const double s = std::sqrt(disc);
        const double l1 = half_trace + s, l2 = half_trace - s;
        a.spectral_radius = std::max(std::abs(l1), std::abs(l2));
        const double dominant = std::abs(l1) >= std::abs(l2) ? l1 : l2;
        a.phase_per_step = dominant < 0 ? std::numbers::pi : 0.0;
    }
    const double gamma = c / (2 * m), w0sq = k / m;
    if (w0sq > gamma * gamma) {
        a.exact_phase_per_step = std::sqrt(w0sq - gamma * gamma) * dt;
        a.period_error = a.phase_per_step / a.exact_phase_per_step - 1;
    }
    if (std::abs(a.spectral_radius - 1) <= tolerance) {
        a.verdict = Verdict::closed;
    } else {
        a.verdict = a.spectral_radius > 1 ? Verdict::spirals_out : Verdict::spirals_in;
    }
    return a;
}

}  // namespace phasespace::analysis

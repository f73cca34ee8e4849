#include "analysis/step_matrix.h"

#include <quadmath.h>

#include <cfloat>
#include <cmath>

#include "analysis/exact.h"

namespace phasespace::analysis {
namespace {

using sim::Real;

/// What the analysis needs of M, from N = M - I: the entries are exact differences of the Real
/// entries (Sterbenz near 1), and no quantity below subtracts 1 again.
struct Parts {
    Real n00 = 0, n01 = 0, n10 = 0, n11 = 0;
    Real trN = 0, detN = 0;
    Real detM1 = 0;  ///< det M - 1 = tr N + det N
    Real disc = 0;   ///< (tr M / 2)^2 - det M = (n00 - n11)^2 / 4 + n01 n10
};

Parts parts(const sim::Scheme& scheme, Real dt, Real w2, Real g, bool area_preserving) {
    const sim::RealStepMatrix M = scheme.step_matrix(dt, w2, g);
    Parts p;
    p.n00 = M.vv - 1, p.n01 = M.vq, p.n10 = M.qv, p.n11 = M.qq - 1;
    p.trN = p.n00 + p.n11;
    // an area-preserving step has det M = 1 exactly: det N = -tr N
    p.detN = area_preserving ? -p.trN : p.n00 * p.n11 - p.n01 * p.n10;
    p.detM1 = p.trN + p.detN;
    p.disc = area_preserving ? p.trN * (1 + p.trN / 4)
                             : (p.n00 - p.n11) * (p.n00 - p.n11) / 4 + p.n01 * p.n10;
    return p;
}

int sign(Real x) { return (x > 0) - (x < 0); }

/// Whether the inputs, known to double precision, decide the sign of the quantity `get`: it
/// keeps its sign when dt, k/m and c/m move by 4 ulp each way (all 8 corners). Where they do
/// not (forward Euler at dt = c/k, det M = 1 at the decimal inputs; omega dt = 2 typed as
/// dt = 0.2) the quantity is zero as far as the inputs can tell.
template <class Get>
bool sign_decided(const sim::Scheme& scheme, Real dt, Real w2, Real g, bool area_preserving,
                  Real value, Get get) {
    const int s = sign(value);
    if (s == 0) return false;
    // far from zero against what 4 ulp of the inputs can move it: decided without the corners
    const Parts here = parts(scheme, dt, w2, g, area_preserving);
    const Real size = 1 + fabsq(here.n00) + fabsq(here.n01) + fabsq(here.n10) + fabsq(here.n11);
    if (fabsq(value) > Real(1e-9) * size * size) return true;
    const Real e = 4 * Real(DBL_EPSILON);
    for (int corner = 0; corner < 8; ++corner) {
        const Real d = dt * (corner & 1 ? 1 + e : 1 - e);
        const Real w = w2 * (corner & 2 ? 1 + e : 1 - e);
        const Real c = g * (corner & 4 ? 1 + e : 1 - e);
        if (sign(get(parts(scheme, d, w, c, area_preserving))) != s) return false;
    }
    return true;
}

}  // namespace

Eigen::Matrix2d step_matrix(const sim::Scheme& scheme, double dt, double m, double k, double c) {
    const sim::RealStepMatrix r =
        scheme.step_matrix(Real(dt), Real(k) / Real(m), Real(c) / Real(m));
    Eigen::Matrix2d mat;
    mat << static_cast<double>(r.vv), static_cast<double>(r.vq), static_cast<double>(r.qv),
        static_cast<double>(r.qq);
    return mat;
}

std::string_view verdict_name(Verdict verdict) { return kVerdictNames.name_of(verdict); }

StepAnalysis analyse_step(const sim::Scheme& scheme, double dt, double m, double k, double c) {
    StepAnalysis a;
    a.matrix = step_matrix(scheme, dt, m, k, c);
    a.area_preserving = scheme.info().symplectic && c == 0;
    const Real rdt = dt, w2 = Real(k) / Real(m), g = Real(c) / Real(m);
    Parts p = parts(scheme, rdt, w2, g, a.area_preserving);
    if (!a.area_preserving &&
        !sign_decided(scheme, rdt, w2, g, false, p.detM1, [](const Parts& q) { return q.detM1; })) {
        p.detM1 = 0;  // det M = 1 as far as the inputs tell
        p.detN = -p.trN;
    }
    if (!sign_decided(scheme, rdt, w2, g, a.area_preserving, p.disc,
                      [](const Parts& q) { return q.disc; })) {
        p.disc = 0;
    }
    const Real trN = p.trN, detN = p.detN, detM1 = p.detM1, disc = p.disc;
    const Real half_trace = 1 + trN / 2;

    Real radius_m1 = 0;
    Real phase = 0;
    if (disc < 0) {
        // a complex pair, |lambda|^2 = det M
        radius_m1 = detM1 / (sqrtq(1 + detM1) + 1);
        phase = atan2q(sqrtq(-disc), half_trace);
        a.oscillates = true;
    } else if (disc == 0) {
        // a double eigenvalue lambda = tr M / 2, lambda^2 = det M; with det M = 1 it is +-1,
        // a Jordan block unless M = +-I
        radius_m1 = detM1 / (sqrtq(1 + detM1) + 1);
        a.defective = detM1 == 0 && !(p.n01 == 0 && p.n10 == 0 && p.n00 == p.n11);
        phase = half_trace < 0 ? acosq(Real(-1)) : 0;
        a.oscillates = half_trace < 0;
    } else {
        const Real s = sqrtq(disc);
        if (half_trace >= 0) {
            // lambda = 1 + trN/2 + s; lambda - 1 = trN/2 + s = -det N / (s - trN/2)
            radius_m1 = trN >= 0 ? trN / 2 + s : -detN / (s - trN / 2);
            phase = 0;
        } else {
            // lambda = half_trace - s, |lambda| - 1 = s - u with u = 2 + trN/2;
            // s^2 - u^2 = -det(M + I) = -(4 + 2 trN + det N)
            const Real u = 2 + trN / 2;
            radius_m1 = u <= 0 ? s - u : -(4 + 2 * trN + detN) / (s + u);
            phase = acosq(Real(-1));
            a.oscillates = true;
        }
    }
    a.det_minus_one = static_cast<double>(detM1);
    a.determinant = static_cast<double>(1 + detM1);
    a.radius_minus_one = static_cast<double>(radius_m1);
    a.spectral_radius = static_cast<double>(1 + radius_m1);
    a.phase_per_step = static_cast<double>(phase);

    const DampingRegime regime = damping_regime(m, k, c);
    if (regime == DampingRegime::undamped || regime == DampingRegime::underdamped) {
        const Real gamma = Real(c) / (2 * Real(m)), w0sq = Real(k) / Real(m);
        const Real exact = sqrtq(w0sq - gamma * gamma) * rdt;
        a.exact_phase_per_step = static_cast<double>(exact);
        if (a.oscillates) {
            a.period_error = static_cast<double>(exact / phase - 1);
            a.frequency_error = static_cast<double>(phase / exact - 1);
        }
    }

    if (a.defective) {
        a.verdict = Verdict::grows_linearly;
    } else if (radius_m1 > 0) {
        a.verdict = Verdict::spirals_out;
    } else if (radius_m1 < 0) {
        a.verdict = Verdict::spirals_in;
    } else {
        a.verdict = Verdict::closed;
    }
    return a;
}

}  // namespace phasespace::analysis

#pragma once
// An independent step-matrix analysis for tests: every built-in scheme's step matrix written
// again from its textbook definition (not from src/sim), in exact rational arithmetic
// (boost::multiprecision::cpp_rational) where the scheme is rational in (dt, k/m, c/m), and in
// 50-digit binary floating point (cpp_bin_float_50) for Yoshida 4 (weights with 2^(1/3),
// damping by exp). The verdict is decided from those matrices by exact sign tests.

#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace phasespace::test::exact {

using Rational = boost::multiprecision::cpp_rational;
using Big = boost::multiprecision::cpp_bin_float_50;

/// A 2x2 matrix on Y = (v, q).
template <class N>
struct Mat {
    N vv, vq, qv, qq;
};

template <class N>
Mat<N> mul(const Mat<N>& a, const Mat<N>& b) {
    return {a.vv * b.vv + a.vq * b.qv, a.vv * b.vq + a.vq * b.qq, a.qv * b.vv + a.qq * b.qv,
            a.qv * b.vq + a.qq * b.qq};
}

template <class N>
Mat<N> inverse(const Mat<N>& a) {
    const N d = a.vv * a.qq - a.vq * a.qv;
    return {a.qq / d, -a.vq / d, -a.qv / d, a.vv / d};
}

/// The system matrix A of Y' = A Y: v' = -w2 q - g v, q' = v.
template <class N>
Mat<N> system(const N& w2, const N& g) {
    return {-g, -w2, N(1), N(0)};
}

template <class N>
Mat<N> identity_plus(const N& s, const Mat<N>& a) {
    return {1 + s * a.vv, s * a.vq, s * a.qv, 1 + s * a.qq};
}

/// An explicit Runge-Kutta method on a linear system: M = sum over the stage recursion.
template <class N>
Mat<N> explicit_rk(const std::vector<std::vector<N>>& a, const std::vector<N>& b, const N& dt,
                   const Mat<N>& A) {
    // apply to the unit columns
    auto step = [&](N v, N q) {
        std::vector<N> kv, kq;
        for (std::size_t i = 0; i < b.size(); ++i) {
            N vi = v, qi = q;
            for (std::size_t j = 0; j < i; ++j) {
                vi += dt * a[i][j] * kv[j];
                qi += dt * a[i][j] * kq[j];
            }
            kv.push_back(A.vv * vi + A.vq * qi);
            kq.push_back(A.qv * vi + A.qq * qi);
        }
        for (std::size_t i = 0; i < b.size(); ++i) {
            v += dt * b[i] * kv[i];
            q += dt * b[i] * kq[i];
        }
        return std::pair<N, N>(v, q);
    };
    const auto [v0, q0] = step(N(1), N(0));
    const auto [v1, q1] = step(N(0), N(1));
    return {v0, v1, q0, q1};
}

template <class N>
N frac(int p, int q) {
    return N(p) / N(q);
}

/// Kicks: v <- kick(v, q); drift q <- q + tau v. Builds M from the unit columns.
template <class N, class Step>
Mat<N> columns(Step step) {
    N v0 = 1, q0 = 0, v1 = 0, q1 = 1;
    step(v0, q0);
    step(v1, q1);
    return {v0, v1, q0, q1};
}

/// The step matrix of the built-in scheme `name` at (dt, w2 = k/m, g = c/m), in N arithmetic.
template <class N>
Mat<N> rational_scheme(const std::string& name, const N& dt, const N& w2, const N& g) {
    const Mat<N> A = system(w2, g);
    auto rk = [&](std::vector<std::vector<N>> a, std::vector<N> b) {
        return explicit_rk<N>(a, b, dt, A);
    };
    const N h = dt / 2;
    if (name == "forward-euler") return identity_plus(dt, A);
    if (name == "backward-euler") return inverse(identity_plus(N(-dt), A));
    if (name == "implicit-midpoint")
        return mul(inverse(identity_plus(N(-h), A)), identity_plus(h, A));
    if (name == "heun") return rk({{}, {N(1)}}, {frac<N>(1, 2), frac<N>(1, 2)});
    if (name == "midpoint") return rk({{}, {frac<N>(1, 2)}}, {N(0), N(1)});
    if (name == "ralston") return rk({{}, {frac<N>(2, 3)}}, {frac<N>(1, 4), frac<N>(3, 4)});
    if (name == "rk3") {
        return rk({{}, {frac<N>(1, 2)}, {N(-1), N(2)}},
                  {frac<N>(1, 6), frac<N>(2, 3), frac<N>(1, 6)});
    }
    if (name == "rk4") {
        return rk({{}, {frac<N>(1, 2)}, {N(0), frac<N>(1, 2)}, {N(0), N(0), N(1)}},
                  {frac<N>(1, 6), frac<N>(1, 3), frac<N>(1, 3), frac<N>(1, 6)});
    }
    if (name == "rk38") {
        return rk({{}, {frac<N>(1, 3)}, {frac<N>(-1, 3), N(1)}, {N(1), N(-1), N(1)}},
                  {frac<N>(1, 8), frac<N>(3, 8), frac<N>(3, 8), frac<N>(1, 8)});
    }
    if (name == "symplectic-euler") {
        return columns<N>([&](N& v, N& q) {
            v = v - dt * (w2 * q + g * v);
            q = q + dt * v;
        });
    }
    if (name == "symplectic-euler-q") {
        return columns<N>([&](N& v, N& q) {
            q = q + dt * v;
            v = v - dt * (w2 * q + g * v);
        });
    }
    if (name == "velocity-verlet") {
        // v_h = v + h (-w2 q - g v_h); q' = q + dt v_h; v' = v_h + h (-w2 q' - g v_h)
        return columns<N>([&](N& v, N& q) {
            const N vh = (v - h * w2 * q) / (1 + h * g);
            q = q + dt * vh;
            v = vh - h * (w2 * q + g * vh);
        });
    }
    throw std::invalid_argument("no rational reference for " + name);
}

/// Yoshida 4: the triple jump (w1, w0, w1), w1 = 1 / (2 - 2^(1/3)), w0 = 1 - 2 w1, of the
/// Verlet substep whose half kicks are the exact flow of v' = -w2 q - g v at fixed q.
inline Mat<Big> yoshida4(const Big& dt, const Big& w2, const Big& g) {
    const Big cbrt2 = pow(Big(2), Big(1) / 3);
    const Big w1 = 1 / (2 - cbrt2), w0 = 1 - 2 * w1;
    auto sub = [&](const Big& tau) {
        const Big h = tau / 2;
        return columns<Big>([&](Big& v, Big& q) {
            auto kick = [&](const Big& vin) {
                if (g == 0) return Big(vin - h * w2 * q);
                const Big e = exp(-g * h);
                return Big(e * vin - w2 / g * (1 - e) * q);
            };
            v = kick(v);
            q = q + tau * v;
            v = kick(v);
        });
    };
    return mul(sub(w1 * dt), mul(sub(w0 * dt), sub(w1 * dt)));
}

enum class Verdict { spirals_out, spirals_in, closed, grows_linearly };

inline const char* verdict_name(Verdict v) {
    switch (v) {
        case Verdict::spirals_out:
            return "spirals out";
        case Verdict::spirals_in:
            return "spirals in";
        case Verdict::closed:
            return "closed";
        case Verdict::grows_linearly:
            return "grows linearly";
    }
    return "?";
}

struct Analysis {
    double det_minus_one = 0;
    double radius_minus_one = 0;
    std::optional<double> period_error, frequency_error;
    Verdict verdict = Verdict::closed;
};

/// Analyses an exact (or 50-digit) matrix M; (omega_d dt) when the exact solution oscillates.
/// `tol` (0 for exact arithmetic) snaps det M to 1 and the discriminant to 0 for 50-digit
/// matrices of area-preserving steps, whose det is 1 by construction (products of shears).
template <class N>
Analysis analyse(const Mat<N>& M, std::optional<Big> exact_phase, const N& tol = N(0)) {
    Analysis a;
    N det = M.vv * M.qq - M.vq * M.qv;
    if (tol > 0 && abs(N(det - 1)) <= tol) det = 1;
    const N t = (M.vv + M.qq) / 2;
    N disc = t * t - det;
    if (tol > 0 && abs(N(disc)) <= tol) disc = 0;
    const N abs_t = t < 0 ? N(-t) : t;
    a.det_minus_one = N(det - 1).template convert_to<double>();
    Big radius;
    std::optional<Big> phase;  // of the dominant eigenvalue, when it oscillates
    if (disc < 0) {
        radius = sqrt(Big(N(det)));
        phase = atan2(sqrt(Big(N(-disc))), Big(N(t)));
        a.verdict = det > 1   ? Verdict::spirals_out
                    : det < 1 ? Verdict::spirals_in
                              : Verdict::closed;
    } else if (disc == 0) {
        radius = Big(N(abs_t));
        if (t < 0) phase = boost::math::constants::pi<Big>();
        if (abs_t != 1) {
            a.verdict = abs_t > 1 ? Verdict::spirals_out : Verdict::spirals_in;
        } else {
            const bool scalar = M.vq == 0 && M.qv == 0 && M.vv == M.qq;
            a.verdict = scalar ? Verdict::closed : Verdict::grows_linearly;
        }
    } else {
        // max |lambda| = |t| + sqrt(disc) against 1: sqrt(disc) against 1 - |t|, exactly
        const N gap = 1 - abs_t;
        radius = Big(N(abs_t)) + sqrt(Big(N(disc)));
        if (t < 0) phase = boost::math::constants::pi<Big>();
        if (gap < 0 || disc > gap * gap) {
            a.verdict = Verdict::spirals_out;
        } else if (disc < gap * gap) {
            a.verdict = Verdict::spirals_in;
        } else {
            a.verdict = Verdict::closed;  // a simple eigenvalue of modulus 1: not reached here
        }
    }
    a.radius_minus_one = Big(radius - 1).convert_to<double>();
    if (exact_phase && phase) {
        a.period_error = Big(*exact_phase / *phase - 1).convert_to<double>();
        a.frequency_error = Big(*phase / *exact_phase - 1).convert_to<double>();
    }
    return a;
}

/// The exact solution's omega_d dt, when it oscillates (c^2 < 4 k m, exactly).
inline std::optional<Big> exact_phase(const Rational& dt, const Rational& m, const Rational& k,
                                      const Rational& c) {
    if (c * c >= 4 * k * m) return std::nullopt;
    const Rational w0sq = k / m, gamma = c / (2 * m);
    return Big(sqrt(Big(Rational(w0sq - gamma * gamma))) * Big(dt));
}

/// The analysis of the built-in scheme `name` at rational (dt, m, k, c).
inline Analysis analyse_scheme(const std::string& name, const Rational& dt, const Rational& m,
                               const Rational& k, const Rational& c) {
    const std::optional<Big> ep = exact_phase(dt, m, k, c);
    if (name == "yoshida4") {
        return analyse(yoshida4(Big(dt), Big(Rational(k / m)), Big(Rational(c / m))), ep,
                       Big(c == 0 ? 1e-40 : 0));
    }
    return analyse(rational_scheme<Rational>(name, dt, k / m, c / m), ep);
}

}  // namespace phasespace::test::exact

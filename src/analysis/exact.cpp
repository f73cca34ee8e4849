#include "analysis/exact.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/energy.h"

namespace phasespace::analysis {

DampingRegime damping_regime(double m, double k, double c) {
    if (c == 0) return DampingRegime::undamped;
    const double disc = c * c - 4 * k * m;
    if (std::abs(disc) <= 1e-12 * 4 * k * m) return DampingRegime::critically_damped;
    return disc < 0 ? DampingRegime::underdamped : DampingRegime::overdamped;
}

State exact_state(double m, double k, double c, State y0, double t) {
    const double gamma = c / (2 * m);  // decay rate
    const double w0 = std::sqrt(k / m);
    switch (damping_regime(m, k, c)) {
        case DampingRegime::undamped:
        case DampingRegime::underdamped: {
            const double wd = std::sqrt(w0 * w0 - gamma * gamma);
            // q = e^{-gamma t} (A cos wd t + B sin wd t)
            const double a = y0.q, b = (y0.v + gamma * y0.q) / wd;
            const double e = std::exp(-gamma * t), cs = std::cos(wd * t), sn = std::sin(wd * t);
            const double q = e * (a * cs + b * sn);
            const double v = e * ((b * wd - gamma * a) * cs - (a * wd + gamma * b) * sn);
            return {q, v};
        }
        case DampingRegime::critically_damped: {
            // q = e^{-gamma t} (A + B t)
            const double a = y0.q, b = y0.v + gamma * y0.q;
            const double e = std::exp(-gamma * t);
            return {e * (a + b * t), e * (b - gamma * (a + b * t))};
        }
        case DampingRegime::overdamped: {
            const double s = std::sqrt(gamma * gamma - w0 * w0);
            const double r1 = -gamma + s, r2 = -gamma - s;
            // q = A e^{r1 t} + B e^{r2 t}, A + B = q0, r1 A + r2 B = v0
            const double a = (y0.v - r2 * y0.q) / (r1 - r2), b = y0.q - a;
            const double e1 = std::exp(r1 * t), e2 = std::exp(r2 * t);
            return {a * e1 + b * e2, r1 * a * e1 + r2 * b * e2};
        }
    }
    return y0;
}

std::pair<double, double> exact_amplitudes(double m, double k, double q0, double v0) {
    const double e = energy(m, k, q0, v0);
    return {std::sqrt(2 * e / k), std::sqrt(2 * e / m)};
}

std::vector<glm::dvec2> exact_orbit(double m, double k, double c, State start, double duration) {
    const double w = std::sqrt(k / m);
    const double span = c == 0 ? std::min(duration, 2 * std::numbers::pi / w) : duration;
    const int n = 720;
    std::vector<glm::dvec2> pts;
    for (int i = 0; i <= n; ++i) {
        const State y = exact_state(m, k, c, start, span * i / n);
        pts.push_back({y.q, y.v});
    }
    return pts;
}

}  // namespace phasespace::analysis

#include "analysis/convergence.h"

#include <algorithm>
#include <cmath>

#include "sim/run.h"

namespace phasespace::analysis {

double fit_loglog_slope(const std::vector<ConvergencePoint>& points) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(points.size());
    for (const ConvergencePoint& p : points) {
        const double x = std::log(p.dt), y = std::log(p.error);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

AsymptoticFit asymptotic_fit(const std::vector<ConvergencePoint>& points) {
    AsymptoticFit fit;
    const std::size_t n = points.size();
    if (n < 2) return fit;
    std::vector<double> local(n - 1);
    for (std::size_t j = 0; j + 1 < n; ++j)
        local[j] = std::log(points[j + 1].error / points[j].error) /
                   std::log(points[j + 1].dt / points[j].dt);
    std::size_t best_a = 0, best_len = 0;  // pairs [a, a + len)
    for (std::size_t a = 0; a < local.size(); ++a) {
        double lo = local[a], hi = local[a];
        std::size_t len = 1;
        while (a + len < local.size()) {
            const double s = local[a + len];
            if (!std::isfinite(s) || std::max(hi, s) - std::min(lo, s) > kAsymptoticSpread) break;
            lo = std::min(lo, s), hi = std::max(hi, s), ++len;
        }
        if (std::isfinite(local[a]) && len >= best_len) best_a = a, best_len = len;
    }
    if (best_len >= 2) {
        fit.first = best_a;
        fit.last = best_a + best_len;
        fit.asymptotic = true;
    } else {
        fit.first = 0;
        fit.last = n - 1;
    }
    fit.slope = fit_loglog_slope(
        std::vector<ConvergencePoint>(points.begin() + static_cast<std::ptrdiff_t>(fit.first),
                                      points.begin() + static_cast<std::ptrdiff_t>(fit.last) + 1));
    return fit;
}

double global_error(const sim::Scheme& scheme, double m, double k, double c, State start,
                    double duration, long steps) {
    const State exact = exact_state(m, k, c, start, duration);
    sim::Ensemble e;
    e.add(start.q, start.v, m, k, c);
    sim::RunParams p;
    p.dt = duration / static_cast<double>(steps);
    p.steps = steps;
    p.threads = 1;
    sim::run(scheme, e, p);
    return std::hypot(e.q[0] - exact.q, (e.v[0] - exact.v) / std::sqrt(k / m));
}

ConvergenceStudy measure_convergence(const sim::Scheme& scheme, double m, double k, double c,
                                     State start, double duration, long steps0, int halvings) {
    ConvergenceStudy study;
    for (int h = 0; h <= halvings; ++h) {
        const long steps = steps0 << h;
        study.points.push_back({duration / static_cast<double>(steps),
                                global_error(scheme, m, k, c, start, duration, steps)});
    }
    study.slope = fit_loglog_slope(study.points);
    return study;
}

std::vector<ConvergencePoint> error_sweep(const sim::Scheme& scheme, double m, double k, double c,
                                          State start, double duration, double dt_min,
                                          double dt_max, int points) {
    std::vector<ConvergencePoint> out;
    for (int i = 0; i < points; ++i) {
        const double dt_try =
            dt_max * std::pow(dt_min / dt_max, static_cast<double>(i) / (points - 1));
        const long steps = std::max(1L, std::lround(duration / dt_try));
        const double dt = duration / static_cast<double>(steps);
        const double err = global_error(scheme, m, k, c, start, duration, steps);
        if (std::isfinite(err) && err > 1e-13 && err < 1e3) out.push_back({dt, err});
    }
    return out;
}

}  // namespace phasespace::analysis

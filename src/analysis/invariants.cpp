#include "analysis/invariants.h"

#include <cmath>
#include <numbers>

#include "analysis/energy.h"

namespace phasespace::analysis {

double modified_energy(sim::ModifiedEnergy form, double m, double k, double dt, double q,
                       double v) {
    switch (form) {
        case sim::ModifiedEnergy::minus_qv:
            return symplectic_euler_modified_energy(m, k, dt, q, v);
        case sim::ModifiedEnergy::plus_qv:
            return symplectic_euler_q_modified_energy(m, k, dt, q, v);
        case sim::ModifiedEnergy::none:
            break;
    }
    return energy(m, k, q, v);
}

std::vector<glm::dvec2> modified_energy_ellipse(sim::ModifiedEnergy form, double m, double k,
                                                double dt, glm::dvec2 start) {
    const double e0 = modified_energy(form, m, k, dt, start.x, start.y);
    const double w = std::sqrt(k / m);
    std::vector<glm::dvec2> pts;
    for (int i = 0; i <= 720; ++i) {
        const double a = 2 * std::numbers::pi * i / 720;
        const double dq = std::cos(a), dv = w * std::sin(a);
        // a quadratic form: its value at r u is r^2 times its value at u
        const double e1 = modified_energy(form, m, k, dt, dq, dv);
        const double r = e1 > 0 && e0 > 0 ? std::sqrt(e0 / e1) : 0;
        pts.push_back({r * dq, r * dv});
    }
    return pts;
}

}  // namespace phasespace::analysis

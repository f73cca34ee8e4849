#include "sim/ensemble.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/format.h"
#include "core/huge_pages.h"

namespace phasespace::sim {

void Ensemble::add(double q0, double v0, double mass, double stiffness, double damping) {
    q.push_back(q0), v.push_back(v0), m.push_back(mass), k.push_back(stiffness),
        c.push_back(damping);
}

void Ensemble::reserve(std::size_t n) {
    // columns not yet touched: on huge pages where the kernel gives them (core/huge_pages.h)
    for (std::vector<double>* column : {&q, &v, &m, &k, &c}) {
        const bool fresh = column->capacity() < n;
        column->reserve(n);
        if (fresh) core::advise_huge_pages(column->data(), n * sizeof(double));
    }
}

namespace {

void check(const Ensemble& e, bool states, std::size_t offset = 0) {
    const std::size_t n = e.size();
    if (n == 0) throw InvalidInput("the ensemble has no springs");
    if (e.v.size() != n || e.m.size() != n || e.k.size() != n || e.c.size() != n) {
        throw InvalidInput("ensemble columns have different lengths");
    }
    auto bad = [offset](std::size_t i, const char* what, double x, const char* rule) {
        return InvalidInput("spring " + std::to_string(offset + i) + ": " + what + " = " +
                            format_number(x) + " " + rule);
    };
    const bool general = e.general_force();
    if (general && e.p.size() != e.force->params().size()) {
        throw InvalidInput("the force law has " + std::to_string(e.force->params().size()) +
                           " parameters, the ensemble " + std::to_string(e.p.size()) + " columns");
    }
    for (std::size_t j = 0; general && j < e.p.size(); ++j) {
        if (e.p[j].size() != n) throw InvalidInput("ensemble columns have different lengths");
        for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite(e.p[j][i])) {
                throw InvalidInput("spring " + std::to_string(offset + i) + ": parameter " +
                                   e.force->params()[j].name + " = " + format_number(e.p[j][i]) +
                                   " must be finite");
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!(std::isfinite(e.m[i]) && e.m[i] > 0))
            throw bad(i, "mass m", e.m[i], "must be finite and > 0");
        if (general && !std::isfinite(e.k[i]))
            throw bad(i, "stiffness k", e.k[i], "must be finite");
        if (!general && !(std::isfinite(e.k[i]) && e.k[i] > 0))
            throw bad(i, "stiffness k", e.k[i], "must be finite and > 0");
        if (!(std::isfinite(e.c[i]) && e.c[i] >= 0))
            throw bad(i, "damping c", e.c[i], "must be finite and >= 0");
        if (!states) continue;
        if (!std::isfinite(e.q[i])) throw bad(i, "position q", e.q[i], "must be finite");
        if (!std::isfinite(e.v[i])) throw bad(i, "velocity v", e.v[i], "must be finite");
    }
}

}  // namespace

void validate(const Ensemble& e, std::size_t first_spring) { check(e, true, first_spring); }

void validate_parameters(const Ensemble& e) { check(e, false); }

}  // namespace phasespace::sim

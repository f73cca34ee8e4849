#include "sim/schemes/implicit_midpoint.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct ImplicitMidpoint {
    struct Coeffs {
        Pack alpha, beta;  // (1 - h c/m - h^2 k/m) / D, dt k/m / D, D = 1 + h c/m + h^2 k/m
        double h;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const {
        const double h = 0.5 * dt;
        const Pack inv = 1.0 / (1.0 + h * g + h * h * w2);
        return {(1.0 - h * g - h * h * w2) * inv, dt * w2 * inv, h};
    }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack v1 = c.alpha * v - c.beta * q;
        q = q + c.h * (v + v1);
        v = v1;
    }
};

}  // namespace

const Scheme& implicit_midpoint() {
    static const TileScheme<ImplicitMidpoint> scheme({.name = "implicit-midpoint",
                                                      .title = "Implicit midpoint",
                                                      .order = 2,
                                                      .implicit = true,
                                                      .symplectic = true,
                                                      .force_evaluations = 1,
                                                      .stages = 1,
                                                      .color_slot = 7});
    return scheme;
}

}  // namespace phasespace::sim

#include "sim/schemes/backward_euler.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct BackwardEuler {
    struct Coeffs {
        Pack a, inv;  // dt k/m, 1 / (1 + dt c/m + dt^2 k/m)
        double dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const {
        return {dt * w2, 1.0 / (1.0 + dt * g + dt * dt * w2), dt};
    }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        v = (v - c.a * q) * c.inv;
        q = q + c.dt * v;
    }
};

}  // namespace

const Scheme& backward_euler() {
    static const TileScheme<BackwardEuler> scheme({.name = "backward-euler",
                                                   .title = "Backward Euler",
                                                   .order = 1,
                                                   .implicit = true,
                                                   .symplectic = false,
                                                   .force_evaluations = 1,
                                                   .stages = 1,
                                                   .color_slot = 3});
    return scheme;
}

}  // namespace phasespace::sim

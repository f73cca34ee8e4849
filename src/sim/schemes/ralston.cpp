#include "sim/schemes/ralston.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct Ralston {
    struct Coeffs {
        Pack nw2, g;  // -k/m, c/m
        double dt, two_thirds_dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {-w2, g, dt, dt * (2.0 / 3.0)}; }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const Pack v2 = v + c.two_thirds_dt * k1v, q2 = q + c.two_thirds_dt * k1q;
        const Pack k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        v = v + c.dt * (0.25 * k1v + 0.75 * k2v);
        q = q + c.dt * (0.25 * k1q + 0.75 * k2q);
    }
};

}  // namespace

const Scheme& ralston() {
    static const TileScheme<Ralston> scheme({.name = "ralston",
                                             .title = "Ralston",
                                             .order = 2,
                                             .implicit = false,
                                             .symplectic = false,
                                             .force_evaluations = 2,
                                             .stages = 2,
                                             .color_slot = 9});
    return scheme;
}

}  // namespace phasespace::sim

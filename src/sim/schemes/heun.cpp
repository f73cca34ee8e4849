#include "sim/schemes/heun.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct Heun {
    struct Coeffs {
        Pack nw2, g;  // -k/m, c/m
        double dt, half_dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {-w2, g, dt, dt / 2}; }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const Pack v2 = v + c.dt * k1v, q2 = q + c.dt * k1q;
        const Pack k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        v = v + c.half_dt * (k1v + k2v);
        q = q + c.half_dt * (k1q + k2q);
    }
};

}  // namespace

const Scheme& heun() {
    static const TileScheme<Heun> scheme({.name = "heun",
                                          .title = "Heun (RK2)",
                                          .order = 2,
                                          .implicit = false,
                                          .symplectic = false,
                                          .force_evaluations = 2,
                                          .stages = 2,
                                          .color_slot = 1});
    return scheme;
}

}  // namespace phasespace::sim

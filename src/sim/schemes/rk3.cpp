#include "sim/schemes/rk3.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct Rk3 {
    struct Coeffs {
        Pack nw2, g;  // -k/m, c/m
        double dt, half_dt, sixth_dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {-w2, g, dt, dt / 2, dt / 6}; }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const Pack v2 = v + c.half_dt * k1v, q2 = q + c.half_dt * k1q;
        const Pack k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        const Pack v3 = v + c.dt * (2.0 * k2v - k1v), q3 = q + c.dt * (2.0 * k2q - k1q);
        const Pack k3v = acceleration<D>(q3, v3, c.nw2, c.g), k3q = v3;
        v = v + c.sixth_dt * (k1v + 4.0 * k2v + k3v);
        q = q + c.sixth_dt * (k1q + 4.0 * k2q + k3q);
    }
};

}  // namespace

const Scheme& rk3() {
    static const TileScheme<Rk3> scheme({.name = "rk3",
                                         .title = "Kutta RK3",
                                         .order = 3,
                                         .implicit = false,
                                         .symplectic = false,
                                         .force_evaluations = 3,
                                         .stages = 3,
                                         .color_slot = 10});
    return scheme;
}

}  // namespace phasespace::sim

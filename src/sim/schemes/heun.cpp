#include "sim/schemes/heun.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct Heun {
    struct Coeffs {
        Pack w2, g;
        double dt, half_dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {w2, g, dt, dt / 2}; }
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack k1v = acceleration(q, v, c.w2, c.g), k1q = v;
        const Pack v2 = v + c.dt * k1v, q2 = q + c.dt * k1q;
        const Pack k2v = acceleration(q2, v2, c.w2, c.g), k2q = v2;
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
                                          .stages = 2});
    return scheme;
}

}  // namespace phasespace::sim

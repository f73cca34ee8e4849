#include "sim/schemes/midpoint.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct Midpoint {
    struct Coeffs {
        Pack w2, g;
        double dt, half_dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {w2, g, dt, dt / 2}; }
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack k1v = acceleration(q, v, c.w2, c.g), k1q = v;
        const Pack v2 = v + c.half_dt * k1v, q2 = q + c.half_dt * k1q;
        const Pack k2v = acceleration(q2, v2, c.w2, c.g), k2q = v2;
        v = v + c.dt * k2v;
        q = q + c.dt * k2q;
    }
};

}  // namespace

const Scheme& midpoint() {
    static const TileScheme<Midpoint> scheme({.name = "midpoint",
                                              .title = "Explicit midpoint",
                                              .order = 2,
                                              .implicit = false,
                                              .symplectic = false,
                                              .force_evaluations = 2,
                                              .stages = 2});
    return scheme;
}

}  // namespace phasespace::sim

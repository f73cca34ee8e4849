#include "sim/schemes/forward_euler.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct ForwardEuler {
    struct Coeffs {
        Pack a, b;  // dt k/m, dt c/m
        double dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {dt * w2, dt * g, dt}; }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack v1 = damp<D>(v - c.a * q, c.b, v);
        q = q + c.dt * v;
        v = v1;
    }
};

}  // namespace

const Scheme& forward_euler() {
    static const TileScheme<ForwardEuler> scheme({.name = "forward-euler",
                                                  .title = "Forward Euler",
                                                  .order = 1,
                                                  .implicit = false,
                                                  .symplectic = false,
                                                  .force_evaluations = 1,
                                                  .stages = 1,
                                                  .color_slot = 0});
    return scheme;
}

}  // namespace phasespace::sim

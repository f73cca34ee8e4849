#include "sim/schemes/velocity_verlet.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct VelocityVerlet {
    struct Coeffs {
        Pack a, b, inv;  // dt/2 k/m, dt/2 c/m, 1 / (1 + dt/2 c/m)
        double dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const {
        const double h = 0.5 * dt;
        return {h * w2, h * g, 1.0 / (1.0 + h * g), dt};
    }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        const Pack vh = damp_implicit<D>(v - c.a * q, c.inv);
        q = q + c.dt * vh;
        v = damp<D>(vh - c.a * q, c.b, vh);
    }
};

}  // namespace

const Scheme& velocity_verlet() {
    static const TileScheme<VelocityVerlet> scheme({.name = "velocity-verlet",
                                                    .title = "Velocity Verlet",
                                                    .order = 2,
                                                    .implicit = false,
                                                    .symplectic = true,
                                                    .force_evaluations = 1,
                                                    .stages = 2,
                                                    .color_slot = 6});
    return scheme;
}

}  // namespace phasespace::sim

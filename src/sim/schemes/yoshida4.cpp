#include "sim/schemes/yoshida4.h"

#include <cmath>

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct Yoshida4 {
    struct Substep {
        Pack a, b, inv;  // h k/m, h c/m, 1 / (1 + h c/m) for h = w dt / 2
        double dt;
    };
    struct Coeffs {
        Substep outer, inner;
    };
    static Substep substep(Pack w2, Pack g, double dt) {
        const double h = 0.5 * dt;
        return {h * w2, h * g, 1.0 / (1.0 + h * g), dt};
    }
    Coeffs prepare(Pack w2, Pack g, double dt) const {
        const double cbrt2 = std::cbrt(2.0);
        const double w1 = 1.0 / (2.0 - cbrt2), w0 = -cbrt2 * w1;
        return {substep(w2, g, w1 * dt), substep(w2, g, w0 * dt)};
    }
    template <class D>
    static void verlet(Pack& q, Pack& v, const Substep& c) {
        const Pack vh = damp_implicit<D>(v - c.a * q, c.inv);
        q = q + c.dt * vh;
        v = damp<D>(vh - c.a * q, c.b, vh);
    }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        verlet<D>(q, v, c.outer);
        verlet<D>(q, v, c.inner);
        verlet<D>(q, v, c.outer);
    }
};

}  // namespace

const Scheme& yoshida4() {
    static const TileScheme<Yoshida4> scheme({.name = "yoshida4",
                                              .title = "Yoshida 4",
                                              .order = 4,
                                              .implicit = false,
                                              .symplectic = true,
                                              .force_evaluations = 3,
                                              .stages = 3,
                                              .color_slot = 11});
    return scheme;
}

}  // namespace phasespace::sim

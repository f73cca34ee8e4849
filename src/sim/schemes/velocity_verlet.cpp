#include "sim/schemes/velocity_verlet.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

template <class T>
struct VelocityVerlet {
    struct Coeffs {
        T a, b, inv;  // dt/2 k/m, dt/2 c/m, 1 / (1 + dt/2 c/m)
        Scalar<T> dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const {
        const Scalar<T> h = 0.5 * dt;
        return {h * w2, h * g, 1.0 / (1.0 + h * g), dt};
    }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T vh = damp_implicit<D>(v - c.a * q, c.inv);
        q = q + c.dt * vh;
        v = damp<D>(vh - c.a * q, c.b, vh);
    }
};

}  // namespace

const Scheme& velocity_verlet() {
    static const TileScheme<VelocityVerlet> scheme(
        {.name = "velocity-verlet",
         .title = "Velocity Verlet",
         .order = 2,
         .implicit = false,
         .symplectic = true,
         .force_evaluations = 1,
         .stages = 2,
         .damping = "first half kick implicit in c, second explicit: v_h = (v - h k q / m) / (1 + "
                    "h c/m), v' = v_h - h (k q' + c v_h) / m, h = dt/2 (symmetric)",
         .color_slot = 6,
         .method = force_method(ForceMethod::Kind::velocity_verlet)});
    return scheme;
}

}  // namespace phasespace::sim

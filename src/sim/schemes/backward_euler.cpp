#include "sim/schemes/backward_euler.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

template <class T>
struct BackwardEuler {
    struct Coeffs {
        T a, inv;  // dt k/m, 1 / (1 + dt c/m + dt^2 k/m)
        Scalar<T> dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const {
        return {dt * w2, 1.0 / (1.0 + dt * g + dt * dt * w2), dt};
    }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        v = (v - c.a * q) * c.inv;
        q = q + c.dt * v;
    }
};

}  // namespace

const Scheme& backward_euler() {
    static const TileScheme<BackwardEuler> scheme(
        {.name = "backward-euler",
         .title = "Backward Euler",
         .order = 1,
         .implicit = true,
         .symplectic = false,
         .force_evaluations = 1,
         .stages = 1,
         .damping = "implicit: v' = v + dt (-k q' - c v') / m, solved in closed form",
         .color_slot = 3,
         .method = force_method(ForceMethod::Kind::backward_euler)});
    return scheme;
}

}  // namespace phasespace::sim

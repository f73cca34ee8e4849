#include "sim/schemes/forward_euler.h"

#include "sim/scheme_kernel.h"
#include "sim/schemes/butcher.h"

namespace phasespace::sim {
namespace {

template <class T>
struct ForwardEuler {
    struct Coeffs {
        T a, b;  // dt k/m, dt c/m
        Scalar<T> dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {dt * w2, dt * g, dt}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T v1 = damp<D>(v - c.a * q, c.b, v);
        q = q + c.dt * v;
        v = v1;
    }
};

}  // namespace

const Scheme& forward_euler() {
    static const TileScheme<ForwardEuler> scheme(
        {.name = "forward-euler",
         .title = "Forward Euler",
         .order = 1,
         .implicit = false,
         .symplectic = false,
         .force_evaluations = 1,
         .stages = 1,
         .damping = "explicit: v' = v + dt (-k q - c v) / m, the force at the old state",
         .color_slot = 0,
         .method = runge_kutta_method(parse_butcher_tableau(":1"))});
    return scheme;
}

}  // namespace phasespace::sim

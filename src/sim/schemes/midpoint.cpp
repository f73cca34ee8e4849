#include "sim/schemes/midpoint.h"

#include "sim/scheme_kernel.h"
#include "sim/schemes/butcher.h"

namespace phasespace::sim {
namespace {

template <class T>
struct Midpoint {
    struct Coeffs {
        T nw2, g;  // -k/m, c/m
        Scalar<T> dt, half_dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {-w2, g, dt, dt / 2}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const T v2 = v + c.half_dt * k1v, q2 = q + c.half_dt * k1q;
        const T k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        v = v + c.dt * k2v;
        q = q + c.dt * k2q;
    }
};

}  // namespace

const Scheme& midpoint() {
    static const TileScheme<Midpoint> scheme(
        {.name = "midpoint",
         .title = "Explicit midpoint",
         .order = 2,
         .implicit = false,
         .symplectic = false,
         .force_evaluations = 2,
         .stages = 2,
         .damping = "explicit: the force -k q - c v at both stages",
         .color_slot = 8,
         .method = runge_kutta_method(parse_butcher_tableau("1/2:0,1"))});
    return scheme;
}

}  // namespace phasespace::sim

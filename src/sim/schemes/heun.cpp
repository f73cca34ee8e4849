#include "sim/schemes/heun.h"

#include "sim/scheme_kernel.h"
#include "sim/schemes/butcher.h"

namespace phasespace::sim {
namespace {

template <class T>
struct Heun {
    struct Coeffs {
        T nw2, g;  // -k/m, c/m
        Scalar<T> dt, half_dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {-w2, g, dt, dt / 2}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const T v2 = v + c.dt * k1v, q2 = q + c.dt * k1q;
        const T k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        v = v + c.half_dt * (k1v + k2v);
        q = q + c.half_dt * (k1q + k2q);
    }
};

}  // namespace

const Scheme& heun() {
    static const TileScheme<Heun> scheme(
        {.name = "heun",
         .title = "Heun (RK2)",
         .order = 2,
         .implicit = false,
         .symplectic = false,
         .force_evaluations = 2,
         .stages = 2,
         .damping = "explicit: the force -k q - c v at both stages",
         .color_slot = 1,
         .method = runge_kutta_method(parse_butcher_tableau("1:1/2,1/2"))});
    return scheme;
}

}  // namespace phasespace::sim

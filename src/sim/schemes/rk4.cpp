#include "sim/schemes/rk4.h"

#include "sim/scheme_kernel.h"
#include "sim/schemes/butcher.h"

namespace phasespace::sim {
namespace {

template <class T>
struct Rk4 {
    struct Coeffs {
        T nw2, g;  // -k/m, c/m
        Scalar<T> dt, half_dt, sixth_dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {-w2, g, dt, dt / 2, dt / 6}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const T v2 = v + c.half_dt * k1v, q2 = q + c.half_dt * k1q;
        const T k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        const T v3 = v + c.half_dt * k2v, q3 = q + c.half_dt * k2q;
        const T k3v = acceleration<D>(q3, v3, c.nw2, c.g), k3q = v3;
        const T v4 = v + c.dt * k3v, q4 = q + c.dt * k3q;
        const T k4v = acceleration<D>(q4, v4, c.nw2, c.g), k4q = v4;
        v = v + c.sixth_dt * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        q = q + c.sixth_dt * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    }
};

}  // namespace

const Scheme& rk4() {
    static const TileScheme<Rk4> scheme(
        {.name = "rk4",
         .title = "RK4",
         .order = 4,
         .implicit = false,
         .symplectic = false,
         .force_evaluations = 4,
         .stages = 4,
         .damping = "explicit: the force -k q - c v at all four stages",
         .color_slot = 2,
         .method = runge_kutta_method(parse_butcher_tableau("1/2;0,1/2;0,0,1:1/6,1/3,1/3,1/6"))});
    return scheme;
}

}  // namespace phasespace::sim

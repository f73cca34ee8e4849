#include "sim/schemes/rk3.h"

#include "sim/scheme_kernel.h"
#include "sim/schemes/butcher.h"

namespace phasespace::sim {
namespace {

template <class T>
struct Rk3 {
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
        const T v3 = v + c.dt * (2.0 * k2v - k1v), q3 = q + c.dt * (2.0 * k2q - k1q);
        const T k3v = acceleration<D>(q3, v3, c.nw2, c.g), k3q = v3;
        v = v + c.sixth_dt * (k1v + 4.0 * k2v + k3v);
        q = q + c.sixth_dt * (k1q + 4.0 * k2q + k3q);
    }
};

}  // namespace

const Scheme& rk3() {
    static const TileScheme<Rk3> scheme(
        {.name = "rk3",
         .title = "Kutta RK3",
         .order = 3,
         .implicit = false,
         .symplectic = false,
         .force_evaluations = 3,
         .stages = 3,
         .damping = "explicit: the force -k q - c v at all three stages",
         .color_slot = 10,
         .method = runge_kutta_method(parse_butcher_tableau("1/2;-1,2:1/6,2/3,1/6"))});
    return scheme;
}

}  // namespace phasespace::sim

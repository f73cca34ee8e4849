#include "sim/schemes/ralston.h"

#include "sim/scheme_kernel.h"
#include "sim/schemes/butcher.h"

namespace phasespace::sim {
namespace {

template <class T>
struct Ralston {
    struct Coeffs {
        T nw2, g;  // -k/m, c/m
        Scalar<T> dt, two_thirds_dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {-w2, g, dt, dt * (2.0 / 3.0)}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T k1v = acceleration<D>(q, v, c.nw2, c.g), k1q = v;
        const T v2 = v + c.two_thirds_dt * k1v, q2 = q + c.two_thirds_dt * k1q;
        const T k2v = acceleration<D>(q2, v2, c.nw2, c.g), k2q = v2;
        v = v + c.dt * (0.25 * k1v + 0.75 * k2v);
        q = q + c.dt * (0.25 * k1q + 0.75 * k2q);
    }
};

}  // namespace

const Scheme& ralston() {
    static const TileScheme<Ralston> scheme(
        {.name = "ralston",
         .title = "Ralston",
         .order = 2,
         .implicit = false,
         .symplectic = false,
         .force_evaluations = 2,
         .stages = 2,
         .damping = "explicit: the force -k q - c v at both stages",
         .color_slot = 9,
         .method = runge_kutta_method(parse_butcher_tableau("2/3:1/4,3/4"))});
    return scheme;
}

}  // namespace phasespace::sim

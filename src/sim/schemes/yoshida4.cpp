#include "sim/schemes/yoshida4.h"

#include <cmath>

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

/// Yoshida's triple jump of velocity Verlet, weights w1, w0 = -2^(1/3) w1, w1. Damping enters
/// every half kick as the exact flow of v' = -(k q + c v) / m with q held fixed, over the half
/// step h = w dt / 2:  v <- e v - a phi q,  e = exp(-h c/m),  a = h k/m,
/// phi = (1 - e) / (h c/m) (-> 1 as c -> 0). That kick is finite for every h of either sign (the
/// negative middle weight has no pole, unlike an implicit 1 / (1 + h c/m)), and the substep
/// (kick, drift, kick) is symmetric, so the composition keeps order 4 with damping.
template <class T>
struct Yoshida4 {
    using R = Scalar<T>;
    struct Substep {
        T a, e, aphi;  // h k/m, exp(-h c/m), h k/m phi(h c/m)
        R dt;
    };
    struct Coeffs {
        Substep outer, inner;
    };
    static Substep substep(T w2, T g, R dt) {
        const R h = 0.5 * dt;
        const T e = lanewise(g, [h](R gi) { return exp_of(-h * gi); });
        const T phi = lanewise(g, [h](R gi) {
            const R x = h * gi;
            return x == 0 ? R(1) : -expm1_of(-x) / x;
        });
        const T a = h * w2;
        return {a, e, a * phi, dt};
    }
    Coeffs prepare(T w2, T g, R dt) const {
        const R cbrt2 = cbrt_of(R(2));
        const R w1 = 1 / (2 - cbrt2), w0 = -cbrt2 * w1;
        return {substep(w2, g, w1 * dt), substep(w2, g, w0 * dt)};
    }
    template <class D>
    static T kick(T v, T q, const Substep& c) {
        if constexpr (D::on) {
            return c.e * v - c.aphi * q;
        } else {
            return v - c.a * q;
        }
    }
    template <class D>
    static void verlet(T& q, T& v, const Substep& c) {
        const T vh = kick<D>(v, q, c);
        q = q + c.dt * vh;
        v = kick<D>(vh, q, c);
    }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        verlet<D>(q, v, c.outer);
        verlet<D>(q, v, c.inner);
        verlet<D>(q, v, c.outer);
    }
};

}  // namespace

const Scheme& yoshida4() {
    static const TileScheme<Yoshida4> scheme(
        {.name = "yoshida4",
         .title = "Yoshida 4",
         .order = 4,
         .implicit = false,
         .symplectic = true,
         .force_evaluations = 3,
         .stages = 3,
         .damping = "each half kick of each Verlet substep (weight w, h = w dt/2, w < 0 in the "
                    "middle) is the exact flow of v' = -(k q + c v)/m at fixed q: v' = e^(-h c/m) "
                    "v - (k/c) (1 - e^(-h c/m)) q; no pole for any c, symmetric, order 4",
         .color_slot = 11,
         .method = force_method(ForceMethod::Kind::yoshida4)});
    return scheme;
}

}  // namespace phasespace::sim

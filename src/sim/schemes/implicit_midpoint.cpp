#include "sim/schemes/implicit_midpoint.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

template <class T>
struct ImplicitMidpoint {
    struct Coeffs {
        T alpha, beta;  // (1 - h c/m - h^2 k/m) / D, dt k/m / D, D = 1 + h c/m + h^2 k/m
        Scalar<T> h;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const {
        const Scalar<T> h = 0.5 * dt;
        const T inv = 1.0 / (1.0 + h * g + h * h * w2);
        return {(1.0 - h * g - h * h * w2) * inv, dt * w2 * inv, h};
    }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        const T v1 = c.alpha * v - c.beta * q;
        q = q + c.h * (v + v1);
        v = v1;
    }
};

}  // namespace

const Scheme& implicit_midpoint() {
    static const TileScheme<ImplicitMidpoint> scheme(
        {.name = "implicit-midpoint",
         .title = "Implicit midpoint",
         .order = 2,
         .implicit = true,
         .symplectic = true,
         .force_evaluations = 1,
         .stages = 1,
         .damping =
             "implicit: the force -k q - c v at the midpoint (Y + Y') / 2, solved in closed form",
         .color_slot = 7,
         .method = force_method(ForceMethod::Kind::implicit_midpoint)});
    return scheme;
}

}  // namespace phasespace::sim

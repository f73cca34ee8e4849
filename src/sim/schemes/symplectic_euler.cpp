#include "sim/schemes/symplectic_euler.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

template <class T>
struct SymplecticEuler {
    struct Coeffs {
        T a, b;  // dt k/m, dt c/m
        Scalar<T> dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {dt * w2, dt * g, dt}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        v = damp<D>(v - c.a * q, c.b, v);
        q = q + c.dt * v;
    }
};

}  // namespace

const Scheme& symplectic_euler() {
    static const TileScheme<SymplecticEuler> scheme(
        {.name = "symplectic-euler",
         .title = "Symplectic Euler",
         .order = 1,
         .implicit = false,
         .symplectic = true,
         .force_evaluations = 1,
         .stages = 1,
         .damping = "explicit in the kick: v' = v - dt (k q + c v) / m, then q' = q + dt v' (area "
                    "shrinks by 1 - dt c/m per step)",
         .color_slot = 4,
         .modified_energy = ModifiedEnergy::minus_qv,
         .method = force_method(ForceMethod::Kind::symplectic_euler)});
    return scheme;
}

}  // namespace phasespace::sim

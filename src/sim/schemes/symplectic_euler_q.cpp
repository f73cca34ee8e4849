#include "sim/schemes/symplectic_euler_q.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

template <class T>
struct SymplecticEulerQ {
    struct Coeffs {
        T a, b;  // dt k/m, dt c/m
        Scalar<T> dt;
    };
    Coeffs prepare(T w2, T g, Scalar<T> dt) const { return {dt * w2, dt * g, dt}; }
    template <class D>
    void step(T& q, T& v, const Coeffs& c) const {
        q = q + c.dt * v;
        v = damp<D>(v - c.a * q, c.b, v);
    }
};

}  // namespace

const Scheme& symplectic_euler_q() {
    static const TileScheme<SymplecticEulerQ> scheme(
        {.name = "symplectic-euler-q",
         .title = "Symplectic Euler (q first)",
         .order = 1,
         .implicit = false,
         .symplectic = true,
         .force_evaluations = 1,
         .stages = 1,
         .damping = "explicit in the kick: q' = q + dt v, then v' = v - dt (k q' + c v) / m (area "
                    "shrinks by 1 - dt c/m per step)",
         .color_slot = 5,
         .modified_energy = ModifiedEnergy::plus_qv,
         .method = force_method(ForceMethod::Kind::symplectic_euler_q)});
    return scheme;
}

}  // namespace phasespace::sim

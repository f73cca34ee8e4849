#include "sim/schemes/symplectic_euler_q.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct SymplecticEulerQ {
    struct Coeffs {
        Pack a, b;  // dt k/m, dt c/m
        double dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {dt * w2, dt * g, dt}; }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        q = q + c.dt * v;
        v = damp<D>(v - c.a * q, c.b, v);
    }
};

}  // namespace

const Scheme& symplectic_euler_q() {
    static const TileScheme<SymplecticEulerQ> scheme({.name = "symplectic-euler-q",
                                                      .title = "Symplectic Euler (q first)",
                                                      .order = 1,
                                                      .implicit = false,
                                                      .symplectic = true,
                                                      .force_evaluations = 1,
                                                      .stages = 1,
                                                      .color_slot = 5,
                                                      .modified_energy = ModifiedEnergy::plus_qv});
    return scheme;
}

}  // namespace phasespace::sim

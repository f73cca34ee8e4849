#include "sim/schemes/symplectic_euler.h"

#include "sim/scheme_kernel.h"

namespace phasespace::sim {
namespace {

struct SymplecticEuler {
    struct Coeffs {
        Pack a, b;  // dt k/m, dt c/m
        double dt;
    };
    Coeffs prepare(Pack w2, Pack g, double dt) const { return {dt * w2, dt * g, dt}; }
    template <class D>
    void step(Pack& q, Pack& v, const Coeffs& c) const {
        v = damp<D>(v - c.a * q, c.b, v);
        q = q + c.dt * v;
    }
};

}  // namespace

const Scheme& symplectic_euler() {
    static const TileScheme<SymplecticEuler> scheme({.name = "symplectic-euler",
                                                     .title = "Symplectic Euler",
                                                     .order = 1,
                                                     .implicit = false,
                                                     .symplectic = true,
                                                     .force_evaluations = 1,
                                                     .stages = 1,
                                                     .color_slot = 4,
                                                     .modified_energy = ModifiedEnergy::minus_qv});
    return scheme;
}

}  // namespace phasespace::sim

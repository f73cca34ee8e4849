#pragma once
// The time-integration scheme interface and the facts the registry carries for each scheme.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/pack.h"

namespace phasespace::sim {

/// A quadratic form a scheme conserves exactly on the undamped spring (c = 0): its orbits lie
/// on the form's level sets, ellipses tilted by dt (analysis/invariants.h evaluates and draws
/// them).
enum class ModifiedEnergy {
    none,
    minus_qv,  ///< m v^2 / 2 + k q^2 / 2 - dt k q v / 2 (symplectic Euler, velocity first)
    plus_qv,   ///< m v^2 / 2 + k q^2 / 2 + dt k q v / 2 (symplectic Euler, position first)
};

/// How a scheme steps a general force law a = f(t, q, v) / m (sim/force_step.h): the linear
/// model keeps each scheme's own kernel; a general force goes through the one stepper of its
/// family. Explicit Runge-Kutta schemes carry their tableau (stage i at t + c_i dt).
struct ForceMethod {
    enum class Kind {
        runge_kutta,         ///< explicit RK over Y = (v, q) with tableau a, b
        symplectic_euler,    ///< v' = v + dt a(t, q, v), q' = q + dt v'
        symplectic_euler_q,  ///< q' = q + dt v, v' = v + dt a(t + dt, q', v)
        velocity_verlet,     ///< half kick at (t, q, v), drift, half kick at (t + dt, q', v_h)
        yoshida4,            ///< three Verlet substeps of weights w1, w0, w1
        backward_euler,      ///< v' = v + dt a(t + dt, q + dt v', v') by Newton in v'
        implicit_midpoint,   ///< v' = v + dt a(t + dt/2, q + dt/4 (v + v'), (v + v')/2), Newton in
                             ///< v'
    };
    Kind kind = Kind::runge_kutta;
    int stages = 0;         ///< runge_kutta: stages s
    std::vector<double> a;  ///< runge_kutta: s x s, row-major, zero on and above the diagonal
    std::vector<double> b;  ///< runge_kutta: s weights
};

/// The ForceMethod of a family without a tableau.
inline ForceMethod force_method(ForceMethod::Kind kind) {
    ForceMethod m;
    m.kind = kind;
    return m;
}

/// What a user asks about a scheme: everything its users need, so that no other layer tells
/// schemes apart by name.
struct SchemeInfo {
    std::string name;           ///< kebab-case, used on the command line and in scene files
    std::string title;          ///< for legends, e.g. "Forward Euler"
    int order = 1;              ///< order of accuracy of the global error
    bool implicit = false;      ///< solves for the new state (closed form for the linear model)
    bool symplectic = false;    ///< preserves phase-space area when undamped (c = 0)
    int force_evaluations = 1;  ///< force evaluations per step (FSAL reuse counted once)
    int stages = 1;             ///< stages per step
    std::string damping;        ///< how the damping term -c v / m enters the step (one line)
    int color_slot = -1;        ///< its fixed slot in plot's scheme palette; -1: none (grey)
    ModifiedEnergy modified_energy = ModifiedEnergy::none;  ///< the one it conserves, if any
    ForceMethod method;                                     ///< how it steps a general force law
};

/// Quadruple precision for the step-matrix analysis (GCC's __float128, a 113-bit mantissa:
/// 2^-113 ~ 1e-34; libquadmath for its functions), so that det M - 1 and |lambda| - 1 down to
/// ~1e-30 keep their sign and leading digits (RK4 at omega dt = 1e-3: det M - 1 = -1.4e-20).
__extension__ typedef __float128 Real;

/// The matrix M of one step of the linear model, Y' = M Y with Y = (v, q), each entry computed
/// by the scheme's own kernel instantiated on Real (one lane, no SIMD).
struct RealStepMatrix {
    Real vv = 1, vq = 0;  ///< v' = vv v + vq q
    Real qv = 0, qq = 1;  ///< q' = qv v + qq q
};

/// The per-spring parameters of one tile, as the kernels use them.
struct TileParams {
    Pack w2[kTilePacks];  ///< k / m  [1/s^2]
    Pack g[kTilePacks];   ///< c / m  [1/s]
};

/// Where a tile writes recorded samples: sample row r of spring lane i is at
/// q[r * stride + i] (and v likewise). Rows are recorded after every `every`-th step.
struct TileRecorder {
    double* q = nullptr;
    double* v = nullptr;
    std::size_t stride = 0;       ///< distance between sample rows [doubles]
    std::size_t lanes = 0;        ///< valid lanes in this tile (<= kTileSprings)
    std::int64_t every = 1;       ///< record after each `every`-th step
    std::int64_t first_step = 0;  ///< global index of the step before this call's first step
    /// Write rows with non-temporal (streaming) stores, past the caches: for trajectories much
    /// larger than the caches, where the rows are not read again soon (no read for ownership
    /// of each line: about twice the write bandwidth). q and v must then be 64-byte aligned.
    bool stream = false;
};

/// A time integrator for m q'' = -k q - c q'. The shared step signature: advance a tile of
/// kTileSprings springs (state q, v in place) by `steps` steps of size `dt` [s], optionally
/// recording samples. Implementations are stateless and safe to call from many threads.
class Scheme {
  public:
    virtual ~Scheme() = default;
    virtual const SchemeInfo& info() const = 0;
    /// @param[in,out] q, v  kTilePacks packs of positions [m] and velocities [m/s]
    /// @param[in] params    the tile's k/m and c/m
    /// @param[in] rec       where to record samples, or nullptr
    virtual void advance(Pack* q, Pack* v, const TileParams& params, double dt, std::int64_t steps,
                         const TileRecorder* rec) const = 0;
    /// The step matrix at (dt, w2 = k/m, g = c/m), in extended precision: the same kernel as
    /// `advance`, run once on the unit states (1, 0) and (0, 1) in Real arithmetic.
    virtual RealStepMatrix step_matrix(Real dt, Real w2, Real g) const = 0;
};

}  // namespace phasespace::sim

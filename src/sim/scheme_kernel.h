#pragma once
// The tile driver every scheme shares: a scheme file defines a small kernel template K<T>, T the
// value type (Pack: 8 springs at once; Real: one spring in extended precision), R = Scalar<T>:
//   struct Coeffs;                                     per-pack constants for one dt
//   Coeffs prepare(T w2, T g, R dt) const;             w2 = k/m, g = c/m
//   template <class D>
//   void step(T& q, T& v, const Coeffs& c) const;      one step
// and TileScheme<K> runs K<Pack> over a tile, keeping the tile's state in registers across
// steps, and K<Real> once on the unit states for the step matrix (analysis/step_matrix.h), so
// the analysed matrix is the stepped one, from one definition per scheme.
// D is Damped or Undamped: a tile whose springs all have c = 0 runs without the damping
// arithmetic, which gives the same bits for finite states (x - 0 * v = x). Included by
// scheme sources only.

#include <immintrin.h>
#include <quadmath.h>

#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "sim/scheme.h"

namespace phasespace::sim {

/// The scalar of a kernel value type: double for Pack, T itself for a scalar.
template <class T>
struct ScalarOf {
    using type = T;
};
template <>
struct ScalarOf<Pack> {
    using type = double;
};
template <class T>
using Scalar = typename ScalarOf<T>::type;

/// The library functions kernels need, for double and Real alike.
inline double exp_of(double x) { return std::exp(x); }
inline Real exp_of(Real x) { return expq(x); }
inline double expm1_of(double x) { return std::expm1(x); }
inline Real expm1_of(Real x) { return expm1q(x); }
inline double cbrt_of(double x) { return std::cbrt(x); }
inline Real cbrt_of(Real x) { return cbrtq(x); }

/// f applied to every lane of x (to x itself for a scalar): for per-spring constants that need
/// a library function (exp, expm1), computed once per run in `prepare`.
template <class T, class F>
inline T lanewise(T x, F f) {
    if constexpr (std::is_same_v<T, Pack>) {
        Pack out;
        for (std::size_t i = 0; i < kPackLanes; ++i) out[i] = f(x[i]);
        return out;
    } else {
        return f(x);
    }
}

/// Writes the 8 lanes of `x` to the 64-byte aligned `to` past the caches (a non-temporal
/// store: no read for ownership of the line).
inline void stream_pack(double* to, Pack x) {
#if defined(__AVX512F__)
    _mm512_stream_pd(to, reinterpret_cast<__m512d>(x));
#else
    const double* lanes = reinterpret_cast<const double*>(&x);
    for (std::size_t i = 0; i < kPackLanes; i += 2) _mm_stream_pd(to + i, _mm_loadu_pd(lanes + i));
#endif
}

/// Damping policies a kernel's step is instantiated for.
struct Damped {
    static constexpr bool on = true;
};
struct Undamped {
    static constexpr bool on = false;
};

/// The model's acceleration a = -(k q + c v) / m, with nw2 = -k/m and g = c/m.
template <class D, class T>
inline T acceleration(T q, T v, T nw2, T g) {
    if constexpr (D::on) {
        return nw2 * q - g * v;
    } else {
        return nw2 * q;
    }
}

/// x - b v: an explicit damping term (b = dt c/m).
template <class D, class T>
inline T damp(T x, T b, T v) {
    if constexpr (D::on) {
        return x - b * v;
    } else {
        return x;
    }
}

/// x * inv with inv = 1 / (1 + dt c/m): an implicit damping solve.
template <class D, class T>
inline T damp_implicit(T x, T inv) {
    if constexpr (D::on) {
        return x * inv;
    } else {
        return x;
    }
}

template <template <class> class K>
class TileScheme final : public Scheme {
  public:
    using S = K<Pack>;
    explicit TileScheme(SchemeInfo info, K<Pack> kernel = {}, K<Real> real_kernel = {})
        : info_(std::move(info)), kernel_(std::move(kernel)), real_(std::move(real_kernel)) {}

    const SchemeInfo& info() const override { return info_; }

    RealStepMatrix step_matrix(Real dt, Real w2, Real g) const override {
        return g != 0 ? real_step<Damped>(dt, w2, g) : real_step<Undamped>(dt, w2, g);
    }

    void advance(Pack* q, Pack* v, const TileParams& params, double dt, std::int64_t steps,
                 const TileRecorder* rec) const override {
        bool damped = false;
        for (std::size_t j = 0; j < kTilePacks; ++j)
            for (std::size_t i = 0; i < kPackLanes; ++i) damped |= params.g[j][i] != 0;
        if (damped) {
            run<Damped>(q, v, params, dt, steps, rec);
        } else {
            run<Undamped>(q, v, params, dt, steps, rec);
        }
    }

  private:
    template <class D>
    RealStepMatrix real_step(Real dt, Real w2, Real g) const {
        const typename K<Real>::Coeffs c = real_.prepare(w2, g, dt);
        Real q0 = 0, v0 = 1, q1 = 1, v1 = 0;
        real_.template step<D>(q0, v0, c);
        real_.template step<D>(q1, v1, c);
        return {.vv = v0, .vq = v1, .qv = q0, .qq = q1};
    }

    template <class D>
    void run(Pack* q, Pack* v, const TileParams& params, double dt, std::int64_t steps,
             const TileRecorder* rec) const {
        typename S::Coeffs c[kTilePacks];
#pragma GCC unroll 8
        for (std::size_t j = 0; j < kTilePacks; ++j)
            c[j] = kernel_.prepare(params.w2[j], params.g[j], dt);
        Pack qs[kTilePacks], vs[kTilePacks];
#pragma GCC unroll 8
        for (std::size_t j = 0; j < kTilePacks; ++j) qs[j] = q[j], vs[j] = v[j];

        if (rec == nullptr) {
            for (std::int64_t s = 0; s < steps; ++s) {
#pragma GCC unroll 8
                for (std::size_t j = 0; j < kTilePacks; ++j)
                    kernel_.template step<D>(qs[j], vs[j], c[j]);
            }
        } else {
            const std::int64_t every = rec->every;
            std::int64_t step = rec->first_step;
            std::int64_t next = (step / every + 1) * every;
            for (std::int64_t s = 0; s < steps; ++s) {
#pragma GCC unroll 8
                for (std::size_t j = 0; j < kTilePacks; ++j)
                    kernel_.template step<D>(qs[j], vs[j], c[j]);
                if (++step == next) {
                    store(*rec, static_cast<std::size_t>(step / every), qs, vs);
                    next += every;
                }
            }
        }
#pragma GCC unroll 8
        for (std::size_t j = 0; j < kTilePacks; ++j) q[j] = qs[j], v[j] = vs[j];
        // streamed rows are weakly ordered: visible to other threads before this returns
        if (rec != nullptr && rec->stream) _mm_sfence();
    }

    /// Writes all lanes of the tile to sample row `row` (rows are padded to whole tiles).
    static void store(const TileRecorder& rec, std::size_t row, const Pack* qs, const Pack* vs) {
        if (rec.stream) {
            double* qd = rec.q + row * rec.stride;
            double* vd = rec.v + row * rec.stride;
#pragma GCC unroll 8
            for (std::size_t j = 0; j < kTilePacks; ++j) {
                stream_pack(qd + j * kPackLanes, qs[j]);
                stream_pack(vd + j * kPackLanes, vs[j]);
            }
            return;
        }
        typedef double UnalignedPack __attribute__((vector_size(sizeof(Pack)), aligned(8)));
        auto* qd = reinterpret_cast<UnalignedPack*>(rec.q + row * rec.stride);
        auto* vd = reinterpret_cast<UnalignedPack*>(rec.v + row * rec.stride);
#pragma GCC unroll 8
        for (std::size_t j = 0; j < kTilePacks; ++j) qd[j] = qs[j], vd[j] = vs[j];
    }

    SchemeInfo info_;
    S kernel_;
    K<Real> real_;
};

}  // namespace phasespace::sim

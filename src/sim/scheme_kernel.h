#pragma once
// The tile driver every scheme shares: a scheme file defines a small kernel type S with
//   struct Coeffs;                                     per-pack constants for one dt
//   Coeffs prepare(Pack w2, Pack g, double dt) const;  w2 = k/m, g = c/m
//   template <class D>
//   void step(Pack& q, Pack& v, const Coeffs& c) const;  one step of 8 springs
// and TileScheme<S> runs it over a tile, keeping the tile's state in registers across steps.
// D is Damped or Undamped: a tile whose springs all have c = 0 runs without the damping
// arithmetic, which gives the same bits for finite states (x - 0 * v = x). Included by
// scheme sources only.

#include <utility>

#include "sim/scheme.h"

namespace phasespace::sim {

/// Damping policies a kernel's step is instantiated for.
struct Damped {
    static constexpr bool on = true;
};
struct Undamped {
    static constexpr bool on = false;
};

/// The model's acceleration a = -(k q + c v) / m, with nw2 = -k/m and g = c/m.
template <class D>
inline Pack acceleration(Pack q, Pack v, Pack nw2, Pack g) {
    if constexpr (D::on) {
        return nw2 * q - g * v;
    } else {
        return nw2 * q;
    }
}

/// x - b v: an explicit damping term (b = dt c/m).
template <class D>
inline Pack damp(Pack x, Pack b, Pack v) {
    if constexpr (D::on) {
        return x - b * v;
    } else {
        return x;
    }
}

/// x * inv with inv = 1 / (1 + dt c/m): an implicit damping solve.
template <class D>
inline Pack damp_implicit(Pack x, Pack inv) {
    if constexpr (D::on) {
        return x * inv;
    } else {
        return x;
    }
}

template <class S>
class TileScheme final : public Scheme {
  public:
    explicit TileScheme(SchemeInfo info, S kernel = {})
        : info_(std::move(info)), kernel_(std::move(kernel)) {}

    const SchemeInfo& info() const override { return info_; }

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
    }

    /// Writes all lanes of the tile to sample row `row` (rows are padded to whole tiles).
    static void store(const TileRecorder& rec, std::size_t row, const Pack* qs, const Pack* vs) {
        typedef double UnalignedPack __attribute__((vector_size(sizeof(Pack)), aligned(8)));
        auto* qd = reinterpret_cast<UnalignedPack*>(rec.q + row * rec.stride);
        auto* vd = reinterpret_cast<UnalignedPack*>(rec.v + row * rec.stride);
#pragma GCC unroll 8
        for (std::size_t j = 0; j < kTilePacks; ++j) qd[j] = qs[j], vd[j] = vs[j];
    }

    SchemeInfo info_;
    S kernel_;
};

}  // namespace phasespace::sim

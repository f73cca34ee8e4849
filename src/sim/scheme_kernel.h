#pragma once
// The tile driver every scheme shares: a scheme file defines a small kernel type S with
//   struct Coeffs;                                   per-pack constants for one dt
//   Coeffs prepare(Pack w2, Pack g, double dt) const;  w2 = k/m, g = c/m
//   void step(Pack& q, Pack& v, const Coeffs& c) const; one step of 8 springs
// and TileScheme<S> runs it over a tile, keeping the tile's state in registers across steps.
// Included by scheme sources only.

#include <cstring>
#include <utility>

#include "sim/scheme.h"

namespace phasespace::sim {

template <class S>
class TileScheme final : public Scheme {
  public:
    explicit TileScheme(SchemeInfo info, S kernel = {})
        : info_(std::move(info)), kernel_(std::move(kernel)) {}

    const SchemeInfo& info() const override { return info_; }

    void advance(Pack* q, Pack* v, const TileParams& params, double dt, std::int64_t steps,
                 const TileRecorder* rec) const override {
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
                for (std::size_t j = 0; j < kTilePacks; ++j) kernel_.step(qs[j], vs[j], c[j]);
            }
        } else {
            const std::int64_t every = rec->every;
            std::int64_t step = rec->first_step;
            std::int64_t next = (step / every + 1) * every;
            for (std::int64_t s = 0; s < steps; ++s) {
#pragma GCC unroll 8
                for (std::size_t j = 0; j < kTilePacks; ++j) kernel_.step(qs[j], vs[j], c[j]);
                if (++step == next) {
                    store(*rec, static_cast<std::size_t>(step / every), qs, vs);
                    next += every;
                }
            }
        }
#pragma GCC unroll 8
        for (std::size_t j = 0; j < kTilePacks; ++j) q[j] = qs[j], v[j] = vs[j];
    }

  private:
    static void store(const TileRecorder& rec, std::size_t row, const Pack* qs, const Pack* vs) {
        double* qd = rec.q + row * rec.stride;
        double* vd = rec.v + row * rec.stride;
        if (rec.lanes == kTileSprings) {
#pragma GCC unroll 8
            for (std::size_t j = 0; j < kTilePacks; ++j) {
                std::memcpy(qd + j * kPackLanes, &qs[j], sizeof(Pack));
                std::memcpy(vd + j * kPackLanes, &vs[j], sizeof(Pack));
            }
        } else {
            std::memcpy(qd, qs, rec.lanes * sizeof(double));
            std::memcpy(vd, vs, rec.lanes * sizeof(double));
        }
    }

    SchemeInfo info_;
    S kernel_;
};

}  // namespace phasespace::sim

namespace phasespace::sim {

/// The model's acceleration a = -(k q + c v) / m, written with w2 = k/m and g = c/m.
inline Pack acceleration(Pack q, Pack v, Pack w2, Pack g) { return -(w2 * q) - g * v; }

}  // namespace phasespace::sim

#include "sim/stepper.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/parallel.h"
#include "sim/run.h"

namespace phasespace::sim {
namespace {

struct Tile {
    Pack q[kTilePacks], v[kTilePacks];
};

double* lanes(Pack* p) { return reinterpret_cast<double*>(p); }

}  // namespace

TileStepper::TileStepper(const Scheme& scheme, Ensemble& ensemble, int threads)
    : scheme_(scheme), e_(ensemble) {
    validate_parameters(ensemble);
    if (ensemble.general_force())
        throw InvalidInput("the tile stepper steps the linear law only, not " +
                           ensemble.force->formula());
    const std::size_t n = ensemble.size();
    const std::size_t tiles = (n + kTileSprings - 1) / kTileSprings;
    workers_ = std::max<std::size_t>(
        1, std::min<std::size_t>(static_cast<std::size_t>(core::thread_count(threads)), tiles));
    const bool uniform = std::all_of(ensemble.m.begin(), ensemble.m.end(),
                                     [&](double x) { return x == ensemble.m[0]; }) &&
                         std::all_of(ensemble.k.begin(), ensemble.k.end(),
                                     [&](double x) { return x == ensemble.k[0]; }) &&
                         std::all_of(ensemble.c.begin(), ensemble.c.end(),
                                     [&](double x) { return x == ensemble.c[0]; });
    if (uniform) {
        uniform_w2_ = ensemble.k[0] / ensemble.m[0];
        uniform_g_ = ensemble.c[0] / ensemble.m[0];
        return;
    }
    w2_.resize(n), g_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        w2_[i] = ensemble.k[i] / ensemble.m[i];
        g_[i] = ensemble.c[i] / ensemble.m[i];
    }
}

void TileStepper::step(double dt, std::int64_t steps, std::int64_t every,
                       const TileVisitor& visit) {
    RunParams p;
    p.dt = dt, p.steps = steps, p.every = every;
    validate(p);
    const std::size_t n = e_.size();
    const std::size_t tiles = (n + kTileSprings - 1) / kTileSprings;
    TileParams uniform{};
    for (std::size_t j = 0; j < kTilePacks; ++j) {
        uniform.w2[j] = splat(uniform_w2_);
        uniform.g[j] = splat(uniform_g_);
    }
    auto work = [&](std::size_t worker) {
        const std::size_t begin = tiles * worker / workers_, end = tiles * (worker + 1) / workers_;
        Tile tile{};
        TileParams own{};
        for (std::size_t t = begin; t < end; ++t) {
            const std::size_t first = t * kTileSprings, count = std::min(kTileSprings, n - first);
            if (count < kTileSprings) tile = Tile{};
            std::memcpy(lanes(tile.q), &e_.q[first], count * sizeof(double));
            std::memcpy(lanes(tile.v), &e_.v[first], count * sizeof(double));
            const TileParams* tp = &uniform;
            if (!w2_.empty()) {
                own = TileParams{};
                std::memcpy(lanes(own.w2), &w2_[first], count * sizeof(double));
                std::memcpy(lanes(own.g), &g_[first], count * sizeof(double));
                tp = &own;
            }
            if (steps == 0 && visit) visit(worker, first, lanes(tile.q), lanes(tile.v), count);
            for (std::int64_t s = 0; s < steps; s += every) {
                scheme_.advance(tile.q, tile.v, *tp, dt, std::min(every, steps - s), nullptr);
                if (visit) visit(worker, first, lanes(tile.q), lanes(tile.v), count);
            }
            std::memcpy(&e_.q[first], lanes(tile.q), count * sizeof(double));
            std::memcpy(&e_.v[first], lanes(tile.v), count * sizeof(double));
        }
    };
    core::parallel_for(workers_, static_cast<int>(workers_), work);
}

}  // namespace phasespace::sim

#include "sim/stepper.h"

#include <algorithm>
#include <atomic>
#include <bitset>
#include <cmath>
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
const double* lanes(const Pack* p) { return reinterpret_cast<const double*>(p); }

/// Whether lane i of the tile holds a finite q and v.
bool finite_lane(const Tile& t, std::size_t i) {
    return std::isfinite(lanes(t.q)[i]) && std::isfinite(lanes(t.v)[i]);
}

}  // namespace

TileStepper::TileStepper(const Scheme& scheme, Ensemble& ensemble, int threads,
                         core::StopToken stop)
    : scheme_(scheme), e_(ensemble), stop_(stop) {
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

bool TileStepper::step(double dt, std::int64_t steps, std::int64_t every,
                       const TileVisitor& visit) {
    RunParams p;
    p.dt = dt, p.steps = steps, p.every = every;
    validate(p);
    // after every `every`-th step and the last; once, unstepped, for no steps
    std::vector<std::int64_t> at;
    for (std::int64_t s = std::min(every, steps); s < steps; s += every) at.push_back(s);
    at.push_back(steps);
    StepVisitor indexed;
    if (visit)
        indexed = [&visit](std::size_t worker, std::size_t, std::size_t first, const double* q,
                           const double* v,
                           std::size_t count) { visit(worker, first, q, v, count); };
    return step_visiting(dt, steps, at, indexed);
}

bool TileStepper::step_visiting(double dt, std::int64_t steps, std::span<const std::int64_t> at,
                                const StepVisitor& visit, std::int64_t* nonfinite,
                                std::int64_t first_step) {
    RunParams p;
    p.dt = dt, p.steps = steps;
    validate(p);
    for (std::size_t j = 0; j < at.size(); ++j)
        if (at[j] < 0 || at[j] > steps || (j > 0 && at[j] < at[j - 1]))
            throw InvalidRunParams(RunParam::steps,
                                   "tile stepper: visit steps must ascend within [0, steps]");
    const std::size_t n = e_.size();
    const std::size_t tiles = (n + kTileSprings - 1) / kTileSprings;
    TileParams uniform{};
    for (std::size_t j = 0; j < kTilePacks; ++j) {
        uniform.w2[j] = splat(uniform_w2_);
        uniform.g[j] = splat(uniform_g_);
    }
    std::atomic<bool> cut = false;
    auto work = [&](std::size_t worker) {
        const std::size_t begin = tiles * worker / workers_, end = tiles * (worker + 1) / workers_;
        Tile tile{};
        TileParams own{};
        for (std::size_t t = begin; t < end; ++t) {
            if (stop_.requested()) {  // between tiles: the rest stays as it was
                cut = true;
                return;
            }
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
            // steps s0 + 1 ... s0 + k of the tile; with `nonfinite`, the lanes that overflow
            // in them are replayed from s0 one step at a time to the step they overflowed at
            const auto advance = [&](std::int64_t s0, std::int64_t k) {
                if (k <= 0) return;
                if (nonfinite == nullptr) {
                    scheme_.advance(tile.q, tile.v, *tp, dt, k, nullptr);
                    return;
                }
                const Tile start = tile;
                scheme_.advance(tile.q, tile.v, *tp, dt, k, nullptr);
                std::bitset<kTileSprings> fresh;
                for (std::size_t i = 0; i < count; ++i)
                    if (nonfinite[first + i] < 0 && !finite_lane(tile, i)) fresh.set(i);
                if (fresh.none()) return;  // (the usual case: no copy to replay from)
                Tile replay = start;
                for (std::int64_t j = 1; j <= k && fresh.any(); ++j) {
                    scheme_.advance(replay.q, replay.v, *tp, dt, 1, nullptr);
                    for (std::size_t i = 0; i < count; ++i)
                        if (fresh[i] && !finite_lane(replay, i)) {
                            nonfinite[first + i] = first_step + s0 + j;
                            fresh.reset(i);
                        }
                }
            };
            std::int64_t done = 0;
            for (std::size_t j = 0; j < at.size(); ++j) {
                advance(done, at[j] - done);
                done = at[j];
                if (visit) visit(worker, j, first, lanes(tile.q), lanes(tile.v), count);
            }
            advance(done, steps - done);
            std::memcpy(&e_.q[first], lanes(tile.q), count * sizeof(double));
            std::memcpy(&e_.v[first], lanes(tile.v), count * sizeof(double));
        }
    };
    core::parallel_for(workers_, static_cast<int>(workers_), work);
    return !cut;
}

}  // namespace phasespace::sim

#include "sim/run.h"

#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <bitset>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/format.h"
#include "sim/force_step.h"

namespace phasespace::sim {
namespace {

/// Steps between non-finite checks; a spring found non-finite is replayed to its exact step.
constexpr std::int64_t kCheckInterval = 256;

/// spring_steps_taken()
std::atomic<std::uint64_t> g_spring_steps{0};

void count_steps(std::size_t springs, std::int64_t steps) {
    g_spring_steps.fetch_add(
        static_cast<std::uint64_t>(springs) * static_cast<std::uint64_t>(steps),
        std::memory_order_relaxed);
}

struct Tile {
    Pack q[kTilePacks], v[kTilePacks];
};

bool finite_lane(const Tile& t, std::size_t lane) {
    const double* q = reinterpret_cast<const double*>(t.q);
    const double* v = reinterpret_cast<const double*>(t.v);
    return std::isfinite(q[lane]) && std::isfinite(v[lane]);
}

double* lanes(Pack* p) { return reinterpret_cast<double*>(p); }

/// Trajectories from this size on are written with streaming stores (TileRecorder::stream):
/// well past the last-level cache, so that their rows are not read again from it.
constexpr double kStreamBytes = 64.0 * (1 << 20);

/// Whether a tile's rows from spring `first` on are streamed: a large trajectory, rows that
/// start on 64-byte lines (SampleBuffer pages, strides of whole tiles).
bool streams(const Trajectory& t, std::size_t first) {
    const auto aligned = [](const double* p) {
        return reinterpret_cast<std::uintptr_t>(p) % 64 == 0;
    };
    return Trajectory::bytes(static_cast<double>(t.stride()), static_cast<double>(t.samples())) >=
               kStreamBytes &&
           aligned(t.q_row(0) + first) && aligned(t.v_row(0) + first) && t.stride() % 8 == 0;
}

/// Steps springs [first, first + count) (count <= kTileSprings) of the ensemble through the
/// steps [s0, s0 + n), recording into `traj` when it is set. Springs whose nonfinite_step is
/// still -1 and that overflow in this interval are replayed step by step to find the step.
void run_chunk(const Scheme& scheme, Ensemble& e, std::size_t first, std::size_t count,
               const RunParams& params, Trajectory* traj, std::int64_t s0, std::int64_t n,
               std::int64_t* nonfinite_step) {
    Tile tile{};
    TileParams tp{};
    std::memcpy(lanes(tile.q), &e.q[first], count * sizeof(double));
    std::memcpy(lanes(tile.v), &e.v[first], count * sizeof(double));
    for (std::size_t i = 0; i < count; ++i) {
        lanes(tp.w2)[i] = e.k[first + i] / e.m[first + i];
        lanes(tp.g)[i] = e.c[first + i] / e.m[first + i];
    }
    TileRecorder rec;
    if (traj != nullptr) {
        rec = {.q = traj->q_row(0) + first,
               .v = traj->v_row(0) + first,
               .stride = traj->stride(),
               .every = params.every,
               .first_step = s0,
               .stream = streams(*traj, first)};
    }
    const Tile start = tile;
    scheme.advance(tile.q, tile.v, tp, params.dt, n, traj != nullptr ? &rec : nullptr);
    count_steps(count, n);
    std::bitset<kTileSprings> fresh;
    for (std::size_t i = 0; i < count; ++i) {
        if (nonfinite_step[first + i] < 0 && !finite_lane(tile, i)) fresh.set(i);
    }
    // Replay this interval step by step to find the exact step each lane overflowed.
    Tile replay = start;
    for (std::int64_t j = 1; j <= n && fresh.any(); ++j) {
        scheme.advance(replay.q, replay.v, tp, params.dt, 1, nullptr);
        count_steps(count, 1);
        for (std::size_t i = 0; i < count; ++i) {
            if (fresh[i] && !finite_lane(replay, i)) {
                nonfinite_step[first + i] = s0 + j;
                fresh.reset(i);
            }
        }
    }
    std::memcpy(&e.q[first], lanes(tile.q), count * sizeof(double));
    std::memcpy(&e.v[first], lanes(tile.v), count * sizeof(double));
}

/// Copies the ensemble's current states of springs [first, first + count) into sample row s.
void record_row(const Ensemble& e, std::size_t first, std::size_t count, Trajectory& traj,
                std::size_t s) {
    std::memcpy(traj.q_row(s) + first, &e.q[first], count * sizeof(double));
    std::memcpy(traj.v_row(s) + first, &e.v[first], count * sizeof(double));
}

std::string samples_text(std::size_t springs, const RunParams& p) {
    const std::int64_t samples = Trajectory::sample_count(p.steps, p.every);
    return std::to_string(springs) + " springs x " + std::to_string(samples) + " samples";
}

}  // namespace

std::size_t RunResult::diverged() const {
    return static_cast<std::size_t>(
        std::count_if(nonfinite_step.begin(), nonfinite_step.end(), [](auto s) { return s >= 0; }));
}

void validate(const RunParams& p) {
    if (!(std::isfinite(p.dt) && p.dt > 0)) {
        throw InvalidRunParams(RunParam::dt,
                               "time step dt = " + format_number(p.dt) + " must be finite and > 0");
    }
    if (p.steps < 0) {
        throw InvalidRunParams(RunParam::steps,
                               "steps = " + std::to_string(p.steps) + " must be >= 0");
    }
    if (p.every < 1) {
        throw InvalidRunParams(RunParam::every, "recording stride every = " +
                                                    std::to_string(p.every) + " must be >= 1");
    }
    if (!(std::isfinite(p.newton_tolerance) && p.newton_tolerance > 0)) {
        throw InvalidRunParams(
            RunParam::newton,
            "Newton tolerance " + format_number(p.newton_tolerance) + " must be finite and > 0");
    }
    if (p.newton_iterations < 1 || p.newton_iterations > 10000) {
        throw InvalidRunParams(RunParam::newton, "Newton iterations " +
                                                     std::to_string(p.newton_iterations) +
                                                     " must be between 1 and 10000");
    }
    if (p.threads < 0 || p.threads > 4096) {
        throw InvalidRunParams(RunParam::threads, "threads = " + std::to_string(p.threads) +
                                                      " must be between 0 (all cores) and 4096");
    }
}

void check_trajectory_budget(std::size_t springs, const RunParams& p) {
    const double samples = static_cast<double>(Trajectory::sample_count(p.steps, p.every));
    const double bytes = Trajectory::bytes(static_cast<double>(springs), samples);
    if (bytes > static_cast<double>(p.memory_budget)) {
        throw InvalidRunParams(RunParam::memory_budget,
                               "recording " + samples_text(springs, p) + " needs " +
                                   format_bytes(bytes) + ", over the memory budget of " +
                                   format_bytes(static_cast<double>(p.memory_budget)));
    }
}

std::uint64_t spring_steps_taken() { return g_spring_steps.load(std::memory_order_relaxed); }

namespace {

/// The parameter columns of springs [first, first + n).
ForceColumns columns_at(const Ensemble& e, std::size_t first) {
    ForceColumns c{.m = &e.m[first], .k = &e.k[first], .c = &e.c[first], .p = {}};
    for (const std::vector<double>& col : e.p) c.p.push_back(&col[first]);
    return c;
}

/// run_validated() for a general force law: blocks of kForceBlock springs through
/// advance_force_block, the first Newton failure (lowest step, then spring) thrown.
RunResult run_general(const Scheme& scheme, Ensemble& ensemble, const RunParams& params,
                      Trajectory* trajectory) {
    const std::size_t n = ensemble.size();
    RunResult result;
    result.nonfinite_step.assign(n, -1);
    const std::size_t blocks = (n + kForceBlock - 1) / kForceBlock;
    const std::size_t workers =
        std::min<std::size_t>(static_cast<std::size_t>(core::thread_count(params.threads)), blocks);
    struct Failure {
        std::size_t spring = 0;
        NewtonFailureAt at;
    };
    std::vector<std::optional<Failure>> failures(blocks);
    const ForceStepParams fp{.dt = params.dt,
                             .first_step = params.first_step,
                             .steps = params.steps,
                             .newton_tolerance = params.newton_tolerance,
                             .newton_iterations = params.newton_iterations};
    auto work = [&](std::size_t worker) {
        const std::size_t begin = blocks * worker / workers, end = blocks * (worker + 1) / workers;
        const std::unique_ptr<ForceEvaluator> eval = ensemble.force->evaluator();
        for (std::size_t b = begin; b < end; ++b) {
            const std::size_t first = b * kForceBlock, count = std::min(kForceBlock, n - first);
            TileRecorder rec;
            if (trajectory != nullptr) {
                record_row(ensemble, first, count, *trajectory, 0);
                rec = {.q = trajectory->q_row(0) + first,
                       .v = trajectory->v_row(0) + first,
                       .stride = trajectory->stride(),
                       .lanes = count,
                       .every = params.every,
                       .first_step = 0};
            }
            eval->bind(columns_at(ensemble, first), count);
            ForceStepParams block = fp;
            block.v_dependent = ensemble.force->depends_on_v() ||
                                std::any_of(&ensemble.c[first], &ensemble.c[first] + count,
                                            [](double c) { return c != 0; });
            const auto failed = advance_force_block(scheme.info().method, *eval, &ensemble.m[first],
                                                    count, &ensemble.q[first], &ensemble.v[first],
                                                    block, trajectory != nullptr ? &rec : nullptr,
                                                    &result.nonfinite_step[first], &params.stop);
            count_steps(count, params.steps);
            if (failed) failures[b] = Failure{first + failed->lane, *failed};
            if (trajectory != nullptr && params.steps % params.every != 0)
                record_row(ensemble, first, count, *trajectory, trajectory->samples() - 1);
        }
    };
    core::parallel_for(workers, static_cast<int>(workers), work);
    const Failure* first = nullptr;
    for (const auto& f : failures) {
        if (f && (first == nullptr || f->at.step < first->at.step)) first = &*f;
    }
    if (first != nullptr) {
        char residual[32];
        std::snprintf(residual, sizeof residual, "%.3g", first->at.residual);
        throw NumericalFailure(
            scheme.info().name + " at dt = " + format_number(params.dt) +
            ": Newton's method did not converge at spring " + std::to_string(first->spring) +
            ", step " + std::to_string(first->at.step) +
            " (t = " + format_number(static_cast<double>(first->at.step) * params.dt) +
            "): residual " + residual + " m/s after " + std::to_string(first->at.iterations) +
            " iterations (tolerance " + format_number(params.newton_tolerance) +
            "); use a smaller dt or more iterations (sim.newton_iterations)");
    }
    return result;
}

/// run() and resume() once their ensemble is validated.
RunResult run_validated(const Scheme& scheme, Ensemble& ensemble, const RunParams& params,
                        Trajectory* trajectory) {
    const std::size_t n = ensemble.size();
    if (trajectory != nullptr) {
        check_trajectory_budget(n, params);
        trajectory->reset(n, params.steps, params.every, params.dt);
    }
    if (ensemble.general_force()) return run_general(scheme, ensemble, params, trajectory);
    RunResult result;
    result.nonfinite_step.assign(n, -1);
    const std::size_t tiles = (n + kTileSprings - 1) / kTileSprings;
    const std::size_t workers =
        std::min<std::size_t>(static_cast<std::size_t>(core::thread_count(params.threads)), tiles);
    // Each worker owns whole tiles. The steps go in intervals of kCheckInterval, every tile
    // of the worker through one interval before the next: recorded rows are then written
    // close together in memory (the same bits as tile by tile: each spring takes the same
    // steps in the same order).
    auto work = [&](std::size_t worker) {
        const std::size_t begin = tiles * worker / workers, end = tiles * (worker + 1) / workers;
        auto tile_springs = [&](std::size_t t) {
            return std::pair{t * kTileSprings, std::min(kTileSprings, n - t * kTileSprings)};
        };
        if (trajectory != nullptr) {
            for (std::size_t t = begin; t < end; ++t) {
                const auto [first, count] = tile_springs(t);
                record_row(ensemble, first, count, *trajectory, 0);
            }
        }
        for (std::int64_t s0 = 0; s0 < params.steps; s0 += kCheckInterval) {
            if (params.stop.requested()) return;
            const std::int64_t steps = std::min(kCheckInterval, params.steps - s0);
            for (std::size_t t = begin; t < end; ++t) {
                const auto [first, count] = tile_springs(t);
                run_chunk(scheme, ensemble, first, count, params, trajectory, s0, steps,
                          result.nonfinite_step.data());
            }
        }
        if (trajectory != nullptr && params.steps % params.every != 0) {
            for (std::size_t t = begin; t < end; ++t) {
                const auto [first, count] = tile_springs(t);
                record_row(ensemble, first, count, *trajectory, trajectory->samples() - 1);
            }
        }
    };
    core::parallel_for(workers, static_cast<int>(workers), work);
    return result;
}

}  // namespace

void check_initial_force(const Ensemble& e, std::size_t first_spring) {
    if (!e.general_force()) return;
    const std::unique_ptr<ForceEvaluator> eval = e.force->evaluator();
    double f[kForceBlock];
    for (std::size_t first = 0; first < e.size(); first += kForceBlock) {
        const std::size_t count = std::min(kForceBlock, e.size() - first);
        eval->bind(columns_at(e, first), count);
        eval->force(0, &e.q[first], &e.v[first], f);
        for (std::size_t i = 0; i < count; ++i) {
            if (!std::isfinite(f[i])) {
                throw InvalidInput("the force " + e.force->formula() + " is " +
                                   format_number(f[i]) + " at spring " +
                                   std::to_string(first_spring + first + i) +
                                   "'s initial state (q = " + format_number(e.q[first + i]) +
                                   ", v = " + format_number(e.v[first + i]) + ", t = 0)");
            }
        }
    }
}

RunResult run(const Scheme& scheme, Ensemble& ensemble, const RunParams& params,
              Trajectory* trajectory) {
    validate(params);
    validate(ensemble);
    check_initial_force(ensemble);
    return run_validated(scheme, ensemble, params, trajectory);
}

RunResult resume(const Scheme& scheme, Ensemble& ensemble, const RunParams& params,
                 Trajectory* trajectory) {
    validate(params);
    validate_parameters(ensemble);
    return run_validated(scheme, ensemble, params, trajectory);
}

std::vector<BatchRun> run_batch(const std::vector<RunSpec>& specs, const Ensemble& initial,
                                const RunParams& params) {
    validate(params);
    validate(initial);
    double total = 0;
    for (const RunSpec& spec : specs) {
        RunParams p = params;
        p.dt = spec.dt;
        validate(p);
        check_trajectory_budget(initial.size(), p);
        const double samples = static_cast<double>(Trajectory::sample_count(p.steps, p.every));
        total += Trajectory::bytes(static_cast<double>(initial.size()), samples);
    }
    if (total > static_cast<double>(params.memory_budget)) {
        throw InvalidInput("the batch of " + std::to_string(specs.size()) + " runs needs " +
                           format_bytes(total) +
                           " for its trajectories, over the memory budget of " +
                           format_bytes(static_cast<double>(params.memory_budget)) +
                           "; record every n-th step (--every) or use fewer runs");
    }
    std::vector<BatchRun> out;
    out.reserve(specs.size());
    for (const RunSpec& spec : specs) {
        BatchRun& r = out.emplace_back();
        r.spec = spec;
        r.final_state = initial;
        RunParams p = params;
        p.dt = spec.dt;
        r.result = run(*spec.scheme, r.final_state, p, &r.trajectory);
    }
    return out;
}

}  // namespace phasespace::sim

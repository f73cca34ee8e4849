// A density frame at scale: 10^7 springs (a disk under forward Euler) stepped by one frame's
// steps and binned into a 1024 x 1024 density, the target being <= 50 ms a frame;
// memory: the ensemble (400 MB) and the counts (4 MB a thread), no trajectory.
//   Density/frame:  sim::run, the states copied into plot::Density points, plot::bin_density
//                   (the path before the tile stepper)
//   Density/fused:  sim::TileStepper visiting each tile while in cache, plot::DensityBins
//                   (one histogram per thread, summed in order), then the colour levels of
//                   every pixel through the level table (density_levels)
//   phasespace_bench --benchmark_filter='Density/'
// With PHASESPACE_BENCH_STATES=FILE set, Density/fused writes the last frame's states to FILE
// (q then v, raw little-endian float64) for tests/benchmarks/density_compare.sh's numpy peer.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "plot/figure.h"
#include "sim/initial_conditions.h"
#include "sim/registry.h"
#include "sim/run.h"
#include "sim/stepper.h"

namespace {

using namespace phasespace;

sim::Ensemble disk(std::size_t n) {
    return sim::make_ensemble(sim::disk_points(n, {1, 0}, 0.25, 2.5), {1}, {100}, {0},
                              std::size_t{8} << 30);
}

plot::PanelGeometry window_1024() {
    plot::PanelGeometry g;
    g.min = {0, 0};
    g.max = {1024, 1024};
    g.x = {-3, 3};
    g.y = {-30, 30};
    return g;
}

void set_counters(benchmark::State& state, std::size_t n, std::int64_t steps,
                  std::uint64_t inside) {
    state.counters["springs_in_window"] = static_cast<double>(inside);
    state.counters["spring_steps/s"] =
        benchmark::Counter(static_cast<double>(n) * static_cast<double>(steps),
                           benchmark::Counter::kIsIterationInvariantRate);
}

void density_frame(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::int64_t steps_per_frame = state.range(1);
    sim::Ensemble e = disk(n);
    const sim::SchemePtr scheme = sim::find_scheme("forward-euler");
    sim::RunParams p;
    p.dt = 1e-3;
    p.steps = steps_per_frame;
    const plot::PanelGeometry g = window_1024();
    plot::Density d;
    d.points.resize(n);
    std::uint64_t inside = 0;
    for (auto _ : state) {
        sim::run(*scheme, e, p);
        for (std::size_t i = 0; i < n; ++i) d.points[i] = {e.q[i], e.v[i]};
        const plot::DensityGrid grid = plot::bin_density(d, g, 1.0f);
        inside = grid.total;
        benchmark::DoNotOptimize(grid.counts.data());
    }
    set_counters(state, n, steps_per_frame, inside);
}

void density_fused(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::int64_t steps_per_frame = state.range(1);
    const int threads = static_cast<int>(state.range(2));
    sim::Ensemble e = disk(n);
    const sim::SchemePtr scheme = sim::find_scheme("forward-euler");
    sim::TileStepper stepper(*scheme, e, threads);
    plot::DensityBins bins(window_1024(), 1.0f, stepper.workers());
    plot::DensityGrid grid;
    std::vector<std::uint16_t> levels;
    using clock = std::chrono::steady_clock;
    double step_bin_s = 0, sum_s = 0, colour_s = 0;
    std::uint64_t lit = 0;
    for (auto _ : state) {
        const auto t0 = clock::now();
        bins.clear();
        stepper.step(1e-3, steps_per_frame, steps_per_frame,
                     [&](std::size_t worker, std::size_t, const double* q, const double* v,
                         std::size_t count) { bins.add(worker, q, v, count); });
        const auto t1 = clock::now();
        bins.grid_into(grid);
        const auto t2 = clock::now();
        // the colour level of every pixel, as plot's draw_density looks it up
        levels = plot::density_levels(grid.max_count, true);
        lit = 0;
        for (const std::uint32_t c : grid.counts) lit += levels[c] > 0;
        const auto t3 = clock::now();
        step_bin_s += std::chrono::duration<double>(t1 - t0).count();
        sum_s += std::chrono::duration<double>(t2 - t1).count();
        colour_s += std::chrono::duration<double>(t3 - t2).count();
        benchmark::DoNotOptimize(lit);
    }
    const double it = static_cast<double>(state.iterations());
    state.counters["step_bin_ms"] = 1e3 * step_bin_s / it;
    state.counters["sum_ms"] = 1e3 * sum_s / it;
    state.counters["levels_ms"] = 1e3 * colour_s / it;
    state.counters["pixels_lit"] = static_cast<double>(lit);
    set_counters(state, n, steps_per_frame, grid.total);
    if (const char* out = std::getenv("PHASESPACE_BENCH_STATES")) {
        if (std::FILE* f = std::fopen(out, "wb")) {
            std::fwrite(e.q.data(), sizeof(double), n, f);
            std::fwrite(e.v.data(), sizeof(double), n, f);
            std::fclose(f);
        }
    }
}

}  // namespace

BENCHMARK(density_frame)
    ->Name("Density/frame")
    ->Args({1'000'000, 1})
    ->Args({10'000'000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(density_fused)
    ->Name("Density/fused")
    ->ArgNames({"N", "steps", "threads"})
    ->Args({1'000'000, 1, 2})
    ->Args({10'000'000, 1, 1})
    ->Args({10'000'000, 1, 2})
    ->Args({10'000'000, 16, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

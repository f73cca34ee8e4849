// A density frame at scale: 10^7 springs (a disk under forward Euler) stepped by one frame's
// steps and binned into a 1024 x 1024 density (plot::bin_density), the target being
// <= 50 ms a frame; memory: the ensemble (400 MB) and the counts (4 MB), no trajectory.
//   phasespace_bench --benchmark_filter='Density/'
#include <benchmark/benchmark.h>

#include "plot/figure.h"
#include "sim/initial_conditions.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace {

using namespace phasespace;

void density_frame(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const std::int64_t steps_per_frame = state.range(1);
    sim::Ensemble e = sim::make_ensemble(sim::disk_points(n, {1, 0}, 0.25, 2.5), {1}, {100}, {0},
                                         std::size_t{8} << 30);
    const sim::SchemePtr scheme = sim::find_scheme("forward-euler");
    sim::RunParams p;
    p.dt = 1e-3;
    p.steps = steps_per_frame;
    plot::PanelGeometry g;
    g.min = {0, 0};
    g.max = {1024, 1024};
    g.x = {-3, 3};
    g.y = {-30, 30};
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
    state.counters["springs_in_window"] = static_cast<double>(inside);
    state.counters["spring_steps/s"] =
        benchmark::Counter(static_cast<double>(n) * static_cast<double>(steps_per_frame),
                           benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(density_frame)
    ->Name("Density/frame")
    ->Args({1'000'000, 1})
    ->Args({10'000'000, 1})
    ->Args({10'000'000, 16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

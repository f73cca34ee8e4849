// Spring-steps per second of every scheme: state only (the tile stays in registers across
// steps) and recording every step (bound by memory write bandwidth).
//   phasespace_bench --benchmark_filter='Sim/'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include "sim/initial_conditions.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace {

using namespace phasespace;

sim::Ensemble lecture_ring(std::size_t n) {
    return sim::make_ensemble(sim::ring_points(n, {1, 0}, 0.5, 5), {1}, {100}, {0});
}

void set_rate(benchmark::State& state, double spring_steps) {
    state.counters["spring_steps/s"] =
        benchmark::Counter(spring_steps, benchmark::Counter::kIsIterationInvariantRate);
}

void state_only(benchmark::State& state, sim::SchemePtr scheme) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    sim::Ensemble e = lecture_ring(n);
    sim::RunParams p;
    p.dt = 1e-4;  // small enough that no scheme overflows
    p.steps = std::clamp<std::int64_t>(static_cast<std::int64_t>(2e8 / static_cast<double>(n)), 512,
                                       200'000);
    p.threads = threads;
    for (auto _ : state) {
        sim::run(*scheme, e, p);
        benchmark::DoNotOptimize(e.q.data());
    }
    set_rate(state, static_cast<double>(n) * static_cast<double>(p.steps));
}

void recording(benchmark::State& state, sim::SchemePtr scheme) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const int threads = static_cast<int>(state.range(1));
    sim::Ensemble e = lecture_ring(n);
    sim::RunParams p;
    p.dt = 1e-4;
    p.steps = static_cast<std::int64_t>(1e8 / static_cast<double>(n));  // 1.6 GB of samples
    p.threads = threads;
    sim::Trajectory traj;
    sim::run(*scheme, e, p, &traj);  // first touch of the buffers, outside the timing
    for (auto _ : state) {
        sim::run(*scheme, e, p, &traj);
        benchmark::DoNotOptimize(traj.q_row(0));
    }
    set_rate(state, static_cast<double>(n) * static_cast<double>(p.steps));
}

const bool registered = [] {
    for (const sim::SchemePtr& s : sim::builtin_schemes()) {
        const std::string name = s->info().name;
        auto* b = benchmark::RegisterBenchmark(("Sim/state/" + name).c_str(), state_only, s);
        b->ArgNames({"N", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
        for (long n : {1'000L, 100'000L, 1'000'000L}) b->Args({n, 1});
        b->Args({1'000'000L, 2});
        auto* r = benchmark::RegisterBenchmark(("Sim/record/" + name).c_str(), recording, s);
        r->ArgNames({"N", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
        for (long n : {1'000L, 100'000L, 1'000'000L}) r->Args({n, 1});
        r->Args({1'000'000L, 2});
    }
    return true;
}();

}  // namespace

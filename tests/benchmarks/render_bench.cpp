// Rendering throughput: 1000 orbits of 1000 points each (a million 2 px antialiased segments)
// at 1024^2 and 2048^2, timed in parts: record (CPU: merge, simplify, arc length), draw
// (upload + GL until glFinish), read (MSAA resolve + glReadPixels + flip + un-premultiply),
// png (io::encode_png in memory); frame_ms is all four.
// Mseg/s counts the segments given; drawn_segments is what is left after the merging of
// points closer than 0.5 px and the 1/9 px simplification (RenderParams).
//   build/release/bin/phasespace_bench --benchmark_filter=Render
// With PHASESPACE_BENCH_FRAMES=DIR set, the last frame of each case is written to DIR (for
// checking that a speed-up leaves the pixels alone: cmp the PNGs before and after).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/png.h"
#include "render/canvas.h"
#include "render/cpu_lines.h"

namespace {

using namespace phasespace;
using Clock = std::chrono::steady_clock;

/// 1000 slowly decaying elliptical orbits (like damped oscillators in phase space), each of
/// 1000 points, in a 1024 x 1024 logical frame; consecutive points 0.6-3 px apart.
std::vector<std::vector<glm::vec2>> orbits() {
    std::vector<std::vector<glm::vec2>> out(1000);
    std::uint32_t seed = 12345;
    auto uniform = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<float>(seed >> 8) / 16777216.0f;
    };
    for (auto& orbit : out) {
        const glm::vec2 center{200 + 624 * uniform(), 200 + 624 * uniform()};
        const float a = 100 + 100 * uniform(), b = 100 + 100 * uniform();
        const float phase = 6.2831853f * uniform();
        orbit.reserve(1000);
        for (int i = 0; i < 1000; ++i) {
            const float t = phase + 0.0125f * static_cast<float>(i);
            const float decay = std::exp(-0.0004f * static_cast<float>(i));
            orbit.push_back(center + decay * glm::vec2{a * std::cos(t), b * std::sin(t)});
        }
    }
    return out;
}

void render_orbits(benchmark::State& state) {
    const int size = static_cast<int>(state.range(0));
    const int samples = static_cast<int>(state.range(1));
    const bool translucent = state.range(2) != 0;
    const bool gl_only = state.range(3) != 0;
    render::RenderParams params;
    if (gl_only) params.cpu_lines_min_segments = -1;
    params.width = size;  // 2 px lines at either size: the orbits are scaled, not the lines
    params.height = size;
    params.samples = samples;
    render::Canvas canvas(params);
    auto data = orbits();
    for (auto& orbit : data) {
        for (auto& p : orbit) p *= static_cast<float>(size) / 1024.0f;
    }
    const render::LineStyle style{.width = 2, .color = {0.1f, 0.3f, 0.8f, translucent ? 0.6f : 1}};
    io::Image image;
    double record = 0, draw = 0, read = 0, png = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        canvas.clear({1, 1, 1, 1});
        for (const auto& orbit : data) canvas.polyline(orbit, style);
        const auto t1 = Clock::now();
        canvas.draw();
        const auto t2 = Clock::now();
        canvas.read_into(image);
        const auto t3 = Clock::now();
        const std::vector<std::byte> file = io::encode_png(image);
        const auto t4 = Clock::now();
        record += std::chrono::duration<double>(t1 - t0).count();
        draw += std::chrono::duration<double>(t2 - t1).count();
        read += std::chrono::duration<double>(t3 - t2).count();
        png += std::chrono::duration<double>(t4 - t3).count();
        state.SetIterationTime(std::chrono::duration<double>(t4 - t0).count());
        benchmark::DoNotOptimize(file.data());
    }
    const double n = static_cast<double>(state.iterations());
    double segments = 0;  // as given, before merging and simplification
    for (const auto& orbit : data) segments += static_cast<double>(orbit.size() - 1);
    state.counters["segments"] = segments;
    state.counters["drawn_segments"] = static_cast<double>(canvas.segment_count());
    state.counters["cpu_segments"] = static_cast<double>(canvas.cpu_segment_count());
    state.counters["record_ms"] = 1e3 * record / n;
    state.counters["draw_ms"] = 1e3 * draw / n;
    state.counters["read_ms"] = 1e3 * read / n;
    state.counters["png_ms"] = 1e3 * png / n;
    state.counters["frame_ms"] = 1e3 * (record + draw + read + png) / n;
    state.counters["Mseg/s(draw+read)"] = segments * n / (draw + read) / 1e6;
    if (const char* dir = std::getenv("PHASESPACE_BENCH_FRAMES")) {
        io::write_png(std::string(dir) + "/render_orbits_" + std::to_string(size) + "_" +
                          std::to_string(samples) + "_" + std::to_string(translucent ? 1 : 0) +
                          (gl_only ? "_gl" : "") + ".png",
                      image);
    }
}

/// The CPU line path alone (no GL, no simplification: all 999 000 segments of orbits()) at
/// 1024^2 on `threads` threads, into a white frame; Mseg/s counts every segment.
void cpu_lines(benchmark::State& state) {
    const int threads = static_cast<int>(state.range(0));
    std::vector<render::LineVertex> vertices;
    std::vector<render::LineRange> ranges;
    std::size_t segments = 0;
    for (const auto& orbit : orbits()) {
        const std::size_t first = vertices.size();
        const render::LineVertex v{orbit.front(), 0xff993311u, 0, {1, 0, 0, 0}};
        vertices.push_back(v);
        for (const glm::vec2& p : orbit) vertices.push_back({p, v.color, 0, v.style});
        vertices.push_back(vertices.back());
        ranges.push_back({first, vertices.size() - first});
        segments += orbit.size() - 1;
    }
    std::vector<std::uint8_t> pixels(1024 * 1024 * 4);
    render::CpuLines lines;
    for (auto _ : state) {
        state.PauseTiming();
        std::fill(pixels.begin(), pixels.end(), std::uint8_t{255});
        state.ResumeTiming();
        lines.draw(vertices, ranges, pixels, 1024, 1024, threads);
        benchmark::DoNotOptimize(pixels.data());
    }
    state.counters["Mseg/s"] = benchmark::Counter(
        static_cast<double>(segments) * static_cast<double>(state.iterations()) / 1e6,
        benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(cpu_lines)
    ->Name("Render/cpu_lines")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Arguments: output size, samples, translucent, gl (1: the GL line path only, no CPU path;
// the CPU path takes the opaque solid lines without MSAA, see RenderParams).
BENCHMARK(render_orbits)
    ->Name("Render/orbits")
    ->ArgNames({"size", "samples", "translucent", "gl"})
    ->Args({1024, 1, 0, 0})
    ->Args({1024, 1, 0, 1})
    ->Args({2048, 1, 0, 0})
    ->Args({2048, 1, 0, 1})
    ->Args({1024, 4, 0, 0})
    ->Args({1024, 1, 1, 0})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

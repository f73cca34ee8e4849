// A whole figure through the plot layer: 1000 orbits x 1000 points, 1024 x 1024, antialiased,
// laid out with axes and labels, rendered, read back and encoded as PNG; the counterpart of
// matplotlib_figure.py (same orbits, same size).
//   phasespace_bench --benchmark_filter=Figure
// With PHASESPACE_BENCH_FRAMES=DIR set, the last frame is written to DIR/figure_1000x1000.png.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>

#include "io/png.h"
#include "plot/figure.h"
#include "plot/theme.h"
#include "render/canvas.h"

namespace {

using namespace phasespace;

plot::Figure orbit_figure() {
    plot::Figure f;
    plot::Panel p;
    p.x.label = "position q [m]";
    p.y.label = "velocity \\dot{q} [m/s]";
    p.x.limits = std::pair{-2.0, 2.0};
    p.y.limits = std::pair{-25.0, 25.0};
    p.legend = false;
    for (int i = 0; i < 1000; ++i) {
        plot::Series s;
        const double w = std::sqrt(50.0 + 150.0 * i / 999);
        for (int j = 0; j < 1000; ++j) {
            const double t = 2.0 * j / 999, g = std::exp(0.25 * t);
            s.points.push_back({g * std::cos(w * t), -g * w * std::sin(w * t)});
        }
        s.color = plot::palette_color(0);
        s.width = 2;
        p.series.push_back(std::move(s));
    }
    f.panels.push_back(std::move(p));
    return f;
}

void figure_1000x1000(benchmark::State& state) {
    const plot::Figure fig = orbit_figure();
    const plot::Theme theme = plot::make_theme("light");
    render::RenderParams params;
    params.width = params.height = 1024;
    if (state.range(0) != 0) params.cpu_lines_min_segments = -1;  // the GL line path only
    render::Canvas canvas(params);
    io::Image image;
    std::size_t bytes = 0;
    double layout_s = 0, draw_s = 0, read_s = 0, png_s = 0;
    using clock = std::chrono::steady_clock;
    auto since = [](clock::time_point t) {
        return std::chrono::duration<double>(clock::now() - t).count();
    };
    for (auto _ : state) {
        auto t = clock::now();
        plot::draw_figure(fig, theme, canvas, 1024, 1024);
        layout_s += since(t);
        t = clock::now();
        canvas.draw();
        draw_s += since(t);
        t = clock::now();
        canvas.read_into(image);
        read_s += since(t);
        t = clock::now();
        bytes = io::encode_png(image).size();
        png_s += since(t);
        benchmark::DoNotOptimize(bytes);
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["plot_ms"] = 1e3 * layout_s / n;
    state.counters["draw_ms"] = 1e3 * draw_s / n;
    state.counters["read_ms"] = 1e3 * read_s / n;
    state.counters["png_ms"] = 1e3 * png_s / n;
    state.counters["segments"] = static_cast<double>(canvas.segment_count());
    state.counters["cpu_segments"] = static_cast<double>(canvas.cpu_segment_count());
    state.counters["png_bytes"] = static_cast<double>(bytes);
    if (const char* dir = std::getenv("PHASESPACE_BENCH_FRAMES")) {
        io::write_png(
            std::string(dir) + "/figure_1000x1000" + (state.range(0) != 0 ? "_gl" : "") + ".png",
            image);
    }
}
// Argument gl: 0 as the tool draws (the CPU line path for this many opaque lines), 1 the GL
// line path only, for comparison.
BENCHMARK(figure_1000x1000)
    ->Name("Figure/1000x1000/1024")
    ->ArgName("gl")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

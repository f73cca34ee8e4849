// `phasespace interactive` latency: `set sim.dt ...` on the five-schemes lecture figure at
// 1024 x 1024, until the re-rendered preview PNG is renamed into place (the whole Session::set:
// override parse and validation, simulation, figure, GL draw, read-back, PNG, atomic write).
// sim.dt alternates between 0.01 and 0.02 so that every iteration is a real change.
// Interactive/set_dt/parts times the same pipeline's stages one by one.
//   phasespace_bench --benchmark_filter=Interactive
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "figure/render.h"
#include "figure/scene_figure.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "scene/scene.h"
#include "session/session.h"

namespace {

using namespace phasespace;
using Clock = std::chrono::steady_clock;

const std::filesystem::path kScene =
    std::filesystem::path(PHASESPACE_SOURCE_DIR) / "assets/scenes/five-schemes.toml";
const std::vector<std::string> kSize = {"figure.width=1024", "figure.height=1024"};

/// CPU time of every thread of the process (llvmpipe's rasterizer threads included) [s].
double process_cpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::filesystem::path preview_path() {
    const auto dir =
        std::filesystem::temp_directory_path() / ("phasespace-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / "preview.png";
}

void set_dt(benchmark::State& state) {
    session::keep_freed_memory();
    session::SessionOptions o;
    o.preview = preview_path();
    o.overrides = kSize;
    session::Session session(read_text(kScene), kScene, o);
    bool odd = false;
    double cpu_s = 0;
    for (auto _ : state) {
        const double cpu = process_cpu_s();
        session.set("sim.dt", odd ? "0.02" : "0.01");
        cpu_s += process_cpu_s() - cpu;
        odd = !odd;
    }
    state.counters["process_cpu_ms"] = 1e3 * cpu_s / static_cast<double>(state.iterations());
    state.counters["png_bytes"] = static_cast<double>(std::filesystem::file_size(o.preview));
    std::filesystem::remove_all(o.preview.parent_path());
}
BENCHMARK(set_dt)
    ->Name("Interactive/set_dt/five-schemes/1024")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

void set_dt_parts(benchmark::State& state) {
    session::keep_freed_memory();
    const std::string text = read_text(kScene);
    const std::filesystem::path out = preview_path();
    figure::SceneRenderer renderer(render::Backend::auto_);
    {  // the session has its canvas and shaders from its first preview
        const scene::Scene s = scene::parse_scene(text, kScene, kSize);
        renderer.render(s);
    }
    double parse_s = 0, sim_s = 0, render_s = 0, png_s = 0, write_s = 0, render_cpu_s = 0;
    auto since = [](Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    };
    bool odd = false;
    for (auto _ : state) {
        std::vector<std::string> sets = kSize;
        sets.push_back(odd ? "sim.dt=0.02" : "sim.dt=0.01");
        odd = !odd;
        auto t = Clock::now();
        const scene::Scene s = scene::parse_scene(text, kScene, sets);
        parse_s += since(t);
        t = Clock::now();
        const auto runs = figure::simulate_scene(s);
        sim_s += since(t);
        t = Clock::now();
        const double cpu = process_cpu_s();
        const io::Image image = renderer.render(s, runs);
        render_s += since(t);
        render_cpu_s += process_cpu_s() - cpu;
        t = Clock::now();
        const std::vector<std::byte> png = io::encode_png(image);
        png_s += since(t);
        t = Clock::now();
        io::write_file_atomic(out, png);
        write_s += since(t);
    }
    const double n = static_cast<double>(state.iterations());
    state.counters["parse_ms"] = 1e3 * parse_s / n;
    state.counters["sim_ms"] = 1e3 * sim_s / n;
    state.counters["render_ms"] = 1e3 * render_s / n;
    state.counters["render_cpu_ms"] = 1e3 * render_cpu_s / n;
    state.counters["png_ms"] = 1e3 * png_s / n;
    state.counters["write_ms"] = 1e3 * write_s / n;
    std::filesystem::remove_all(out.parent_path());
}
BENCHMARK(set_dt_parts)
    ->Name("Interactive/set_dt/parts")
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

}  // namespace

// `phasespace animate` in-process: the 120 frames at 512 x 512 of one orbit growing
// (animation-1.toml) and of 100 (animation-100.toml), as PNG frames, a GIF and an MP4 (when
// ffmpeg is on PATH), simulation, rendering, encoding and writing included; start-up (GL
// context, shaders) is not: the renderer is made once per benchmark. The counterpart of
// animate_compare.sh, which times the whole process against matplotlib.
//   phasespace_bench --benchmark_filter=Animate/
// Counters: ms_per_frame (wall), cpu_ms_per_frame (user + system of every thread, the figure to
// read when the machine is loaded), kB_per_frame (the output's size).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "animation/animate.h"
#include "animation/video.h"
#include "figure/render.h"
#include "scene/scene.h"

namespace {

using namespace phasespace;

double cpu_seconds() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    const auto s = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    return s(u.ru_utime) + s(u.ru_stime);
}

std::uintmax_t size_of(const std::filesystem::path& p) {
    if (!std::filesystem::is_directory(p)) return std::filesystem::file_size(p);
    std::uintmax_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(p)) n += e.file_size();
    return n;
}

void animate(benchmark::State& state, const std::string& name, animation::AnimationFormat format) {
    if (format == animation::AnimationFormat::mp4) {
        try {
            animation::check_ffmpeg();
        } catch (const std::exception& e) {
            state.SkipWithError("ffmpeg is not on PATH (Debian: apt-get install ffmpeg)");
            return;
        }
    }
    const scene::Scene s = animation::animation_scene(scene::load_scene(
        std::filesystem::path(PHASESPACE_SOURCE_DIR) / "tests/benchmarks" / (name + ".toml")));
    figure::SceneRenderer renderer(render::Backend::auto_);
    char dir_template[] = "/tmp/phasespace-animate-bench-XXXXXX";
    const std::filesystem::path dir = ::mkdtemp(dir_template);
    const char* ext[] = {"frames", "anim.gif", "anim.mp4", "anim.webm"};
    animation::AnimateParams p;
    p.format = format;
    p.output = dir / ext[static_cast<int>(format)];
    using clock = std::chrono::steady_clock;
    double wall = 0, cpu = 0;
    std::int64_t frames = 0;
    std::uintmax_t bytes = 0;
    for (auto _ : state) {
        std::filesystem::remove_all(p.output);
        const auto t0 = clock::now();
        const double c0 = cpu_seconds();
        frames = animation::animate_scene(renderer, s, p);
        cpu += cpu_seconds() - c0;
        wall += std::chrono::duration<double>(clock::now() - t0).count();
        state.PauseTiming();
        bytes = size_of(p.output);
        state.ResumeTiming();
    }
    std::filesystem::remove_all(dir);
    const double n = static_cast<double>(state.iterations() * frames);
    state.counters["frames"] = static_cast<double>(frames);
    state.counters["ms_per_frame"] = 1e3 * wall / n;
    state.counters["cpu_ms_per_frame"] = 1e3 * cpu / n;
    state.counters["kB_per_frame"] = static_cast<double>(bytes) / 1e3 / static_cast<double>(frames);
}

void register_all() {
    for (const char* name : {"animation-1", "animation-100"}) {
        for (const auto& [label, format] : {std::pair{"frames", animation::AnimationFormat::frames},
                                            std::pair{"gif", animation::AnimationFormat::gif},
                                            std::pair{"mp4", animation::AnimationFormat::mp4}}) {
            benchmark::RegisterBenchmark((std::string("Animate/") + name + "/" + label).c_str(),
                                         animate, std::string(name), format)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime()
                ->MinTime(2.0);
        }
    }
}

const bool registered = (register_all(), true);

}  // namespace

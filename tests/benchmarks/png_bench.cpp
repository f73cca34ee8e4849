// PNG encoding of a 1024x1024 figure-like image: phasespace's encoder (own chunk writer +
// libdeflate, fixed filter) against stock stb_image_write (its own zlib, level 8, adaptive
// filters). The stock encoder is a private static copy compiled only into this benchmark.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>

#include "io/image.h"
#include "io/png.h"

#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

namespace {

using phasespace::io::Image;
using phasespace::io::Rgba8;

/// A lecture-figure stand-in: flat background, a light grid, six antialiased spiral orbits and
/// rows of text-like strokes; `alpha` is the background alpha (255 gives an opaque image).
Image figure_like(int w, int h, std::uint8_t alpha = 255) {
    Image image(w, h, Rgba8{250, 248, 245, alpha});
    const auto blend = [&](int x, int y, float a, Rgba8 c) {
        if (x < 0 || y < 0 || x >= w || y >= h || a <= 0) return;
        a = std::min(a, 1.0f);
        const Rgba8 p = image.get(x, y);
        const auto mix = [a](std::uint8_t from, std::uint8_t to) {
            return static_cast<std::uint8_t>(from + (to - from) * a + 0.5f);
        };
        image.set(x, y, {mix(p.r, c.r), mix(p.g, c.g), mix(p.b, c.b), mix(p.a, 255)});
    };
    const Rgba8 grid{180, 180, 190, 255};
    for (int x = 64; x < w - 32; x += 96)
        for (int y = 32; y < h - 64; ++y) blend(x, y, 0.25f, grid);
    for (int y = 32; y < h - 64; y += 96)
        for (int x = 64; x < w - 32; ++x) blend(x, y, 0.25f, grid);
    const Rgba8 colours[6] = {{31, 119, 180, 255}, {255, 127, 14, 255},  {44, 160, 44, 255},
                              {214, 39, 40, 255},  {148, 103, 189, 255}, {140, 86, 75, 255}};
    for (int k = 0; k < 6; ++k) {
        const float rx = 60 + 55.0f * k, ry = 40 + 50.0f * k, grow = 1 + 0.03f * k;
        for (int i = 0; i < 20000; ++i) {
            const float t = i * 0.0025f, s = std::pow(grow, t / 6.283f);
            const float cx = w / 2 + rx * s * std::cos(t), cy = h / 2 - 32 + ry * s * std::sin(t);
            const int ix = static_cast<int>(std::floor(cx)), iy = static_cast<int>(std::floor(cy));
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx) {
                    const float d = std::hypot(ix + dx + 0.5f - cx, iy + dy + 0.5f - cy);
                    blend(ix + dx, iy + dy, (1.6f - d) * 0.35f, colours[k]);
                }
        }
    }
    for (int row : {h - 48, 12})
        for (int c = 0; c < 60; ++c)
            for (int y = 0; y < 14; ++y)
                for (int x = 0; x < 9; ++x) {
                    const float v = std::sin((x + c) * 1.7f) * std::cos((y + c * 3) * 0.9f);
                    blend(80 + c * 14 + x, row + y, v * 1.5f, Rgba8{20, 20, 30, 255});
                }
    return image;
}

void BM_png_encode_phasespace(benchmark::State& state) {
    const Image image = figure_like(1024, 1024);
    std::size_t size = 0;
    for (auto _ : state) {
        const auto png = phasespace::io::encode_png(image);
        size = png.size();
        benchmark::DoNotOptimize(png.data());
    }
    state.counters["bytes"] = static_cast<double>(size);
}
BENCHMARK(BM_png_encode_phasespace)->Unit(benchmark::kMillisecond);

void BM_png_encode_phasespace_opaque_as_rgb(benchmark::State& state) {
    const Image image = figure_like(1024, 1024);
    std::size_t size = 0;
    for (auto _ : state) {
        const auto png = phasespace::io::encode_png(image, {.rgb_when_opaque = true});
        size = png.size();
        benchmark::DoNotOptimize(png.data());
    }
    state.counters["bytes"] = static_cast<double>(size);
}
BENCHMARK(BM_png_encode_phasespace_opaque_as_rgb)->Unit(benchmark::kMillisecond);

void BM_png_encode_phasespace_rgba(benchmark::State& state) {
    const Image image = figure_like(1024, 1024, 200);
    std::size_t size = 0;
    for (auto _ : state) {
        const auto png = phasespace::io::encode_png(image);
        size = png.size();
        benchmark::DoNotOptimize(png.data());
    }
    state.counters["bytes"] = static_cast<double>(size);
}
BENCHMARK(BM_png_encode_phasespace_rgba)->Unit(benchmark::kMillisecond);

void BM_png_encode_stock_stb(benchmark::State& state) {
    const Image image = figure_like(1024, 1024);
    int size = 0;
    for (auto _ : state) {
        unsigned char* png =
            stbi_write_png_to_mem(image.bytes().data(), 4 * 1024, 1024, 1024, 4, &size);
        benchmark::DoNotOptimize(png);
        std::free(png);
    }
    state.counters["bytes"] = size;
}
BENCHMARK(BM_png_encode_stock_stb)->Unit(benchmark::kMillisecond);

void BM_png_decode(benchmark::State& state) {
    const auto png = phasespace::io::encode_png(figure_like(1024, 1024));
    for (auto _ : state) benchmark::DoNotOptimize(phasespace::io::decode_png(png));
}
BENCHMARK(BM_png_decode)->Unit(benchmark::kMillisecond);

}  // namespace

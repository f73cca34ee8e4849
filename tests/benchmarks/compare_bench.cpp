// Image comparison of a 2048x2048 pair (no decoding): the pixelmatch-compatible classification,
// the metrics, the whole compare_images, and the identical fast path.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "compare/compare.h"
#include "compare/metrics.h"
#include "compare/pixel_diff.h"
#include "io/png.h"

namespace {

using phasespace::io::Image;

/// A gradient with 1-px anti-aliased diagonal lines every 64 px; `shift` moves the lines.
Image lines(int n, int shift) {
    Image image(n, n);
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const int t = ((x + shift - y) % 64 + 64) % 64;
            const double cover = std::clamp(1.5 - std::abs(t - 32), 0.0, 1.0);
            const auto mix = [cover](int c, int ink) {
                return static_cast<std::uint8_t>(c * (1 - cover) + ink * cover);
            };
            image.set(x, y,
                      {mix((x / 8) & 255, 0), mix((y / 8) & 255, 0), mix(((x + y) / 16) & 255, 255),
                       255});
        }
    }
    return image;
}

const Image& expected() {
    static const Image image = lines(2048, 0);
    return image;
}
const Image& actual() {
    static const Image image = lines(2048, 1);
    return image;
}

void BM_compare_classify_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            phasespace::compare::classify_pixels(expected(), actual(), {}, {}));
    }
}
BENCHMARK(BM_compare_classify_2048)->Unit(benchmark::kMillisecond);

void BM_compare_box_ssim_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::compare::box_ssim(expected(), actual()));
    }
}
BENCHMARK(BM_compare_box_ssim_2048)->Unit(benchmark::kMillisecond);

void BM_compare_gaussian_ssim_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::compare::gaussian_ssim(expected(), actual()));
    }
}
BENCHMARK(BM_compare_gaussian_ssim_2048)->Unit(benchmark::kMillisecond);

void BM_compare_delta_e_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::compare::delta_e(expected(), actual(), 2.3));
    }
}
BENCHMARK(BM_compare_delta_e_2048)->Unit(benchmark::kMillisecond);

void BM_compare_images_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::compare::compare_images(expected(), actual(), {}));
    }
}
BENCHMARK(BM_compare_images_2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_compare_identical_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::compare::compare_images(expected(), expected(), {}));
    }
}
BENCHMARK(BM_compare_identical_2048)->Unit(benchmark::kMillisecond);

const std::vector<std::byte>& expected_png() {
    static const std::vector<std::byte> png = phasespace::io::encode_png(expected());
    return png;
}

// Decoding the 2048x2048 figure-like PNG (phasespace's encoding: no row filter, libdeflate
// level 1), as compare decodes each of its two inputs.
void BM_png_decode_2048(benchmark::State& state) {
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::io::decode_png(expected_png(), "b.png"));
    }
}
BENCHMARK(BM_png_decode_2048)->Unit(benchmark::kMillisecond);

void BM_compare_images_2048_one_thread(benchmark::State& state) {
    phasespace::compare::CompareParams params;
    params.threads = 1;
    for (auto _ : state) {
        benchmark::DoNotOptimize(phasespace::compare::compare_images(expected(), actual(), params));
    }
}
BENCHMARK(BM_compare_images_2048_one_thread)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

#pragma once
// Whole-image error metrics of two same-sized RGBA8 images, and the clusters of differing
// pixels. Definitions and their choices are documented in assets/docs/compare.md.

#include <cstdint>
#include <span>
#include <vector>

#include "compare/pixel_diff.h"
#include "io/image.h"

namespace phasespace::compare {

/// Mean squared error over every RGBA channel value (0-255 scale) of the pixels whose
/// `ignore` flag is zero (all pixels when `ignore` is empty); 0 when nothing is compared.
/// `threads`: worker threads over row bands (0: the hardware's); the same value for every count.
double mean_squared_error(const io::Image& expected, const io::Image& actual,
                          std::span<const std::uint8_t> ignore = {}, int threads = 1);

/// matplotlib's calculate_rms: sqrt(mean_squared_error).
double rms_error(double mse);

/// Peak signal-to-noise ratio in dB, 10 log10(255^2 / mse); +infinity when mse is 0.
double psnr_db(double mse);

/// The fast box SSIM: mean SSIM (Wang et al. 2004, C1 = (0.01 * 255)^2, C2 = (0.03 * 255)^2) of the
/// luma Y = 0.299 R + 0.587 G + 0.114 B of each pixel composited over white, over 8x8 windows at
/// stride 4 (one window of the whole image when a side is below 8), population statistics.
/// Pixels with a non-zero `ignore` flag take the expected value in both images. 1 when equal.
/// `threads`: worker threads over row bands (0: the hardware's); bit-identical for every count.
double box_ssim(const io::Image& expected, const io::Image& actual,
                std::span<const std::uint8_t> ignore = {}, int threads = 1);

/// An axis-aligned box of pixels and how many differing pixels it holds.
struct Cluster {
    int x = 0, y = 0, width = 0, height = 0;
    long long pixels = 0;
    friend bool operator==(const Cluster&, const Cluster&) = default;
};

struct Clusters {
    int count = 0;                 ///< 8-connected components of differing pixels
    std::vector<Cluster> largest;  ///< the largest, most pixels first (ties: top-left first)
};

/// Finds the 8-connected components of the pixels whose class is_different().
/// @param[in] classes  width * height classes, rows top-down
/// @param[in] max_boxes  how many of the largest components to return
Clusters find_clusters(std::span<const PixelClass> classes, int width, int height,
                       int max_boxes = 5);

}  // namespace phasespace::compare

#pragma once
// The standard SSIM of Wang, Bovik, Sheikh and Simoncelli (2004): an 11x11 Gaussian window
// (sigma 1.5), K1 = 0.01, K2 = 0.03, L = 255, population statistics; the value
// scikit-image's structural_similarity(..., gaussian_weights=True, sigma=1.5,
// use_sample_covariance=False, data_range=255, channel_axis=2) gives (assets/docs/compare.md).

#include <cstdint>
#include <span>

#include "io/image.h"

namespace phasespace::compare {

struct GaussianSsimParams {
    double sigma = 1.5;  ///< the window's standard deviation, pixels
    int radius = 5;      ///< half the window: int(3.5 sigma + 0.5), skimage's truncate 3.5
    double k1 = 0.01, k2 = 0.03, data_range = 255;
};

/// Mean Gaussian SSIM of the R, G and B channels of each pixel composited over white
/// (c a/255 + 255 (1 - a/255)), each channel's SSIM map averaged over the pixels whose window
/// lies inside the image (skimage's crop of `radius` pixels at each border), then the mean of
/// the three channels (skimage's channel_axis). Images narrower or lower than 2 radius + 1
/// average the whole map, filtered with scipy's `reflect` borders (skimage refuses them).
/// Pixels with a non-zero `ignore` flag take the expected value in both images. 1 when equal.
/// `threads`: worker threads over row bands (0: the hardware's); bit-identical for every count.
double gaussian_ssim(const io::Image& expected, const io::Image& actual,
                     std::span<const std::uint8_t> ignore = {}, int threads = 1,
                     const GaussianSsimParams& params = {});

}  // namespace phasespace::compare

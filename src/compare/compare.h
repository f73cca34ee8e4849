#pragma once
// One comparison of an expected and an actual image: size policy, masks, the pixelmatch-
// compatible counts, error metrics, clusters and the verdict (see assets/docs/compare.md).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compare/delta_e.h"
#include "compare/metrics.h"
#include "compare/pixel_diff.h"
#include "compare/ssim.h"
#include "core/error.h"
#include "core/names.h"
#include "io/image.h"

namespace phasespace::compare {

/// Sizes that do not match (exit code 6, exit_code::size_mismatch).
class SizeMismatch : public Error {
  public:
    explicit SizeMismatch(const std::string& message) : Error(message, exit_code::size_mismatch) {}
};

/// What to do when the two images differ in size.
enum class SizePolicy {
    fail,  ///< throw SizeMismatch
    crop,  ///< compare the common top-left area
    pad,   ///< pad both to the larger width and height with transparent black
};
inline constexpr auto kSizePolicyNames = name_table<SizePolicy>({
    {SizePolicy::fail, "fail"},
    {SizePolicy::crop, "crop"},
    {SizePolicy::pad, "pad"},
});

/// A rectangle of pixels; the parts outside the image are ignored.
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
};

struct CompareParams {
    PixelDiffParams pixel;
    SizePolicy size_policy = SizePolicy::fail;
    std::vector<Rect> ignore;       ///< regions left out of every count and metric
    std::optional<io::Image> mask;  ///< expected-sized; pixels with RGB != 0 and A != 0 ignored
    std::optional<long long> max_diff_pixels;  ///< pass bound on differing pixels
    std::optional<double> max_diff_ratio;      ///< pass bound on differing / compared pixels
    std::optional<long long> max_aa_pixels;    ///< pass bound on anti-aliased pixels
    std::optional<double> min_ssim;            ///< pass bound: the Gaussian SSIM at least this
    std::optional<double> max_delta_e;         ///< pass bound: no pixel's CIEDE2000 above this
    int max_boxes = 5;                         ///< largest clusters reported
    /// Compute the Gaussian and box SSIM of images that differ even where no min_ssim asks for
    /// them (about half the cost of comparing two differing 1024^2 images); false leaves
    /// CompareResult::similarity_computed false unless min_ssim is given (add_similarity
    /// computes them later, for a failed golden case's report).
    bool similarity = true;
    /// Threads for the classification and metrics (0: the hardware's, at most 8); the result
    /// is the same for every count.
    int threads = 0;
};

struct CompareResult {
    int expected_width = 0, expected_height = 0, actual_width = 0, actual_height = 0;
    int width = 0, height = 0;  ///< the compared area (after the size policy)
    bool identical = false;     ///< the compared pixel bytes are equal (fast path)
    long long compared_pixels = 0, ignored_pixels = 0;
    long long diff_pixels = 0, aa_pixels = 0;
    double diff_ratio = 0;  ///< diff_pixels / compared_pixels (0 when nothing is compared)
    double mse = 0, rms = 0, psnr = 0;
    double ssim = 1;      ///< the standard Gaussian SSIM (compare/ssim.h)
    double box_ssim = 1;  ///< the fast 8x8 box SSIM (compare/metrics.h)
    /// ssim and box_ssim hold the images' values (false: not computed, see
    /// CompareParams::similarity; then they hold nothing true and must not be shown).
    bool similarity_computed = true;
    /// CIEDE2000 (compare/delta_e.h), computed only when max_delta_e is given: the largest
    /// over the compared pixels and the pixels above max_delta_e.
    std::optional<double> delta_e_max;
    long long delta_e_pixels = 0;
    Clusters clusters;
    bool pass = true;
    std::vector<std::string> notes;     ///< what was not silent: size policies applied, ...
    std::vector<std::string> failures;  ///< why `pass` is false, one line each
    // The compared images and per-pixel classes, for diff images.
    io::Image expected, actual;
    std::vector<PixelClass> classes;
};

/// Compares `actual` with `expected` (taken by value: move them in to avoid copies; the
/// result holds them, cropped or padded). Throws SizeMismatch (exit 6) for different sizes
/// under SizePolicy::fail or a mask whose size is not the expected image's.
CompareResult compare_images(io::Image expected, io::Image actual, const CompareParams& params);

/// The Gaussian and box SSIM of a result compared without them (CompareParams::similarity
/// false), with the same ignored pixels: the values compare_images would have given.
void add_similarity(CompareResult& r, const CompareParams& params);

}  // namespace phasespace::compare

#pragma once
// A GoogleTest matcher for golden images, for projects that link phasespace::compare (header
// only: the including test links GoogleTest). assets/docs/golden.md#the-library
//
//   EXPECT_THAT(image, phasespace::MatchesGolden("baselines/gradient.png"));
//   EXPECT_THAT(image, phasespace::MatchesGolden("baselines/plot.png", {.max_diff_pixels = 4}));
//   EXPECT_THAT(image, phasespace::MatchesGolden(expected_image, options));  // options.name
//
// `image` is an io::Image (RGBA8). The baseline is read (PNG, JPEG or WebP) and compared as
// `phasespace compare` does; on a mismatch the actual image and the diff image are written to
// GoldenOptions::output_dir as NAME.actual.png and NAME.diff.png and the explanation names
// them. A missing baseline fails, unless PHASESPACE_UPDATE_GOLDEN=1 is set: then it is written.
// The overload taking an io::Image compares with that image (made in memory, or decoded by the
// caller) instead of a file: its kept files are GoldenOptions::name.actual.png and .diff.png.

#include <gmock/gmock.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include "compare/compare.h"
#include "compare/diff_image.h"
#include "io/image_file.h"
#include "io/png.h"

namespace phasespace {

/// The tolerance of one golden comparison (the manifest's case keys, `phasespace compare`'s
/// flags).
struct GoldenOptions {
    double threshold = 0.1;
    std::optional<long long> max_diff_pixels;
    std::optional<double> max_diff_ratio;
    std::optional<double> min_ssim;
    std::optional<double> max_delta_e;
    bool include_aa = false;
    /// Where a failing comparison writes NAME.actual.png and NAME.diff.png.
    std::filesystem::path output_dir = "golden-output";
    /// The kept files' NAME when the expected image is given as an io::Image (with a path, the
    /// baseline's stem).
    std::string name = "golden";
};

/// compare::compare_images with a GoldenOptions tolerance: the numbers `compare --json` prints.
inline compare::CompareResult compare_images(io::Image expected, io::Image actual,
                                             const GoldenOptions& options = {}) {
    compare::CompareParams p;
    p.pixel.threshold = options.threshold;
    p.pixel.include_aa = options.include_aa;
    p.max_diff_pixels = options.max_diff_pixels;
    p.max_diff_ratio = options.max_diff_ratio;
    p.min_ssim = options.min_ssim;
    p.max_delta_e = options.max_delta_e;
    p.size_policy = compare::SizePolicy::pad;  // a size mismatch fails below, with a diff
    compare::CompareResult r = compare::compare_images(std::move(expected), std::move(actual), p);
    if (r.expected_width != r.actual_width || r.expected_height != r.actual_height) {
        r.pass = false;
        r.failures.insert(r.failures.begin(), "size " + std::to_string(r.actual_width) + "x" +
                                                  std::to_string(r.actual_height) + ", baseline " +
                                                  std::to_string(r.expected_width) + "x" +
                                                  std::to_string(r.expected_height));
    }
    return r;
}

namespace golden_detail {

class MatchesGoldenMatcher {
  public:
    using is_gtest_matcher = void;
    MatchesGoldenMatcher(std::filesystem::path baseline, GoldenOptions options)
        : baseline_(std::move(baseline)), options_(std::move(options)) {}
    MatchesGoldenMatcher(io::Image expected, GoldenOptions options)
        : expected_(std::move(expected)), options_(std::move(options)) {}

    bool MatchAndExplain(const io::Image& actual, std::ostream* why) const {
        const std::string stem = expected_ ? options_.name : baseline_.stem().string();
        const std::filesystem::path actual_file = options_.output_dir / (stem + ".actual.png");
        const std::filesystem::path diff_file = options_.output_dir / (stem + ".diff.png");
        std::error_code ec;
        std::filesystem::remove(actual_file, ec);
        std::filesystem::remove(diff_file, ec);
        if (!expected_ && !std::filesystem::exists(baseline_, ec)) {
            const char* update = std::getenv("PHASESPACE_UPDATE_GOLDEN");
            if (update && std::string(update) == "1") {
                io::write_png(baseline_, actual);
                if (why) *why << "baseline " << baseline_.string() << " written";
                return true;
            }
            std::filesystem::create_directories(options_.output_dir, ec);
            io::write_png(actual_file, actual);
            if (why) {
                *why << "baseline " << baseline_.string() << " is missing (actual image "
                     << actual_file.string() << "; PHASESPACE_UPDATE_GOLDEN=1 writes it)";
            }
            return false;
        }
        const compare::CompareResult r = phasespace::compare_images(
            expected_ ? *expected_ : io::read_image(baseline_), actual, options_);
        if (r.pass) {
            if (why) *why << r.diff_pixels << " differing pixels";
            return true;
        }
        std::filesystem::create_directories(options_.output_dir, ec);
        io::write_png(actual_file, actual);
        io::write_png(diff_file, compare::make_diff_image(r.expected, r.actual, r.classes, {}));
        if (why) {
            *why << r.diff_pixels << " differing pixels of " << r.compared_pixels;
            for (const std::string& f : r.failures) *why << "; fails: " << f;
            *why << "; actual " << actual_file.string() << ", diff " << diff_file.string();
        }
        return false;
    }
    void DescribeTo(std::ostream* os) const { *os << "matches the golden image " << label(); }
    void DescribeNegationTo(std::ostream* os) const {
        *os << "does not match the golden image " << label();
    }

  private:
    std::string label() const {
        if (!expected_) return baseline_.string();
        return options_.name + " (" + std::to_string(expected_->width()) + "x" +
               std::to_string(expected_->height()) + ", in memory)";
    }

    std::filesystem::path baseline_;
    std::optional<io::Image> expected_;  ///< the expected image itself, instead of baseline_
    GoldenOptions options_;
};

}  // namespace golden_detail

/// Matches an io::Image against the golden image at `baseline` (see the top of this file).
inline ::testing::Matcher<const io::Image&> MatchesGolden(std::filesystem::path baseline,
                                                          GoldenOptions options = {}) {
    return golden_detail::MatchesGoldenMatcher(std::move(baseline), std::move(options));
}

/// Matches an io::Image against the expected image `expected` (already in memory); a failure
/// keeps GoldenOptions::name.actual.png and .diff.png in GoldenOptions::output_dir.
inline ::testing::Matcher<const io::Image&> MatchesGolden(io::Image expected,
                                                          GoldenOptions options = {}) {
    return golden_detail::MatchesGoldenMatcher(std::move(expected), std::move(options));
}

}  // namespace phasespace

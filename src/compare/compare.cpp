#include "compare/compare.h"

#include <algorithm>
#include <cstring>

#include "core/format.h"
#include "core/parallel.h"

namespace phasespace::compare {

namespace {

std::string size_text(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

/// `image`'s top-left width x height area; outside `image`, transparent black.
io::Image resized(io::Image image, int width, int height) {
    if (image.width() == width && image.height() == height) return image;
    io::Image out(width, height);
    const int w = std::min(width, image.width()), h = std::min(height, image.height());
    for (int y = 0; y < h; ++y) {
        std::memcpy(&out.bytes()[std::size_t(y) * std::size_t(width) * 4],
                    &image.bytes()[std::size_t(y) * std::size_t(image.width()) * 4],
                    std::size_t(w) * 4);
    }
    return out;
}

/// The ignore flags of the compared area, or an empty vector when nothing is ignored.
std::vector<std::uint8_t> ignore_flags(const CompareParams& params, int width, int height) {
    std::vector<std::uint8_t> flags;
    if (params.ignore.empty() && !params.mask) return flags;
    flags.assign(std::size_t(width) * std::size_t(height), 0);
    for (const Rect& r : params.ignore) {
        const int x0 = std::max(r.x, 0), y0 = std::max(r.y, 0);
        const int x1 = std::min<long long>(width, (long long)r.x + r.width);
        const int y1 = std::min<long long>(height, (long long)r.y + r.height);
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) flags[std::size_t(y) * std::size_t(width) + x] = 1;
        }
    }
    if (params.mask) {
        const io::Image& mask = *params.mask;
        const int w = std::min(width, mask.width()), h = std::min(height, mask.height());
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const io::Rgba8 m = mask.get(x, y);
                if ((m.r | m.g | m.b) != 0 && m.a != 0) {
                    flags[std::size_t(y) * std::size_t(width) + std::size_t(x)] = 1;
                }
            }
        }
    }
    return flags;
}

/// The compared size (r.width, r.height) under params.size_policy, and its note; throws
/// SizeMismatch for a mask of another size or sizes that differ under SizePolicy::fail.
void choose_size(CompareResult& r, const io::Image& expected, const io::Image& actual,
                 const CompareParams& params) {
    const std::string sizes = "expected " + size_text(expected.width(), expected.height()) +
                              ", actual " + size_text(actual.width(), actual.height());
    if (params.mask &&
        (params.mask->width() != expected.width() || params.mask->height() != expected.height())) {
        throw SizeMismatch("mask is " + size_text(params.mask->width(), params.mask->height()) +
                           " but the expected image is " +
                           size_text(expected.width(), expected.height()));
    }
    r.width = expected.width(), r.height = expected.height();
    if (expected.width() == actual.width() && expected.height() == actual.height()) return;
    switch (params.size_policy) {
        case SizePolicy::fail:
            throw SizeMismatch("image sizes differ: " + sizes +
                               " (--size-mismatch crop|pad compares them anyway)");
        case SizePolicy::crop:
            r.width = std::min(expected.width(), actual.width());
            r.height = std::min(expected.height(), actual.height());
            r.notes.push_back("image sizes differ (" + sizes + "): compared the common " +
                              size_text(r.width, r.height) + " top-left area");
            break;
        case SizePolicy::pad:
            r.width = std::max(expected.width(), actual.width());
            r.height = std::max(expected.height(), actual.height());
            r.notes.push_back("image sizes differ (" + sizes + "): padded both to " +
                              size_text(r.width, r.height) + " with transparent pixels");
            break;
    }
}

/// Classes, counts, metrics and clusters of two images of the same size that differ.
void measure_differences(CompareResult& r, const std::vector<std::uint8_t>& ignore,
                         const CompareParams& params) {
    // Each pass over row bands on params.threads threads; integer counts and sums, and
    // SSIM's window values summed in row order: the same result for every thread count.
    r.classes = classify_pixels(r.expected, r.actual, ignore, params.pixel, params.threads);
    const int bands = core::thread_count(params.threads, r.height);
    std::vector<long long> diff(std::size_t(bands), 0), aa(std::size_t(bands), 0);
    core::for_row_bands(r.height, bands, [&](int band, int y0, int y1) {
        long long d = 0, n = 0;
        const std::size_t w = std::size_t(r.width);
        for (std::size_t i = std::size_t(y0) * w; i < std::size_t(y1) * w; ++i) {
            d += is_different(r.classes[i]);
            n += r.classes[i] == PixelClass::antialiased;
        }
        diff[std::size_t(band)] = d, aa[std::size_t(band)] = n;
    });
    for (int band = 0; band < bands; ++band) {
        r.diff_pixels += diff[std::size_t(band)], r.aa_pixels += aa[std::size_t(band)];
    }
    r.mse = mean_squared_error(r.expected, r.actual, ignore, params.threads);
    r.rms = rms_error(r.mse);
    if (params.similarity || params.min_ssim) {
        r.ssim = gaussian_ssim(r.expected, r.actual, ignore, params.threads);
        r.box_ssim = box_ssim(r.expected, r.actual, ignore, params.threads);
    } else {
        r.similarity_computed = false;
    }
    if (params.max_delta_e) {
        const DeltaEStats e =
            delta_e(r.expected, r.actual, *params.max_delta_e, ignore, params.threads);
        r.delta_e_max = e.max, r.delta_e_pixels = e.above;
    }
    if (r.diff_pixels > 0)
        r.clusters = find_clusters(r.classes, r.width, r.height, params.max_boxes);
}

/// r.failures and r.pass from the tolerances of `params`.
void judge(CompareResult& r, const CompareParams& params) {
    const std::string counted = std::to_string(r.diff_pixels) + " differing pixels";
    // no bound given at all: any differing pixel fails; else every bound given must hold
    const bool any_bound =
        params.max_diff_pixels || params.max_diff_ratio || params.min_ssim || params.max_delta_e;
    if (!any_bound && r.diff_pixels > 0) {
        r.failures.push_back(counted + " (none allowed)");
    }
    if (params.max_diff_pixels && r.diff_pixels > *params.max_diff_pixels) {
        r.failures.push_back(counted + " > --max-diff-pixels " +
                             std::to_string(*params.max_diff_pixels));
    }
    if (params.max_diff_ratio && r.diff_ratio > *params.max_diff_ratio) {
        r.failures.push_back("differing ratio " + format_number(r.diff_ratio) +
                             " > --max-diff-ratio " + format_number(*params.max_diff_ratio));
    }
    if (params.max_aa_pixels && r.aa_pixels > *params.max_aa_pixels) {
        r.failures.push_back(std::to_string(r.aa_pixels) +
                             " anti-aliased pixels > --max-aa-pixels " +
                             std::to_string(*params.max_aa_pixels));
    }
    if (params.min_ssim && r.ssim < *params.min_ssim) {
        r.failures.push_back("SSIM " + format_number(r.ssim) + " < --min-ssim " +
                             format_number(*params.min_ssim));
    }
    if (params.max_delta_e && r.delta_e_max.value_or(0) > *params.max_delta_e) {
        r.failures.push_back(std::to_string(r.delta_e_pixels) + " pixels with CIEDE2000 > " +
                             "--max-delta-e " + format_number(*params.max_delta_e) + " (largest " +
                             format_number(*r.delta_e_max) + ")");
    }
    r.pass = r.failures.empty();
}

}  // namespace

CompareResult compare_images(io::Image expected, io::Image actual, const CompareParams& params) {
    CompareResult r;
    r.expected_width = expected.width(), r.expected_height = expected.height();
    r.actual_width = actual.width(), r.actual_height = actual.height();
    choose_size(r, expected, actual, params);
    r.expected = resized(std::move(expected), r.width, r.height);
    r.actual = resized(std::move(actual), r.width, r.height);
    const std::vector<std::uint8_t> ignore = ignore_flags(params, r.width, r.height);
    const long long total = (long long)r.width * r.height;
    r.ignored_pixels = (long long)std::count(ignore.begin(), ignore.end(), std::uint8_t{1});
    r.compared_pixels = total - r.ignored_pixels;

    const std::span<const std::uint8_t> a = r.expected.bytes(), b = r.actual.bytes();
    r.identical = a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size()) == 0;
    if (r.identical) {
        r.classes.assign(std::size_t(total), PixelClass::same);
        for (std::size_t i = 0; i < ignore.size(); ++i) {
            if (ignore[i]) r.classes[i] = PixelClass::ignored;
        }
    } else {
        measure_differences(r, ignore, params);
    }
    if (r.identical && params.max_delta_e) r.delta_e_max = 0.0;
    r.psnr = psnr_db(r.mse);
    r.diff_ratio = r.compared_pixels == 0 ? 0.0 : double(r.diff_pixels) / double(r.compared_pixels);
    judge(r, params);
    return r;
}

void add_similarity(CompareResult& r, const CompareParams& params) {
    if (r.similarity_computed) return;
    const std::vector<std::uint8_t> ignore = ignore_flags(params, r.width, r.height);
    r.ssim = gaussian_ssim(r.expected, r.actual, ignore, params.threads);
    r.box_ssim = box_ssim(r.expected, r.actual, ignore, params.threads);
    r.similarity_computed = true;
}

}  // namespace phasespace::compare

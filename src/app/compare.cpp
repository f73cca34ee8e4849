// `phasespace compare EXPECTED ACTUAL`: pixelmatch-compatible image comparison with metrics,
// masks, size policies, diff images and a JSON report (assets/docs/compare.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/options.h"
#include "compare/compare.h"
#include "compare/diff_image.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/gif_read.h"
#include "io/image_file.h"
#include "io/png.h"
#include "io/video_read.h"

namespace phasespace::app {

namespace {

/// A bad value on the compare command line (exit code 2).
[[noreturn]] void usage_error(const std::string& message) {
    throw InvalidInput(message + " (see phasespace compare --help)");
}

struct CompareCli {
    std::string expected, actual, diff, mask;
    double threshold = 0.1;
    bool include_aa = false;
    std::string alpha_background = "checkerboard";
    std::optional<long long> max_diff_pixels, max_aa_pixels;
    std::optional<double> max_diff_ratio, min_ssim, max_delta_e;
    std::vector<std::string> ignore;
    std::string size_mismatch = "fail";
    std::string diff_mode = "overlay";
    double alpha = 0.1;
    std::string aa_color = "255,255,0", diff_color = "255,0,0", diff_color_alt;
    int heat_gain = 4;
    bool json = false;
};

/// "a,b,c,..." -> exactly `n` integers, or a usage error naming `flag`.
std::vector<long long> parse_integers(const std::string& text, std::size_t n,
                                      const std::string& flag, const std::string& form) {
    std::vector<long long> values;
    const char* p = text.data();
    const char* end = p + text.size();
    while (true) {
        long long v = 0;
        const auto [next, ec] = std::from_chars(p, end, v);
        if (ec != std::errc{}) break;
        values.push_back(v);
        p = next;
        if (p == end || *p != ',') break;
        ++p;
    }
    if (p != end || values.size() != n) {
        usage_error(flag + " '" + text + "' is not " + form);
    }
    return values;
}

compare::Rgb8 parse_colour(const std::string& text, const std::string& flag) {
    const std::vector<long long> v = parse_integers(text, 3, flag, "R,G,B");
    for (long long c : v) {
        if (c < 0 || c > 255) usage_error(flag + " '" + text + "': channels must be 0..255");
    }
    return {std::uint8_t(v[0]), std::uint8_t(v[1]), std::uint8_t(v[2])};
}

template <class Enum, std::size_t N>
Enum parse_name(const std::string& text, const NameTable<Enum, N>& names, const std::string& flag) {
    if (const std::optional<Enum> value = names.find(text)) return *value;
    usage_error(flag + " '" + text + "' is not one of " + names.bar_list());
}

struct Validated {
    compare::CompareParams compare;
    compare::DiffImageParams diff;
};

Validated validate(const CompareCli& o) {
    Validated v;
    if (!(o.threshold >= 0 && o.threshold <= 1)) usage_error("--threshold must be within 0..1");
    v.compare.pixel.threshold = o.threshold;
    v.compare.pixel.include_aa = o.include_aa;
    v.compare.pixel.background =
        parse_name(o.alpha_background, compare::kAlphaBackgroundNames, "--alpha-background");
    if (o.max_diff_pixels && *o.max_diff_pixels < 0) usage_error("--max-diff-pixels must be >= 0");
    if (o.max_aa_pixels && *o.max_aa_pixels < 0) usage_error("--max-aa-pixels must be >= 0");
    if (o.max_diff_ratio && !(*o.max_diff_ratio >= 0 && *o.max_diff_ratio <= 1)) {
        usage_error("--max-diff-ratio must be within 0..1");
    }
    if (o.min_ssim && !(*o.min_ssim >= -1 && *o.min_ssim <= 1)) {
        usage_error("--min-ssim must be within -1..1");
    }
    if (o.max_delta_e && !(*o.max_delta_e >= 0 && *o.max_delta_e <= 1000)) {
        usage_error("--max-delta-e must be within 0..1000");
    }
    v.compare.min_ssim = o.min_ssim;
    v.compare.max_delta_e = o.max_delta_e;
    v.compare.max_diff_pixels = o.max_diff_pixels;
    v.compare.max_aa_pixels = o.max_aa_pixels;
    v.compare.max_diff_ratio = o.max_diff_ratio;
    for (const std::string& text : o.ignore) {
        const std::vector<long long> r = parse_integers(text, 4, "--ignore", "X,Y,W,H");
        if (r[2] < 0 || r[3] < 0) usage_error("--ignore '" + text + "': W and H must be >= 0");
        for (long long c : r) {
            if (c < -(1LL << 30) || c > (1LL << 30))
                usage_error("--ignore '" + text + "' is out of range");
        }
        v.compare.ignore.push_back({int(r[0]), int(r[1]), int(r[2]), int(r[3])});
    }
    v.compare.size_policy =
        parse_name(o.size_mismatch, compare::kSizePolicyNames, "--size-mismatch");
    v.diff.mode = parse_name(o.diff_mode, compare::kDiffModeNames, "--diff-mode");
    if (!(o.alpha >= 0 && o.alpha <= 1)) usage_error("--alpha must be within 0..1");
    v.diff.alpha = o.alpha;
    v.diff.aa_color = parse_colour(o.aa_color, "--aa-color");
    v.diff.diff_color = parse_colour(o.diff_color, "--diff-color");
    if (!o.diff_color_alt.empty())
        v.diff.diff_color_alt = parse_colour(o.diff_color_alt, "--diff-color-alt");
    if (o.heat_gain < 1 || o.heat_gain > 255) usage_error("--heat-gain must be within 1..255");
    v.diff.heat_gain = o.heat_gain;
    return v;
}

/// A metric for the report: an integral value as an integer ("ssim": 1, as format_number
/// writes it), NaN and infinities as null.
nlohmann::ordered_json json_number(double value) {
    if (!std::isfinite(value)) return nullptr;
    if (value == std::trunc(value) && std::abs(value) < 0x1p53) {
        return static_cast<std::int64_t>(value);
    }
    return value;
}

/// json_number of a value that may be absent (null).
nlohmann::ordered_json optional_number(const std::optional<double>& value) {
    return value ? json_number(*value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json json_size(int width, int height) {
    return {{"width", width}, {"height", height}};
}

/// The report as one line of JSON. Names are the file names as given, which need not be UTF-8:
/// invalid bytes become U+FFFD rather than failing the report.
std::string to_json(const CompareCli& o, const compare::CompareResult& r, int code) {
    nlohmann::ordered_json clusters = nlohmann::ordered_json::array();
    for (const compare::Cluster& c : r.clusters.largest) {
        clusters.push_back({{"x", c.x},
                            {"y", c.y},
                            {"width", c.width},
                            {"height", c.height},
                            {"pixels", c.pixels}});
    }
    const nlohmann::ordered_json j = {
        {"expected", o.expected},
        {"actual", o.actual},
        {"expected_size", json_size(r.expected_width, r.expected_height)},
        {"actual_size", json_size(r.actual_width, r.actual_height)},
        {"compared_size", json_size(r.width, r.height)},
        {"size_mismatch", o.size_mismatch},
        {"threshold", json_number(o.threshold)},
        {"include_aa", o.include_aa},
        {"alpha_background", o.alpha_background},
        {"identical", r.identical},
        {"compared_pixels", r.compared_pixels},
        {"ignored_pixels", r.ignored_pixels},
        {"diff_pixels", r.diff_pixels},
        {"diff_ratio", json_number(r.diff_ratio)},
        {"aa_pixels", r.aa_pixels},
        {"mse", json_number(r.mse)},
        {"rms", json_number(r.rms)},
        {"psnr_db", json_number(r.psnr)},
        {"ssim", json_number(r.ssim)},
        {"box_ssim", json_number(r.box_ssim)},
        {"min_ssim", optional_number(o.min_ssim)},
        {"delta_e_max", optional_number(r.delta_e_max)},
        {"delta_e_pixels", r.delta_e_pixels},
        {"max_delta_e", optional_number(o.max_delta_e)},
        {"clusters", r.clusters.count},
        {"largest_clusters", clusters},
        {"diff_image",
         o.diff.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.diff)},
        {"diff_mode", o.diff_mode},
        {"notes", r.notes},
        {"failures", r.failures},
        {"pass", r.pass},
        {"verdict", r.pass ? "match" : "differs"},
        {"exit_code", code},
    };
    return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string to_text(const CompareCli& o, const compare::CompareResult& r) {
    std::ostringstream t;
    const auto percent = [](double ratio) {
        std::ostringstream s;
        s.precision(4);
        s << 100 * ratio << "%";
        return s.str();
    };
    t << (r.pass ? "match" : "DIFFERS") << ": " << o.expected << " vs " << o.actual << " ("
      << r.width << "x" << r.height << (r.identical ? ", identical" : "") << ")\n";
    for (const std::string& f : r.failures) t << "  fails: " << f << "\n";
    t << "  differing  " << r.diff_pixels << " of " << r.compared_pixels << " pixels ("
      << percent(r.diff_ratio) << "), anti-aliased " << r.aa_pixels << ", ignored "
      << r.ignored_pixels << "\n";
    t.precision(6);
    t << "  rms " << r.rms << "  psnr ";
    if (std::isfinite(r.psnr)) {
        t << r.psnr << " dB";
    } else {
        t << "inf";
    }
    t << "  ssim " << r.ssim << "  box ssim " << r.box_ssim;
    if (r.delta_e_max)
        t << "  delta E max " << *r.delta_e_max << " (" << r.delta_e_pixels << " above)";
    t << "\n";
    t << "  clusters   " << r.clusters.count;
    for (const compare::Cluster& c : r.clusters.largest) {
        t << (&c == &r.clusters.largest.front() ? ": " : ", ") << c.pixels << " px in " << c.width
          << "x" << c.height << "+" << c.x << "+" << c.y;
    }
    t << "\n";
    if (!o.diff.empty()) t << "  diff image " << o.diff << " (" << o.diff_mode << ")\n";
    return t.str();
}

/// Whether the file at `path` starts as a GIF (false when it cannot be read: the image reader
/// then reports it).
bool looks_like_gif(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char head[6] = {};
    in.read(head, 6);
    return in.gcount() == 6 &&
           io::is_gif(std::as_bytes(std::span<const char>(head, std::size_t(in.gcount()))));
}

/// `compare A.gif B.gif`: frame counts, per-frame delays and per-frame comparisons, the worst
/// frame (most differing pixels, the first of equals) named; --diff gets its diff image.
/// The PNG files of a folder in name order, as an animation without delays (0 each); throws
/// UnreadableImage (exit 3) when it has none.
io::GifAnimation read_frames_folder(const std::string& dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        throw io::UnreadableImage(io::UnreadableImage::Reason::missing,
                                  dir + ": a folder without PNG frames");
    }
    io::GifAnimation out;
    for (const std::filesystem::path& f : files) {
        out.frames.push_back(io::read_png(f));
        out.delays.push_back(0);
    }
    out.width = out.frames.front().width(), out.height = out.frames.front().height();
    return out;
}

/// One compared frame of two animations (GIFs, PNG folders, videos).
struct FrameCounts {
    bool identical = false, pass = false;
    long long diff_pixels = 0, aa_pixels = 0;
    double diff_ratio = 0, ssim = 1;
    std::vector<std::string> failures;
};

FrameCounts counts_of(const compare::CompareResult& r) {
    return {r.identical, r.pass, r.diff_pixels, r.aa_pixels, r.diff_ratio, r.ssim, r.failures};
}

/// Two animations compared frame by frame, as report_animations prints them.
struct AnimationComparison {
    const char* kind = "gif";  ///< the JSON's "animation": gif, frames or video
    const char* text = "GIF";  ///< how the text line names it
    int expected_width = 0, expected_height = 0, width = 0, height = 0;
    std::size_t frames_expected = 0, frames_actual = 0;
    std::vector<FrameCounts> frames;                  ///< the compared pairs
    std::vector<int> delays_expected, delays_actual;  ///< per compared frame; empty for videos
    std::size_t worst = 0;                            ///< the most differing pixels, the first
};

/// The verdict (the frame counts, the delays where there are any, every frame's tolerance),
/// printed as JSON or text as `o` asks; returns the exit code.
int report_animations(const CompareCli& o, const AnimationComparison& c) {
    const std::size_t n = c.frames.size();
    const bool delays = !c.delays_expected.empty();
    std::vector<std::string> failures;
    if (c.frames_expected != c.frames_actual) {
        failures.push_back(std::to_string(c.frames_actual) + " frames, expected " +
                           std::to_string(c.frames_expected));
    }
    bool pass = c.frames_expected == c.frames_actual;
    for (std::size_t k = 0; k < n; ++k) {
        if (delays && c.delays_expected[k] != c.delays_actual[k]) {
            pass = false;
            failures.push_back("frame " + std::to_string(k + 1) + ": delay " +
                               std::to_string(c.delays_actual[k]) + " cs, expected " +
                               std::to_string(c.delays_expected[k]));
        }
        pass &= c.frames[k].pass;
        for (const std::string& f : c.frames[k].failures)
            failures.push_back("frame " + std::to_string(k + 1) + ": " + f);
    }
    const int code = pass ? exit_code::ok : exit_code::differs;
    if (o.json) {
        nlohmann::ordered_json frames = nlohmann::ordered_json::array();
        for (std::size_t k = 0; k < n; ++k) {
            const FrameCounts& r = c.frames[k];
            nlohmann::ordered_json f = {{"frame", k + 1}};
            if (delays) {
                f["delay_expected"] = c.delays_expected[k];
                f["delay_actual"] = c.delays_actual[k];
            }
            f["identical"] = r.identical;
            f["diff_pixels"] = r.diff_pixels;
            f["aa_pixels"] = r.aa_pixels;
            f["diff_ratio"] = json_number(r.diff_ratio);
            f["ssim"] = json_number(r.ssim);
            f["pass"] = r.pass;
            frames.push_back(std::move(f));
        }
        const nlohmann::ordered_json j = {
            {"expected", o.expected},
            {"actual", o.actual},
            {"animation", c.kind},
            {"expected_size", json_size(c.expected_width, c.expected_height)},
            {"actual_size", json_size(c.width, c.height)},
            {"frames_expected", c.frames_expected},
            {"frames_actual", c.frames_actual},
            {"frames_compared", n},
            {"frames", frames},
            {"worst_frame", c.worst + 1},
            {"worst_diff_pixels", n > 0 ? c.frames[c.worst].diff_pixels : 0},
            {"diff_image",
             o.diff.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.diff)},
            {"failures", failures},
            {"pass", pass},
            {"verdict", pass ? "match" : "differs"},
            {"exit_code", code},
        };
        std::cout << j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace)
                  << "\n"
                  << std::flush;
        return code;
    }
    std::ostringstream t;
    t << (pass ? "match" : "DIFFERS") << ": " << o.expected << " vs " << o.actual << " (" << c.text
      << ", " << c.width << "x" << c.height << ", " << c.frames_actual << " frames, expected "
      << c.frames_expected << ")\n";
    for (const std::string& f : failures) t << "  fails: " << f << "\n";
    for (std::size_t k = 0; k < n; ++k) {
        const FrameCounts& r = c.frames[k];
        t << "  frame " << k + 1 << ": " << r.diff_pixels << " differing pixels, " << r.aa_pixels
          << " anti-aliased";
        if (delays) {
            t << ", delay " << c.delays_actual[k] << " cs (expected " << c.delays_expected[k]
              << ")";
        } else {
            t << ", SSIM " << r.ssim;
        }
        t << (r.identical ? ", identical" : "") << "\n";
    }
    if (n > 0) {
        t << "  worst frame " << c.worst + 1 << ": " << c.frames[c.worst].diff_pixels
          << " differing pixels\n";
    }
    if (!o.diff.empty()) t << "  diff image " << o.diff << " (frame " << c.worst + 1 << ")\n";
    std::cout << t.str() << std::flush;
    return code;
}

int run_compare_gifs(const CompareCli& o, Validated& v, bool folders) {
    const io::GifAnimation e = folders ? read_frames_folder(o.expected) : io::read_gif(o.expected);
    const io::GifAnimation a = folders ? read_frames_folder(o.actual) : io::read_gif(o.actual);
    if (!o.mask.empty()) v.compare.mask = io::read_png(o.mask);
    AnimationComparison c;
    c.kind = folders ? "frames" : "gif";
    c.text = folders ? "PNG frames" : "GIF";
    c.expected_width = e.width, c.expected_height = e.height, c.width = a.width,
    c.height = a.height;
    c.frames_expected = e.frames.size(), c.frames_actual = a.frames.size();
    const std::size_t n = std::min(e.frames.size(), a.frames.size());
    std::optional<compare::CompareResult> worst;
    for (std::size_t k = 0; k < n; ++k) {
        compare::CompareResult r = compare::compare_images(e.frames[k], a.frames[k], v.compare);
        c.frames.push_back(counts_of(r));
        c.delays_expected.push_back(e.delays[k]);
        c.delays_actual.push_back(a.delays[k]);
        if (!worst || r.diff_pixels > worst->diff_pixels) c.worst = k, worst = std::move(r);
    }
    if (!o.diff.empty() && worst) {
        io::write_png(o.diff, compare::make_diff_image(worst->expected, worst->actual,
                                                       worst->classes, v.diff));
    }
    return report_animations(o, c);
}

/// `compare A.mp4 B.mp4`: two videos decoded by ffmpeg side by side, one frame of each in
/// memory at a time (and the worst pair's images for --diff); frame counts and every frame with
/// the tolerance, the worst frame named. Videos carry no per-frame delays to compare.
int run_compare_videos(const CompareCli& o, Validated& v) {
    io::VideoReader expected(o.expected), actual(o.actual);
    if (!o.mask.empty()) v.compare.mask = io::read_png(o.mask);
    AnimationComparison c;
    c.kind = "video";
    c.text = "video";
    std::optional<compare::CompareResult> worst;
    io::Image e, a;
    bool more_e = expected.next(e), more_a = actual.next(a);
    c.width = more_a ? a.width() : 0, c.height = more_a ? a.height() : 0;
    c.expected_width = more_e ? e.width() : 0, c.expected_height = more_e ? e.height() : 0;
    while (more_e && more_a) {
        compare::CompareResult r = compare::compare_images(e, a, v.compare);
        c.frames.push_back(counts_of(r));
        if (!worst || r.diff_pixels > worst->diff_pixels) {
            c.worst = c.frames.size() - 1;
            worst = std::move(r);
        }
        more_e = expected.next(e);
        more_a = actual.next(a);
    }
    // the longer one's remaining frames are counted, not compared
    while (more_e) more_e = expected.next(e);
    while (more_a) more_a = actual.next(a);
    c.frames_expected = std::size_t(expected.frames()),
    c.frames_actual = std::size_t(actual.frames());
    if (!o.diff.empty() && worst) {
        io::write_png(o.diff, compare::make_diff_image(worst->expected, worst->actual,
                                                       worst->classes, v.diff));
    }
    return report_animations(o, c);
}

int run_compare(const CompareCli& o) {
    Validated v = validate(o);
    // before any work: the diff image must not replace an input (the baseline above all)
    for (const std::string& input : {o.expected, o.actual, o.mask}) {
        if (!input.empty()) note_input(input);
    }
    if (!o.diff.empty()) io::claim_output(o.diff, "--diff");
    std::error_code ec;
    const bool dir_expected = std::filesystem::is_directory(o.expected, ec);
    const bool dir_actual = std::filesystem::is_directory(o.actual, ec);
    // two folders: frames; one folder: the image reader refuses it (exit 3, "cannot read PNG")
    if (dir_expected && dir_actual) return run_compare_gifs(o, v, true);
    const bool video_expected = io::is_video_path(o.expected),
               video_actual = io::is_video_path(o.actual);
    if (video_expected != video_actual) {
        usage_error(std::string(video_expected ? "EXPECTED" : "ACTUAL") + " '" +
                    (video_expected ? o.expected : o.actual) +
                    "' is a video and the other is not: compare two videos, GIFs or images");
    }
    if (video_expected) return run_compare_videos(o, v);
    const bool gif_expected = looks_like_gif(o.expected), gif_actual = looks_like_gif(o.actual);
    if (gif_expected != gif_actual) {
        usage_error(std::string(gif_expected ? "EXPECTED" : "ACTUAL") + " '" +
                    (gif_expected ? o.expected : o.actual) +
                    "' is a GIF and the other is not: compare two GIFs or two images");
    }
    if (gif_expected) return run_compare_gifs(o, v, false);
    // The two decodes are independent: run them on two threads (most of the time is decoding).
    // PNG, JPEG or WebP, by the first bytes (io/image_file.h)
    auto expected_png = std::async(std::launch::async, [&] { return io::read_image(o.expected); });
    io::Image actual;
    std::exception_ptr actual_error;
    try {
        actual = io::read_image(o.actual);
    } catch (...) {
        actual_error = std::current_exception();
    }
    io::Image expected = expected_png.get();  // rethrows: the expected file's error comes first
    if (actual_error) std::rethrow_exception(actual_error);
    if (!o.mask.empty()) v.compare.mask = io::read_png(o.mask);
    const compare::CompareResult r =
        compare::compare_images(std::move(expected), std::move(actual), v.compare);
    for (const std::string& note : r.notes)
        std::cerr << "phasespace compare: note: " << note << "\n";
    if (!o.diff.empty()) {
        io::write_png(o.diff, compare::make_diff_image(r.expected, r.actual, r.classes, v.diff));
    }
    const int code = r.pass ? exit_code::ok : exit_code::differs;
    std::cout << (o.json ? to_json(o, r, code) : to_text(o, r)) << std::flush;
    return code;
}

/// The compare command line proper, parsed apart from the global one: everything after `compare`
/// is its own (its --help included).
int parse_and_run(std::vector<std::string> args) {
    CLI::App cli{
        "Compare an ACTUAL PNG with the EXPECTED one, pixelmatch-compatible. Exit codes (the "
        "table of every phasespace command): 0 match, 1 differs beyond tolerance, 2 usage error, "
        "3 unreadable or missing input, 4 --diff not writable, 6 size mismatch. Two GIFs (or two "
        "folders of PNG frames, in name order) are compared frame by frame (frame counts, "
        "delays, each frame; the worst frame named), and so are two videos (.mp4, .webm, .mkv, "
        ".mov, decoded by ffmpeg, which must be on PATH: exit 5 without it). "
        "See assets/docs/compare.md.",
        "phasespace compare"};
    CompareCli o;
    cli.add_option("EXPECTED", o.expected, "The reference PNG")->required();
    cli.add_option("ACTUAL", o.actual, "The PNG to check")->required();
    cli.add_option("--diff", o.diff, "Write a diff image PNG here (atomically)");
    cli.add_option("--diff-mode", o.diff_mode, "overlay (pixelmatch's), heat or side")
        ->capture_default_str();
    cli.add_option("--threshold", o.threshold,
                   "pixelmatch threshold 0..1: a pixel differs when its squared YIQ distance "
                   "exceeds 35215 threshold^2")
        ->capture_default_str();
    cli.add_flag("--include-aa", o.include_aa,
                 "Count anti-aliased pixels as different (pixelmatch includeAA)");
    cli.add_option("--alpha-background", o.alpha_background,
                   "Blend semi-transparent pixels against pixelmatch 7's checkerboard or white")
        ->capture_default_str();
    cli.add_option("--max-diff-pixels", o.max_diff_pixels, "Pass with at most N differing pixels");
    cli.add_option("--max-diff-ratio", o.max_diff_ratio,
                   "Pass with at most this fraction (0..1) of compared pixels differing");
    cli.add_option("--max-aa-pixels", o.max_aa_pixels, "Fail with more than N anti-aliased pixels");
    cli.add_option("--min-ssim", o.min_ssim,
                   "Pass only with a Gaussian SSIM (Wang 2004, skimage's) of at least this");
    cli.add_option("--max-delta-e", o.max_delta_e,
                   "Pass only when no pixel's CIEDE2000 colour difference exceeds this (2.3: "
                   "just noticeable)");
    cli.add_option("--ignore", o.ignore, "Ignore the rectangle X,Y,W,H (repeatable)")
        ->allow_extra_args(false);
    cli.add_option("--mask", o.mask,
                   "PNG of the expected image's size; pixels with colour and alpha non-zero are "
                   "ignored");
    cli.add_option("--size-mismatch", o.size_mismatch, "fail (exit 6), crop or pad")
        ->capture_default_str();
    cli.add_option("--alpha", o.alpha,
                   "Opacity 0..1 of unchanged pixels in the overlay (pixelmatch alpha)")
        ->capture_default_str();
    cli.add_option("--aa-color", o.aa_color, "R,G,B of anti-aliased pixels in the overlay")
        ->capture_default_str();
    cli.add_option("--diff-color", o.diff_color, "R,G,B of differing pixels in the overlay")
        ->capture_default_str();
    cli.add_option("--diff-color-alt", o.diff_color_alt,
                   "R,G,B of differing pixels where ACTUAL is darker (default: --diff-color)");
    cli.add_option("--heat-gain", o.heat_gain, "heat mode: |difference| multiplier 1..255")
        ->capture_default_str();
    cli.add_flag("--json", o.json, "Print every metric and the verdict as one JSON object");
    std::reverse(args.begin(), args.end());  // CLI11's vector form takes the arguments reversed
    refuse_meaningless_values(cli);
    try {
        cli.parse(args);
    } catch (const CLI::Success&) {
        std::cout << cli.help();
        return exit_code::ok;
    } catch (const CLI::ParseError& e) {
        usage_error(e.what());
    }
    return run_compare(o);
}

}  // namespace

void add_compare_command(CLI::App& app, int& status) {
    CLI::App* command = app.add_subcommand(
        "compare",
        "Compare an ACTUAL PNG with the EXPECTED one (pixelmatch-compatible counts, RMS, PSNR, "
        "SSIM, clusters, diff images); see 'phasespace compare --help'");
    // Everything after `compare` goes to the compare parser, --help included.
    command->set_help_flag();
    command->prefix_command();
    command->callback([command, &status] { status = parse_and_run(command->remaining()); });
}

}  // namespace phasespace::app

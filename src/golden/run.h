#pragma once
// `phasespace golden run`: each case's image against its baseline (exact bytes first, then the
// case's tolerance), baselines written as --update allows, a report and JUnit XML at the end.

#include <csignal>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/names.h"
#include "core/stop.h"
#include "golden/fingerprint.h"
#include "golden/manifest.h"
#include "io/image.h"

namespace phasespace::golden {

/// Which baselines a run may write.
enum class UpdateMode {
    none,     ///< never (the default)
    missing,  ///< create missing baselines
    changed,  ///< create missing ones and rewrite those that fail their tolerance
    all,      ///< create missing ones and rewrite every one whose bytes differ
};
inline constexpr auto kUpdateModeNames = name_table<UpdateMode>({
    {UpdateMode::none, "none"},
    {UpdateMode::missing, "missing"},
    {UpdateMode::changed, "changed"},
    {UpdateMode::all, "all"},
});

using core::Interrupted;

enum class Status { passed, failed, written, updated };
inline constexpr auto kStatusNames = name_table<Status>({
    {Status::passed, "passed"},
    {Status::failed, "failed"},
    {Status::written, "written"},
    {Status::updated, "updated"},
});

/// Why a case failed, for JUnit's failure type.
enum class Failure { none, mismatch, size_mismatch, missing_baseline, no_image };
inline constexpr auto kFailureNames = name_table<Failure>({
    {Failure::none, ""},
    {Failure::mismatch, "mismatch"},
    {Failure::size_mismatch, "size-mismatch"},
    {Failure::missing_baseline, "missing-baseline"},
    {Failure::no_image, "no-image"},
});

/// The numbers of one comparison (CompareResult without its images).
struct Metrics {
    int width = 0, height = 0, baseline_width = 0, baseline_height = 0;
    bool identical = false;
    long long compared_pixels = 0, ignored_pixels = 0, diff_pixels = 0, aa_pixels = 0;
    double diff_ratio = 0, rms = 0, psnr = 0;
    /// Computed for every case that failed or has a min_ssim bound, and where the pixels are
    /// identical (1); a passing case without the bound leaves them out (half its time).
    std::optional<double> ssim, box_ssim;
    std::optional<double> delta_e_max;  ///< when the case bounds it
    long long delta_e_pixels = 0;
    int clusters = 0;
    std::vector<compare::Cluster> largest;
};

/// One checked frame of a frames case, for the report's frame strip.
struct FrameResult {
    std::int64_t index = 0;  ///< 1-based
    bool passed = false;
    bool keyframe = false;
    bool hash_matches = false;   ///< its stored hash is its pixels' (false: none stored)
    std::string summary;         ///< "hash matches", "12 differing pixels", "pixel hash differs"
    long long diff_pixels = -1;  ///< a compared keyframe's count; -1: not compared
    /// PNG bytes shown in the strip (kept for every failing frame and for every keyframe
    /// whose hash changed).
    std::vector<std::byte> expected_png, actual_png, diff_png;
};

/// Failing frames (besides compared keyframes) named one by one in a case's details (the
/// console and JUnit): the rest are summed up in one line; all keep their images.
inline constexpr int kMaxListedFrames = 24;

struct CaseResult {
    const Case* c = nullptr;
    Status status = Status::passed;
    Failure failure = Failure::none;
    std::string summary;               ///< one line: "identical bytes", "3 differing pixels ..."
    std::vector<std::string> details;  ///< failed criteria, notes, a command's stderr
    std::optional<Metrics> metrics;    ///< when the images were compared
    /// The rendering environment differs from the baseline's: the differing fields.
    std::vector<std::string> fingerprint_changes;
    bool fingerprint_stored = false;  ///< the baseline has a fingerprint
    double seconds = 0;
    /// The baseline used or written: its image path, and with baseline sets its set.
    std::filesystem::path baseline;
    std::string baseline_set;
    bool baseline_fallback = false;           ///< the set is a fallback of the environment's own
    bool hash_baseline = false;               ///< the set holds a pixel hash for the case
    int attempts = 1;                         ///< runs of a command case (retries + 1 at most)
    bool flaky = false;                       ///< passed on a retry after a failed run
    std::vector<std::string> flaky_failures;  ///< "attempt N: summary" of each failed attempt
    /// PNG bytes shown in the report (kept for failed, written and updated cases only).
    std::vector<std::byte> expected_png, actual_png, diff_png;
    /// An animation case: the actual GIF's bytes (kept as NAME.actual.gif when it fails); the
    /// PNGs above are then its worst frame's.
    std::vector<std::byte> actual_animation;
    /// Files kept next to the report for a failed case (empty when not written).
    std::filesystem::path actual_file, diff_file;
    /// A frames case: its checked frames in order, and the animation's frame count.
    std::vector<FrameResult> frames;
    std::int64_t frame_count = 0;
    /// A frames case: the actual hash file's text (kept as NAME.actual.frames.sha256 when the
    /// case fails, for `golden approve`).
    std::string actual_frame_hashes;
};

/// Receives a frames case's frames: the 1-based frame number and the pixels, indices ascending.
using FrameSink = std::function<void(std::int64_t index, const io::Image& frame)>;
/// Makes a frames case's frames: calls the sink for every frame of the selection that the
/// animation has (it may call it for others too: they are skipped) and returns the animation's
/// frame count. Throws as an ImageMaker does.
using FrameMaker = std::function<std::int64_t(const Case&, const FrameSink&)>;

struct RunParams {
    UpdateMode update = UpdateMode::none;
    bool ci = false;                   ///< the environment variable CI is set: never create
    std::filesystem::path report_dir;  ///< empty: no report
    std::vector<std::string> filters;  ///< case-name globs (or substrings); empty: all
    Fingerprint fingerprint;           ///< the current rendering environment
    /// With baseline sets: the set looked in first and written to (empty: the environment's).
    std::string baseline_set;
    int shard_index = 1, shard_count = 1;  ///< --shard I/N: this run's share of the cases
    core::StopToken stop;                  ///< asks the run to stop
    /// Makes the frames of frames cases; empty: such a case fails ("no frame maker").
    FrameMaker make_frames;
    /// Command cases whose images are made at once (`--jobs`): while one case is judged the
    /// next ones' commands run and their PNGs are decoded on other threads. 0: the hardware
    /// threads; 1: one case at a time. Scene and frames cases are always made on the calling
    /// thread (it owns the GL renderer). Results, console lines and reports keep the manifest's
    /// order whatever the count.
    int jobs = 0;
};

/// A case's image: the PNG (or an animation case's GIF) file bytes, and their pixels when the
/// maker decoded them already (a command's PNG is decoded to check it), so that the run does
/// not decode them again.
struct MadeImage {
    std::vector<std::byte> bytes;
    std::optional<io::Image> pixels;  ///< decode_png(bytes), when the maker has it
};

/// Makes a case's image. Throws Error with a user-facing message when it cannot (the case fails
/// with it) or Interrupted (the run stops). With RunParams::jobs > 1 it is called for command
/// cases from other threads, concurrently with each other and with a scene case's call.
using ImageMaker = std::function<MadeImage(const Case&)>;

struct RunSummary {
    std::vector<CaseResult> results;
    int passed = 0, failed = 0, written = 0, updated = 0, flaky = 0;
    std::filesystem::path html, junit, json;  ///< the report files (empty when not written)
    int exit_code() const {
        return failed ? phasespace::exit_code::differs : phasespace::exit_code::ok;
    }
};

/// The cases whose names match any of `filters` (all when empty); throws InvalidInput (exit 2)
/// when filters select none.
std::vector<const Case*> select_cases(const Manifest& manifest,
                                      const std::vector<std::string>& filters);

/// Runs the selected cases in manifest order, printing one line per case on `console`, writes
/// the report (when params.report_dir is set) and returns the outcome. Throws Interrupted when
/// stopped (no report, no partial file), WriteError (exit 4) when a baseline, the fingerprint
/// file or the report cannot be written.
RunSummary run_golden(const Manifest& manifest, const RunParams& params, const ImageMaker& make,
                      std::ostream& console);

}  // namespace phasespace::golden

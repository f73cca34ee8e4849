#pragma once
// Golden-image manifests: TOML files listing the cases of a visual regression suite, each a
// scene or a command that writes a PNG, its baseline and its tolerance (assets/docs/golden.md).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compare/compare.h"
#include "core/error.h"
#include "core/names.h"

namespace phasespace::golden {

/// An invalid manifest: the message starts with file:line:column (exit code 2).
class ManifestError : public InvalidInput {
  public:
    explicit ManifestError(const std::string& message) : InvalidInput(message) {}
};

/// A case's pass criteria and masks: `phasespace compare`'s options.
struct Tolerance {
    double threshold = 0.1;
    bool include_aa = false;
    compare::AlphaBackground background = compare::AlphaBackground::checkerboard;
    std::optional<long long> max_diff_pixels, max_aa_pixels;
    std::optional<double> max_diff_ratio;
    std::optional<double> min_ssim;     ///< the Gaussian SSIM must be at least this
    std::optional<double> max_delta_e;  ///< no pixel's CIEDE2000 may exceed this
    std::vector<compare::Rect> ignore;
    std::filesystem::path mask;  ///< empty: none; else resolved against the manifest's folder
};

enum class CaseKind { scene, command };

/// What a case's scene or command writes: a PNG, or a vector figure that the run rasterises
/// (pdftocairo, rsvg-convert) at the case's dpi before comparing it like a PNG.
enum class Output { png, pdf, svg };
inline constexpr auto kOutputNames = name_table<Output>({
    {Output::png, "png"},
    {Output::pdf, "pdf"},
    {Output::svg, "svg"},
});

/// What a written baseline keeps: the PNG, the SHA-256 of its pixels, or both.
enum class Store { image, hash, both };
inline constexpr auto kStoreNames = name_table<Store>({
    {Store::image, "image"},
    {Store::hash, "hash"},
    {Store::both, "both"},
});

/// Where the frames of an animation case come from: a command case's {out} is a GIF, a video
/// (MP4, read through ffmpeg) or a folder the command fills with PNG frames (name order); a
/// scene case renders its animation in-process (`scene`).
enum class FramesFrom { scene, gif, mp4, folder };
inline constexpr auto kFramesFromNames = name_table<FramesFrom>({
    {FramesFrom::scene, "scene"},
    {FramesFrom::gif, "gif"},
    {FramesFrom::mp4, "mp4"},
    {FramesFrom::folder, "frames"},
});

/// The frames an animation case checks (`frames = "all"`, `frames = "1:600:10"`, `frames =
/// [1, 10, "20:30"]`): 1-based frame numbers as `frame` and `animate --frames` take them, ranges
/// FIRST:LAST[:STEP] with LAST included (FIRST left out: 1; LAST left out: to the end).
struct FrameSelection {
    struct Range {
        std::int64_t start = 1;
        std::optional<std::int64_t> stop;  ///< included; none: to the last frame
        std::int64_t step = 1;
    };
    bool all = false;
    std::vector<Range> ranges;  ///< a single frame k is the range k:k

    /// Whether frame `k` (1-based) is checked.
    bool contains(std::int64_t k) const;
    /// The checked frames of an animation of `count` frames, ascending, each once.
    std::vector<std::int64_t> indices(std::int64_t count) const;
    /// The indices named that a `count`-frame animation lacks (a range's first frame, a single
    /// index): the case fails naming them.
    std::vector<std::int64_t> beyond(std::int64_t count) const;
    /// As written in the manifest: "all", "1:600:10", "[1, 10, 20:30]".
    std::string text() const;
};

struct Case {
    std::string name;   ///< unique in the manifest; [A-Za-z0-9._-], used in file names
    std::string where;  ///< "manifest.toml:12:1", for messages
    CaseKind kind = CaseKind::scene;
    // kind == scene
    std::filesystem::path scene;        ///< resolved against the manifest's folder
    std::vector<std::string> sets;      ///< --set overrides
    std::optional<std::int64_t> frame;  ///< 1-based frame of the scene's animation
    // kind == command: argv (run directly) or one shell line (run by /bin/sh -c)
    std::vector<std::string> argv;
    std::string shell;
    double timeout = 300;            ///< seconds a command may run
    Output output = Output::png;     ///< what the scene is rendered to / the command writes
    double dpi = 96;                 ///< pdf/svg: rasterised at this many px per inch
    std::filesystem::path baseline;  ///< resolved against the manifest's folder (no sets)
    /// With baseline sets: the baseline's path inside a set (default NAME.png).
    std::filesystem::path baseline_file;
    Store store = Store::image;  ///< what --update writes
    int retries = 0;             ///< command cases: runs after a failed one
    Tolerance tolerance;
    /// An animation case checked frame by frame against per-frame pixel hashes
    /// (NAME.frames.sha256, its `baseline_file`) and keyframe images (NAME.frame-K.png).
    std::optional<FrameSelection> frames;
    std::vector<std::int64_t> keyframes;  ///< 1-based, ascending; each among `frames`
    FramesFrom frames_from = FramesFrom::scene;

    /// Whether this is a frames case (the `frames` key).
    bool frames_case() const { return frames.has_value(); }
    /// A keyframe's baseline file, beside the hash file: NAME.frame-K.png.
    std::filesystem::path keyframe_file(std::int64_t k) const;

    /// An animation case: its baseline is a GIF (`baseline = "NAME.gif"`), its command writes
    /// one, and the two are compared frame by frame.
    bool animation() const {
        return (baseline_file.empty() ? baseline : baseline_file).extension() == ".gif";
    }

    /// How the case makes its image, for reports ("scene x.toml, frame 3", "command ...").
    std::string source_text() const;
    /// ", pdf rasterised at 96 dpi" for a vector case, "" for a PNG one.
    std::string vector_text() const;
};

struct Manifest {
    std::filesystem::path path;         ///< the manifest file
    std::filesystem::path dir;          ///< its folder: relative paths resolve here
    std::filesystem::path fingerprint;  ///< where the baselines' fingerprints are stored
    /// The folder of the baseline sets (baselines/<key>/NAME.png); empty: the baselines are
    /// next to the manifest (each set keeps its own fingerprint.toml and hashes.toml).
    std::filesystem::path baselines;
    std::vector<Case> cases;
};

/// Reads and validates a manifest; throws Error (exit 3) when the file cannot be read and
/// ManifestError naming file:line:column otherwise.
Manifest load_manifest(const std::filesystem::path& path);

/// The same from text; `path` names the file in messages and locates relative paths.
Manifest parse_manifest(std::string_view toml_text, const std::filesystem::path& path);

/// The compare parameters of a tolerance (mask not loaded).
compare::CompareParams compare_params(const Tolerance& tolerance);

}  // namespace phasespace::golden

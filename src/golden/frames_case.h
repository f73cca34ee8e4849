#pragma once
// Frames cases (assets/docs/golden.md#frames-cases): an animation checked frame by frame against
// one small hash file (NAME.frames.sha256: each checked frame's pixel SHA-256) and the image
// baselines of its keyframes (NAME.frame-K.png), compared with the case's tolerance when their
// hash differs.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "golden/manifest.h"
#include "golden/run.h"

namespace phasespace::golden {

/// A frames case's hash file: the animation's frame count and the checked frames' hashes.
struct FrameHashes {
    std::int64_t count = 0;
    std::map<std::int64_t, std::string> hashes;  ///< 1-based frame number -> pixel_sha256
};

/// The text of a hash file: a comment line, "count N", then "INDEX SHA256" lines ascending.
std::string frame_hashes_text(const FrameHashes& hashes);

/// Parses a hash file's text; throws ManifestError naming `path`:line:1 when it is not one.
FrameHashes parse_frame_hashes(const std::string& text, const std::filesystem::path& path);

/// Reads a hash file (nullopt when there is none); throws as parse_frame_hashes, ReadError when
/// it cannot be read.
std::optional<FrameHashes> read_frame_hashes(const std::filesystem::path& path);

/// What checking a frames case's frames found.
struct FramesCheck {
    FrameHashes actual;                 ///< the hashes of the frames made
    std::vector<FrameResult> frames;    ///< each checked frame's verdict (all pass: no baseline)
    std::vector<std::string> failures;  ///< "fails: ..." lines (count, frames beyond the end)
    std::map<std::int64_t, io::Image> keyframes;  ///< every keyframe's pixels
    std::vector<std::int64_t> missing_keyframes;  ///< keyframes without an image baseline
    int failed_frames = 0;
    bool pass() const { return failures.empty() && failed_frames == 0; }
    /// Keyframe `k`'s PNG, encoded at the first call (a run whose keyframes match writes and
    /// shows none of them).
    const std::vector<std::byte>& keyframe_png(std::int64_t k);
    std::map<std::int64_t, std::vector<std::byte>> keyframe_pngs;  ///< those encoded so far
};

/// Writes a frames case's baselines: `hashes_text` as `hash_file` and each of `keyframes`
/// (frame number, PNG bytes) beside it as case `c`'s NAME.frame-K.png, each atomically and
/// committed together (all or none). Returns the files written, the hash file first. Throws
/// WriteError.
std::vector<std::filesystem::path> write_frames_baseline(
    const Case& c, const std::filesystem::path& hash_file, const std::string& hashes_text,
    const std::vector<std::pair<std::int64_t, std::span<const std::byte>>>& keyframes);

/// Makes case `c`'s frames with `make` and checks each selected one against `stored` (none: no
/// hash file yet, every frame is new) and the keyframe images in `keyframe_dir` (the hash
/// file's folder) with the case's tolerance (`params`).
FramesCheck check_frames(const Case& c, const std::optional<FrameHashes>& stored,
                         const std::filesystem::path& keyframe_dir,
                         const compare::CompareParams& params, const FrameMaker& make);

}  // namespace phasespace::golden

// Frames cases: hash files, and each frame against its hash or keyframe image.
#include "golden/frames_case.h"

#include <algorithm>
#include <sstream>

#include "compare/diff_image.h"
#include "core/bounded_read.h"
#include "golden/baselines.h"
#include "io/atomic_file.h"
#include "io/png.h"

namespace phasespace::golden {

namespace fs = std::filesystem;

std::string frame_hashes_text(const FrameHashes& h) {
    std::string out =
        "# phasespace golden frame hashes: frame number (1-based, as the manifest's frames) and "
        "the SHA-256 of its pixels "
        "(assets/docs/golden.md#frames-cases)\ncount " +
        std::to_string(h.count) + "\n";
    for (const auto& [k, hash] : h.hashes) out += std::to_string(k) + " " + hash + "\n";
    return out;
}

FrameHashes parse_frame_hashes(const std::string& text, const fs::path& path) {
    FrameHashes out;
    std::istringstream in(text);
    int line_number = 0;
    bool have_count = false;
    const auto fail = [&](const std::string& what) {
        throw ManifestError(path.string() + ":" + std::to_string(line_number) + ":1: " + what);
    };
    for (std::string line; std::getline(in, line);) {
        ++line_number;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string first, second, rest;
        fields >> first >> second >> rest;
        const bool index = !first.empty() && first.size() <= 10 &&
                           first.find_first_not_of("0123456789") == std::string::npos;
        if (first == "count" && !have_count && !second.empty() && rest.empty() &&
            second.size() <= 10 && second.find_first_not_of("0123456789") == std::string::npos) {
            out.count = std::stoll(second);
            have_count = true;
        } else if (index && have_count && rest.empty() && second.size() == 64 &&
                   second.find_first_not_of("0123456789abcdef") == std::string::npos) {
            const std::int64_t k = std::stoll(first);
            if (!out.hashes.emplace(k, second).second) {
                fail("frame " + first + " is listed twice");
            }
        } else {
            fail(have_count ? "expected 'INDEX SHA256' (64 lowercase hex digits)"
                            : "expected 'count N' before the frames");
        }
    }
    if (!have_count) {
        ++line_number;
        fail("no 'count N' line: not a frame hash file");
    }
    return out;
}

std::optional<FrameHashes> read_frame_hashes(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return std::nullopt;
    BoundedRead how;
    how.what = "frame hash file";
    how.cap = std::size_t{64} << 20;
    return parse_frame_hashes(read_bounded(path, how), path);
}

const std::vector<std::byte>& FramesCheck::keyframe_png(std::int64_t k) {
    auto it = keyframe_pngs.find(k);
    if (it == keyframe_pngs.end())
        it = keyframe_pngs.emplace(k, io::encode_png(keyframes.at(k))).first;
    return it->second;
}

std::vector<fs::path> write_frames_baseline(
    const Case& c, const fs::path& hash_file, const std::string& hashes_text,
    const std::vector<std::pair<std::int64_t, std::span<const std::byte>>>& keyframes) {
    std::vector<fs::path> written = {hash_file};
    std::vector<io::AtomicFile> files;
    files.emplace_back(hash_file, io::InputReplace::allowed);
    files.back().write(hashes_text);
    for (const auto& [k, png] : keyframes) {
        written.push_back(hash_file.parent_path() / c.keyframe_file(k).filename());
        files.emplace_back(written.back(), io::InputReplace::allowed);
        files.back().write(png);
    }
    for (io::AtomicFile& f : files) f.commit();
    return written;
}

FramesCheck check_frames(const Case& c, const std::optional<FrameHashes>& stored,
                         const fs::path& keyframe_dir, const compare::CompareParams& params,
                         const FrameMaker& make) {
    FramesCheck out;
    std::int64_t last = 0;
    const std::int64_t count = make(c, [&](std::int64_t k, const io::Image& frame) {
        if (k <= last || !c.frames->contains(k)) return;
        last = k;
        FrameResult fr;
        fr.index = k;
        fr.keyframe = std::binary_search(c.keyframes.begin(), c.keyframes.end(), k);
        const std::string hash = pixel_sha256(frame);
        out.actual.hashes[k] = hash;
        std::vector<std::byte> png;
        const auto png_of = [&]() -> const std::vector<std::byte>& {
            if (png.empty()) png = io::encode_png(frame);
            return png;
        };
        const fs::path key_file = keyframe_dir / c.keyframe_file(k).filename();
        std::error_code ec;
        const bool key_image = fr.keyframe && fs::is_regular_file(key_file, ec);
        if (fr.keyframe) {
            out.keyframes[k] = frame;  // its PNG is encoded only when written or shown
            if (!key_image) out.missing_keyframes.push_back(k);
        }
        if (!stored) {
            fr.passed = true;
            fr.summary = "new";
            out.frames.push_back(std::move(fr));
            return;
        }
        const auto it = stored->hashes.find(k);
        fr.hash_matches = it != stored->hashes.end() && it->second == hash;
        if (fr.hash_matches) {
            fr.passed = true;
            fr.summary = "pixel hash matches";
        } else if (key_image) {
            compare::CompareResult r;
            io::Image expected;
            try {
                expected = io::read_png(key_file);
                r = compare::compare_images(expected, frame, params);
                fr.passed = r.pass;
                fr.diff_pixels = r.diff_pixels;
                fr.summary = (r.pass ? "within tolerance: " : "") + std::to_string(r.diff_pixels) +
                             " differing pixels";
                for (const std::string& f : r.failures) {
                    out.failures.push_back("fails: frame " + std::to_string(k) + ": " + f);
                }
            } catch (const compare::SizeMismatch& e) {
                fr.summary = e.what();
                out.failures.push_back("fails: frame " + std::to_string(k) + ": " + e.what());
            } catch (const io::UnreadableImage& e) {
                fr.summary = e.what();
                out.failures.push_back("fails: frame " + std::to_string(k) + ": " + e.what());
            }
            if (!fr.passed) {
                fr.expected_png = io::read_png_bytes(key_file);
                fr.actual_png = png_of();
                if (r.expected.width() > 0) {
                    fr.diff_png = io::encode_png(
                        compare::make_diff_image(r.expected, r.actual, r.classes, {}));
                }
            }
        } else {
            fr.summary = it == stored->hashes.end()
                             ? "no stored hash"
                             : "pixel hash differs (no keyframe image to compare)";
        }
        if (!fr.passed) {
            ++out.failed_frames;
            if (!key_image && out.failed_frames <= kMaxListedFrames) {
                out.failures.push_back("fails: frame " + std::to_string(k) + ": " + fr.summary);
            } else if (!key_image && out.failed_frames == kMaxListedFrames + 1) {
                out.failures.push_back("fails: more frames (the report's frame strip lists all)");
            }
            // every failing frame keeps its actual image (NAME.frame-K.actual.png)
            if (fr.actual_png.empty()) fr.actual_png = png_of();
            if (fr.keyframe) out.keyframe_pngs[k] = fr.actual_png;
        }
        out.frames.push_back(std::move(fr));
    });
    out.actual.count = count;
    for (const std::int64_t k : c.frames->beyond(count)) {
        out.failures.push_back("fails: frame " + std::to_string(k) + " is beyond the animation's " +
                               std::to_string(count) + " frames");
    }
    if (stored && stored->count != count) {
        out.failures.insert(out.failures.begin(), "fails: " + std::to_string(count) +
                                                      " frames, the baseline has " +
                                                      std::to_string(stored->count));
    }
    if (stored) {
        // a stored hash of a checked frame the animation no longer has
        for (const auto& [k, hash] : stored->hashes) {
            if (c.frames->contains(k) && k > count) {
                out.failures.push_back("fails: frame " + std::to_string(k) +
                                       " has a stored hash but the animation ends at frame " +
                                       std::to_string(count));
                break;
            }
        }
    }
    return out;
}

}  // namespace phasespace::golden

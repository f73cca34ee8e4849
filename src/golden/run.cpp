// The golden-image run: cases -> images -> verdicts, baselines and reports.
#include "golden/run.h"

#include <fnmatch.h>

#include <algorithm>
#include <map>
#include <optional>

#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <iterator>
#include <ostream>
#include <sstream>
#include <thread>

#include "compare/diff_image.h"
#include "core/bounded_read.h"
#include "core/format.h"
#include "golden/baselines.h"
#include "golden/frames_case.h"
#include "golden/report.h"
#include "io/atomic_file.h"
#include "io/gif_read.h"
#include "io/png.h"

namespace phasespace::golden {
namespace {

namespace fs = std::filesystem;

std::vector<std::byte> read_bytes(const fs::path& path) { return io::read_png_bytes(path); }

std::string percent(double ratio) {
    std::ostringstream s;
    s.precision(4);
    s << 100 * ratio << "%";
    return s.str();
}

Metrics metrics_of(const compare::CompareResult& r) {
    Metrics m;
    m.width = r.actual_width, m.height = r.actual_height;
    m.baseline_width = r.expected_width, m.baseline_height = r.expected_height;
    m.identical = r.identical;
    m.compared_pixels = r.compared_pixels, m.ignored_pixels = r.ignored_pixels;
    m.diff_pixels = r.diff_pixels, m.aa_pixels = r.aa_pixels;
    m.diff_ratio = r.diff_ratio, m.rms = r.rms, m.psnr = r.psnr;
    if (r.similarity_computed) m.ssim = r.ssim, m.box_ssim = r.box_ssim;
    m.delta_e_max = r.delta_e_max, m.delta_e_pixels = r.delta_e_pixels;
    m.clusters = r.clusters.count;
    m.largest = r.clusters.largest;
    return m;
}

/// Fails a case that has no image to compare: `prefix` ("no image", "no frames") and the
/// error's first line as its summary, the whole error in its details.
void no_image(CaseResult& res, const std::string& prefix, const std::exception& e) {
    res.status = Status::failed;
    res.failure = Failure::no_image;
    const std::string what = e.what();
    res.summary = prefix + ": " + what.substr(0, what.find('\n'));
    res.details.push_back(what);
}

std::string seconds_text(double s) {
    std::ostringstream t;
    t.precision(s < 10 ? 2 : 3);
    t << s << " s";
    return t.str();
}

/// A command case's image made ahead on another thread (RunParams::jobs), with its baseline's
/// bytes and pixels when they could be read there.
struct MadeAhead {
    MadeImage made;
    fs::path baseline;  ///< the file read (empty: none read)
    std::vector<std::byte> baseline_png;
    std::optional<io::Image> baseline_pixels;  ///< decode_png(baseline_png), when it decodes
};

/// Compares and fills the verdict part of `res`; returns whether the tolerance passed.
/// `decoded`: the baseline's pixels when they were decoded already.
bool compare_with_baseline(const Case& c, const std::vector<std::byte>& baseline_png,
                           const io::Image& actual, CaseResult& res,
                           std::optional<io::Image> decoded) {
    io::Image expected;
    try {
        expected =
            decoded ? std::move(*decoded) : io::decode_png(baseline_png, res.baseline.string());
    } catch (const Error& e) {
        res.failure = Failure::mismatch;
        res.summary = "the baseline is not a readable PNG";
        res.details.push_back(e.what());
        return false;
    }
    compare::CompareParams params = compare_params(c.tolerance);
    params.similarity = false;  // unless the tolerance bounds it: added below for a failure
    if (!c.tolerance.mask.empty()) {
        try {
            params.mask = io::read_png(c.tolerance.mask);
        } catch (const Error& e) {
            res.failure = Failure::no_image;
            res.summary = "the mask cannot be read";
            res.details.push_back(e.what());
            return false;
        }
    }
    compare::CompareResult r;
    bool size_mismatch = false;
    try {
        r = compare::compare_images(expected, actual, params);
    } catch (const compare::SizeMismatch& e) {
        size_mismatch = true;
        res.details.push_back(e.what());
        params.size_policy =
            compare::SizePolicy::pad;  // for the diff image only; the verdict stays
        params.mask.reset();
        r = compare::compare_images(std::move(expected), actual, params);
    }
    for (const std::string& n : r.notes) res.details.push_back("note: " + n);
    const bool pass = r.pass && !size_mismatch;
    if (!pass) compare::add_similarity(r, params);  // the report of a failure shows them
    res.metrics = metrics_of(r);
    if (!pass) {
        res.diff_png =
            io::encode_png(compare::make_diff_image(r.expected, r.actual, r.classes, {}));
    }
    if (size_mismatch) {
        res.failure = Failure::size_mismatch;
        res.summary = "size " + std::to_string(r.actual_width) + "x" +
                      std::to_string(r.actual_height) + ", baseline " +
                      std::to_string(r.expected_width) + "x" + std::to_string(r.expected_height);
    } else if (!pass) {
        res.failure = Failure::mismatch;
        res.summary = std::to_string(r.diff_pixels) + " differing pixels (" +
                      percent(r.diff_ratio) + "), " + std::to_string(r.aa_pixels) + " anti-aliased";
        for (const std::string& f : r.failures)
            res.details.insert(res.details.begin(), "fails: " + f);
    } else if (r.identical) {
        res.summary = "identical pixels (different PNG bytes)";
    } else {
        res.summary = "within tolerance: " + std::to_string(r.diff_pixels) + " differing pixels (" +
                      percent(r.diff_ratio) + "), " + std::to_string(r.aa_pixels) + " anti-aliased";
    }
    return pass;
}

/// An animation case against its GIF baseline: frame counts, delays and every frame with the
/// case's tolerance; `res` gets the worst frame's metrics and PNGs (expected, actual, diff).
bool compare_animation_with_baseline(const Case& c, const std::vector<std::byte>& baseline_gif,
                                     const io::GifAnimation& actual, CaseResult& res) {
    io::GifAnimation expected;
    try {
        expected = io::decode_gif(baseline_gif, res.baseline.string());
    } catch (const Error& e) {
        res.failure = Failure::mismatch;
        res.summary = "the baseline is not a readable GIF";
        res.details.push_back(e.what());
        return false;
    }
    if (expected.width != actual.width || expected.height != actual.height) {
        res.failure = Failure::size_mismatch;
        res.summary = "size " + std::to_string(actual.width) + "x" + std::to_string(actual.height) +
                      ", baseline " + std::to_string(expected.width) + "x" +
                      std::to_string(expected.height);
        res.expected_png = io::encode_png(expected.frames.front());
        res.actual_png = io::encode_png(actual.frames.front());
        return false;
    }
    compare::CompareParams params = compare_params(c.tolerance);
    if (!c.tolerance.mask.empty()) params.mask = io::read_png(c.tolerance.mask);
    const std::size_t n = std::min(expected.frames.size(), actual.frames.size());
    std::vector<std::string> failures;
    if (expected.frames.size() != actual.frames.size()) {
        failures.push_back("fails: " + std::to_string(actual.frames.size()) + " frames, expected " +
                           std::to_string(expected.frames.size()));
    }
    std::optional<compare::CompareResult> worst;
    std::size_t worst_frame = 0, failed_frames = 0;
    for (std::size_t k = 0; k < n; ++k) {
        if (expected.delays[k] != actual.delays[k]) {
            failures.push_back("fails: frame " + std::to_string(k + 1) + ": delay " +
                               std::to_string(actual.delays[k]) + " cs, expected " +
                               std::to_string(expected.delays[k]));
        }
        compare::CompareResult r =
            compare::compare_images(expected.frames[k], actual.frames[k], params);
        if (!r.pass) {
            ++failed_frames;
            for (const std::string& f : r.failures) {
                failures.push_back("fails: frame " + std::to_string(k + 1) + ": " + f);
            }
        }
        if (!worst || r.diff_pixels > worst->diff_pixels) {
            worst_frame = k;
            worst = std::move(r);
        }
    }
    res.metrics = metrics_of(*worst);
    const bool pass = failures.empty();
    const std::string frames = std::to_string(actual.frames.size()) + " frames";
    if (pass) {
        res.summary = "within tolerance: " + frames + ", worst frame " +
                      std::to_string(worst_frame + 1) + ": " + std::to_string(worst->diff_pixels) +
                      " differing pixels";
        return true;
    }
    res.failure = Failure::mismatch;
    res.summary = std::to_string(failed_frames) + " of " + frames + " differ; worst frame " +
                  std::to_string(worst_frame + 1) + ": " + std::to_string(worst->diff_pixels) +
                  " differing pixels (" + percent(worst->diff_ratio) + ")";
    res.details.insert(res.details.begin(), failures.begin(), failures.end());
    res.expected_png = io::encode_png(worst->expected);
    res.actual_png = io::encode_png(worst->actual);
    res.diff_png = io::encode_png(
        compare::make_diff_image(worst->expected, worst->actual, worst->classes, {}));
    return false;
}

/// A frames case's files next to the report: when it failed, NAME.actual.frames.sha256 and each
/// kept frame's NAME.frame-K.actual.png (and .diff.png); stale ones of an earlier run go.
void keep_frames(const fs::path& report_dir, CaseResult& res) {
    const std::string& name = res.c->name;
    std::error_code ec;
    const std::string prefix = name + ".frame-";
    if (fs::is_directory(report_dir, ec)) {
        for (const auto& e : fs::directory_iterator(report_dir, ec)) {
            const std::string f = e.path().filename().string();
            if (f.starts_with(prefix) && (f.ends_with(".actual.png") || f.ends_with(".diff.png"))) {
                fs::remove(e.path(), ec);
            }
        }
    }
    const fs::path hashes = report_dir / (name + ".actual.frames.sha256");
    if (res.status != Status::failed || res.actual_frame_hashes.empty()) {
        fs::remove(hashes, ec);
        return;
    }
    fs::create_directories(report_dir, ec);
    io::AtomicFile h(hashes);
    h.write(res.actual_frame_hashes);
    h.commit();
    res.actual_file = hashes;
    for (const FrameResult& f : res.frames) {
        const std::string stem = prefix + std::to_string(f.index);
        if (!f.actual_png.empty())
            io::write_file_atomic(report_dir / (stem + ".actual.png"), f.actual_png);
        if (!f.diff_png.empty())
            io::write_file_atomic(report_dir / (stem + ".diff.png"), f.diff_png);
    }
}

}  // namespace

std::vector<const Case*> select_cases(const Manifest& m, const std::vector<std::string>& filters) {
    std::vector<const Case*> out;
    for (const Case& c : m.cases) {
        bool match = filters.empty();
        for (const std::string& f : filters) {
            const bool glob = f.find_first_of("*?[") != std::string::npos;
            match |= glob ? ::fnmatch(f.c_str(), c.name.c_str(), 0) == 0
                          : c.name.find(f) != std::string::npos;
        }
        if (match) out.push_back(&c);
    }
    if (out.empty()) {
        std::string all;
        for (const std::string& f : filters) all += (all.empty() ? "" : " ") + f;
        throw InvalidInput("--filter " + all + " matches none of the " +
                           std::to_string(m.cases.size()) + " cases of " + m.path.string());
    }
    return out;
}

RunSummary run_golden(const Manifest& m, const RunParams& params, const ImageMaker& make,
                      std::ostream& console) {
    // what this run read and claimed is forgotten when it returns (a caller may run again)
    const RunScope scope;
    std::vector<const Case*> cases = select_cases(m, params.filters);
    if (params.shard_count > 1) {
        // round robin over the selected cases in manifest order: shard I of N takes the cases
        // whose position p (0-based) has p mod N = I - 1
        std::vector<const Case*> share;
        for (std::size_t p = 0; p < cases.size(); ++p) {
            if (int(p % std::size_t(params.shard_count)) == params.shard_index - 1) {
                share.push_back(cases[p]);
            }
        }
        cases = std::move(share);
    }
    const auto check_stop = [&](const std::string& what) { params.stop.throw_if_requested(what); };
    const bool sets = !m.baselines.empty();
    std::vector<std::string> chain = baseline_set_chain(params.fingerprint);
    if (!params.baseline_set.empty()) {
        std::erase(chain, params.baseline_set);
        chain.insert(chain.begin(), params.baseline_set);
    }
    // the fingerprints (and hashes) of each set, read when first needed; without sets, one file
    std::map<std::string, Fingerprints> fingerprints_by_set;
    std::map<std::string, Hashes> hashes_by_set;
    const auto fingerprint_file = [&](const std::string& set) {
        return sets ? m.baselines / set / "fingerprint.toml" : m.fingerprint;
    };
    const auto fingerprints_of = [&](const std::string& set) -> Fingerprints& {
        auto it = fingerprints_by_set.find(set);
        if (it == fingerprints_by_set.end()) {
            it = fingerprints_by_set.emplace(set, read_fingerprints(fingerprint_file(set))).first;
        }
        return it->second;
    };
    /// Where a case's baseline is read from and where a new one goes.
    const auto locate = [&](const Case& c, CaseResult& res) {
        if (!sets) {
            res.baseline = c.baseline;
            return;
        }
        const BaselineLookup b =
            find_baseline(m.baselines, chain, c.baseline_file, c.name, hashes_by_set);
        res.baseline = b.image, res.baseline_set = b.set, res.baseline_fallback = b.fallback;
        res.hash_baseline = b.hash.has_value();
    };
    const auto write_target = [&](const Case& c) {
        return sets ? m.baselines / chain.front() / c.baseline_file : c.baseline;
    };
    // a baseline just written at `target`: its fingerprint recorded, the result pointed at it
    const auto wrote_baseline = [&](const Case& c, const fs::path& target, Status status,
                                    CaseResult& res) {
        const std::string set = sets ? chain.front() : "";
        Fingerprints& f = fingerprints_of(set);
        f[c.name] = params.fingerprint;
        write_fingerprints(fingerprint_file(set), f);
        res.baseline = target, res.baseline_set = set, res.baseline_fallback = false;
        res.status = status;
    };
    // CI set: a missing baseline fails instead of being written; --update all|changed still
    // rewrites the existing ones
    const bool may_create = params.update != UpdateMode::none && !params.ci;
    if (params.update != UpdateMode::none) {
        // before any work: no baseline may replace the manifest, the fingerprint file, a scene
        // or a file a command names (two cases may share a baseline: two ways to one image)
        for (const Case* c : cases) {
            if (c->kind == CaseKind::scene) note_input(c->scene);
            for (const std::string& a : c->argv) {
                std::error_code ec;
                const fs::path arg = fs::path(a).is_absolute() ? fs::path(a) : m.dir / a;
                if (a.find('{') == std::string::npos && fs::is_regular_file(arg, ec)) {
                    note_input(arg);
                }
            }
        }
        for (const Case* c : cases) io::refuse_input(write_target(*c), c->where + ": baseline");
    }
    // a frames case: its frames against the hash file and keyframe images (frames_case.h)
    const auto frames_attempt = [&](const Case& c) -> CaseResult {
        CaseResult res;
        res.c = &c;
        locate(c, res);
        std::optional<FrameHashes> stored;
        std::optional<FramesCheck> check;
        try {
            stored = read_frame_hashes(res.baseline);
        } catch (const Error& e) {
            res.details.push_back(e.what());  // unreadable: as a missing baseline, rewritable
        }
        try {
            if (!params.make_frames) throw Error("no frame maker: frames cases need one");
            compare::CompareParams cp = compare_params(c.tolerance);
            cp.similarity = false;  // a keyframe's verdict needs SSIM only under min_ssim
            if (!c.tolerance.mask.empty()) cp.mask = io::read_png(c.tolerance.mask);
            check = check_frames(c, stored, res.baseline.parent_path(), cp, params.make_frames);
        } catch (const Interrupted&) {
            throw;
        } catch (const std::exception& e) {
            no_image(res, "no frames", e);
            return res;
        }
        check_stop("the report was not written");
        Fingerprints& stored_fingerprints = fingerprints_of(sets ? res.baseline_set : "");
        const auto fp = stored_fingerprints.find(c.name);
        res.fingerprint_stored = fp != stored_fingerprints.end();
        const Fingerprint stored_fp = res.fingerprint_stored ? fp->second : Fingerprint{};
        res.frames = std::move(check->frames);
        res.frame_count = check->actual.count;
        res.actual_frame_hashes = frame_hashes_text(check->actual);
        const std::size_t checked = res.frames.size();
        const std::string of = std::to_string(checked) + " checked frame" +
                               (checked == 1 ? "" : "s") + " of " +
                               std::to_string(check->actual.count);
        // writes the hash file and the keyframes in `keyframes` (all: every keyframe), each
        // atomically, committed together, with the fingerprint
        const auto write_frames = [&](Status status, const std::vector<std::int64_t>& keyframes) {
            const fs::path target = write_target(c);
            std::error_code ec;
            if (sets) fs::create_directories(target.parent_path(), ec);
            std::vector<std::pair<std::int64_t, std::span<const std::byte>>> pngs;
            for (const std::int64_t k : keyframes) pngs.emplace_back(k, check->keyframe_png(k));
            (void)write_frames_baseline(c, target, res.actual_frame_hashes, pngs);
            wrote_baseline(c, target, status, res);
        };
        const bool pass = check->pass();
        // each checked frame's hash was compared once, by check_frames
        const bool same_hashes = stored && stored->count == check->actual.count &&
                                 std::all_of(res.frames.begin(), res.frames.end(),
                                             [](const FrameResult& f) { return f.hash_matches; });
        // the keyframes whose image baseline is missing or whose frame changed
        std::vector<std::int64_t> changed_keyframes = check->missing_keyframes;
        for (const FrameResult& f : res.frames) {
            if (f.keyframe && !f.hash_matches) changed_keyframes.push_back(f.index);
        }
        std::sort(changed_keyframes.begin(), changed_keyframes.end());
        changed_keyframes.erase(std::unique(changed_keyframes.begin(), changed_keyframes.end()),
                                changed_keyframes.end());
        if (!stored && !check->failures.empty()) {
            // a selection naming frames the animation lacks: nothing is written
            res.status = Status::failed;
            res.failure = Failure::mismatch;
            res.summary = check->failures.front().substr(7);
            res.details = check->failures;
        } else if (!stored) {
            if (may_create) {
                write_frames(Status::written, c.keyframes);
                res.summary = "baseline written (it was missing): " + of;
            } else {
                res.status = Status::failed;
                res.failure = Failure::missing_baseline;
                res.summary = "baseline " + res.baseline.string() + " is missing";
                res.details.push_back(params.ci && params.update != UpdateMode::none
                                          ? "not written: the environment variable CI is set, "
                                            "so missing baselines fail (run without CI to "
                                            "create them)"
                                          : "run with --update missing to write it from these "
                                            "frames");
            }
        } else if (pass && same_hashes && check->missing_keyframes.empty()) {
            res.summary = "pixel hashes match: " + of;
        } else if (pass && !same_hashes && params.update != UpdateMode::all &&
                   check->missing_keyframes.empty()) {
            res.summary = "within tolerance: " + of;
        } else if (pass && same_hashes && !params.ci && params.update != UpdateMode::none) {
            write_frames(Status::written, check->missing_keyframes);
            res.summary = "keyframe images written (they were missing): " + of;
        } else {
            const bool rewrite =
                params.update == UpdateMode::all || (params.update == UpdateMode::changed && !pass);
            std::string why;
            if (!pass) {
                why = std::to_string(check->failed_frames) + " of " + of + " differ";
                for (const FrameResult& f : res.frames) {
                    if (!f.passed) {
                        why += "; first frame " + std::to_string(f.index) + ": " + f.summary;
                        break;
                    }
                }
                if (check->failed_frames == 0 && !check->failures.empty()) {
                    why = check->failures.front().substr(7);
                }
            } else if (!check->missing_keyframes.empty()) {
                why = "keyframe " + std::to_string(check->missing_keyframes.front()) +
                      " has no image baseline";
            } else {
                why = "within tolerance: " + of;
            }
            if (rewrite) {
                write_frames(Status::updated, changed_keyframes);
                res.summary = "baseline rewritten (was: " + why + ")";
            } else {
                res.status = Status::failed;
                res.failure = check->missing_keyframes.empty() || !pass ? Failure::mismatch
                                                                        : Failure::missing_baseline;
                res.summary = why;
                res.details.insert(res.details.end(), check->failures.begin(),
                                   check->failures.end());
                for (const std::int64_t k : check->missing_keyframes) {
                    res.details.push_back(
                        "keyframe " + std::to_string(k) + ": no image " +
                        (res.baseline.parent_path() / c.keyframe_file(k).filename()).string());
                }
                // a keyframe that changed keeps its actual image (golden approve writes it)
                for (FrameResult& f : res.frames) {
                    if (std::binary_search(changed_keyframes.begin(), changed_keyframes.end(),
                                           f.index) &&
                        f.actual_png.empty()) {
                        f.actual_png = check->keyframe_png(f.index);
                    }
                }
            }
        }
        // the report shows the first failing frame (else the first keyframe) in the viewer; a
        // passed case has no section in it
        for (const FrameResult& f : res.frames) {
            if (res.status == Status::passed) break;
            if (!f.passed || (res.status != Status::failed && f.keyframe)) {
                res.expected_png = f.expected_png;
                res.actual_png = f.actual_png.empty() && f.keyframe ? check->keyframe_png(f.index)
                                                                    : f.actual_png;
                res.diff_png = f.diff_png;
                break;
            }
        }
        if (res.status == Status::failed && res.fingerprint_stored) {
            res.fingerprint_changes = fingerprint_differences(stored_fp, params.fingerprint);
        }
        return res;
    };
    // --jobs N > 1: the images of the next N command cases are made ahead on other threads
    // (their commands run, their PNGs decoded; when the run writes no baseline, their PNG
    // baselines read and decoded too) while this thread judges one case after the other
    const std::size_t jobs = params.jobs > 0
                                 ? std::size_t(params.jobs)
                                 : std::size_t(std::max(1U, std::thread::hardware_concurrency()));
    std::vector<std::future<MadeAhead>> ahead(cases.size());
    std::size_t launched = 0;
    const auto make_ahead = [&](std::size_t position) {
        for (launched = std::max(launched, position + 1);
             jobs > 1 && launched < std::min(cases.size(), position + 1 + jobs); ++launched) {
            const Case& next = *cases[launched];
            if (next.kind != CaseKind::command || next.frames_case()) continue;
            fs::path baseline;  // located here: find_baseline reads hash files into hashes_by_set
            if (params.update == UpdateMode::none && !next.animation()) {
                CaseResult where;
                locate(next, where);
                baseline = where.baseline;
            }
            ahead[launched] = std::async(std::launch::async, [&make, &next, baseline] {
                MadeAhead out;
                out.made = make(next);
                std::error_code ec;
                if (baseline.empty() || !fs::is_regular_file(baseline, ec)) return out;
                try {
                    out.baseline_png = read_bytes(baseline);
                    out.baseline = baseline;
                    if (out.baseline_png != out.made.bytes) {
                        out.baseline_pixels = io::decode_png(out.baseline_png, baseline.string());
                    }
                } catch (const std::exception&) {
                    // read again on the run's thread, which reports what is wrong with it
                    out.baseline.clear(), out.baseline_png.clear(), out.baseline_pixels.reset();
                }
                return out;
            });
        }
    };
    RunSummary summary;
    for (std::size_t position = 0; position < cases.size(); ++position) {
        const Case& c = *cases[position];
        check_stop("the report was not written");
        make_ahead(position);
        const auto start = std::chrono::steady_clock::now();
        // the first attempt's image when it was made ahead (a retry makes its own)
        std::future<MadeAhead>& made_ahead = ahead[position];
        std::optional<MadeAhead> first;  // what was made ahead, taken by the first attempt
        // one attempt: the image made and judged; a failed attempt writes nothing
        const auto attempt = [&]() -> CaseResult {
            if (c.frames_case()) return frames_attempt(c);
            CaseResult res;
            res.c = &c;
            std::vector<std::byte> actual_png;
            io::Image actual;
            io::GifAnimation animation;  // an animation case's frames
            bool have_image = false;
            try {
                if (c.animation() && (c.kind != CaseKind::command || c.store != Store::image)) {
                    throw Error(c.kind != CaseKind::command
                                    ? "a GIF baseline needs a command case (its command writes "
                                      "the GIF at {out})"
                                    : "a GIF baseline is stored as an image (store = \"image\")");
                }
                first.reset();  // a retry makes its own image
                if (made_ahead.valid()) first = made_ahead.get();
                MadeImage made = first ? std::move(first->made) : make(c);
                actual_png = std::move(made.bytes);
                if (c.animation()) {
                    animation = io::decode_gif(actual_png, c.name + "'s GIF");
                    actual = animation.frames.front();
                } else if (made.pixels) {
                    actual = std::move(*made.pixels);
                } else {
                    actual = io::decode_png(actual_png, c.name + "'s image");
                }
                have_image = true;
            } catch (const Interrupted&) {
                throw;
            } catch (const std::exception& e) {
                no_image(res, "no image", e);
            }
            check_stop("the report was not written");
            locate(c, res);
            Fingerprints* stored_fingerprints = &fingerprints_of(sets ? res.baseline_set : "");
            const auto fp = stored_fingerprints->find(c.name);
            res.fingerprint_stored = fp != stored_fingerprints->end();
            const Fingerprint stored_fp = res.fingerprint_stored ? fp->second : Fingerprint{};
            const auto write_baseline = [&](Status status) {
                // the baseline was read to be compared: replacing it is the point of --update
                const fs::path target = write_target(c);
                std::error_code ec;
                if (sets) fs::create_directories(target.parent_path(), ec);
                if (c.store != Store::hash) {
                    io::write_file_atomic(target, actual_png, io::InputReplace::allowed);
                }
                if (sets) {
                    // the set's hash follows the new image (or goes when only the PNG is kept)
                    Hashes& hashes = hashes_by_set[chain.front()];
                    const bool had = hashes.erase(c.name) > 0;
                    if (c.store != Store::image) hashes[c.name] = pixel_sha256(actual);
                    if (had || c.store != Store::image) {
                        write_hashes(m.baselines / chain.front() / "hashes.toml", hashes);
                    }
                }
                wrote_baseline(c, target, status, res);
                if (status == Status::written) res.expected_png = actual_png;
            };
            if (have_image) {
                std::optional<std::vector<std::byte>> baseline;
                std::error_code ec;
                if (fs::is_regular_file(res.baseline, ec)) {
                    try {
                        if (first && !first->baseline.empty() && first->baseline == res.baseline) {
                            baseline = std::move(first->baseline_png);
                        } else {
                            baseline = c.animation() ? io::read_gif_bytes(res.baseline)
                                                     : read_bytes(res.baseline);
                            if (first) first->baseline.clear();  // its pixels are not these
                        }
                    } catch (const Error& e) {
                        res.details.push_back(e.what());
                        baseline = std::vector<std::byte>{};
                    }
                }
                const std::optional<std::string> hash =
                    res.hash_baseline ? std::optional(hashes_by_set[res.baseline_set][c.name])
                                      : std::nullopt;
                const bool hash_matches = hash && *hash == pixel_sha256(actual);
                if (hash_matches || (baseline && *baseline == actual_png)) {
                    res.summary = hash_matches ? "pixel hash matches" : "identical bytes";
                    res.metrics = Metrics{};
                    res.metrics->width = res.metrics->baseline_width = actual.width();
                    res.metrics->height = res.metrics->baseline_height = actual.height();
                    res.metrics->identical = true;
                    res.metrics->compared_pixels =
                        static_cast<long long>(actual.width()) * actual.height();
                } else if (hash && !baseline) {
                    // a hash alone: nothing to compare with a tolerance
                    const bool rewrite =
                        params.update == UpdateMode::all || params.update == UpdateMode::changed;
                    res.summary =
                        "pixel hash differs from the baseline's (no image baseline to compare)";
                    if (rewrite) {
                        const std::string was = res.summary;
                        write_baseline(Status::updated);
                        res.summary = "baseline rewritten (was: " + was + ")";
                        res.actual_png = actual_png;
                    } else {
                        res.status = Status::failed;
                        res.failure = Failure::mismatch;
                        res.details.push_back("hash " + *hash + ", image " + pixel_sha256(actual));
                    }
                } else if (!baseline) {
                    if (may_create) {
                        write_baseline(Status::written);
                        res.summary = "baseline written (it was missing)";
                    } else {
                        res.status = Status::failed;
                        res.failure = Failure::missing_baseline;
                        res.summary = "baseline " + res.baseline.string() + " is missing";
                        res.details.push_back(
                            params.ci && params.update != UpdateMode::none
                                ? "not written: the environment variable CI is set, so missing "
                                  "baselines fail (run without CI to create them)"
                                : "run with --update missing to write it from this image");
                    }
                } else {
                    const bool pass =
                        c.animation()
                            ? compare_animation_with_baseline(c, *baseline, animation, res)
                            : compare_with_baseline(c, *baseline, actual, res,
                                                    first && !first->baseline.empty()
                                                        ? std::move(first->baseline_pixels)
                                                        : std::nullopt);
                    const bool rewrite = params.update == UpdateMode::all ||
                                         (params.update == UpdateMode::changed && !pass &&
                                          res.failure != Failure::no_image);
                    if (rewrite) {
                        res.expected_png = *baseline;  // shown as the old baseline
                        res.actual_png = actual_png;
                        const std::string was = res.summary;
                        write_baseline(Status::updated);
                        res.summary = "baseline rewritten (was: " + was + ")";
                        res.failure = Failure::none;
                    } else if (!pass) {
                        res.status = Status::failed;
                        if (!c.animation()) res.expected_png = *baseline;
                    }
                }
                if (res.status == Status::failed && c.animation()) {
                    res.actual_animation = actual_png;  // the PNGs shown are the worst frame's
                } else if (res.status == Status::failed) {
                    res.actual_png = actual_png;
                }
            }
            if (res.status == Status::failed && res.failure != Failure::missing_baseline &&
                res.failure != Failure::no_image && res.fingerprint_stored) {
                res.fingerprint_changes = fingerprint_differences(stored_fp, params.fingerprint);
            }
            return res;
        };
        CaseResult res = attempt();
        // a command case that fails runs again, up to `retries` times; passing then is flaky
        while (res.status == Status::failed && res.attempts <= c.retries) {
            check_stop("the report was not written");
            std::vector<std::string> failures = std::move(res.flaky_failures);
            failures.push_back("attempt " + std::to_string(res.attempts) + ": " + res.summary);
            const int attempts = res.attempts + 1;
            res = attempt();
            res.attempts = attempts;
            res.flaky_failures = std::move(failures);
        }
        res.flaky = res.status != Status::failed && res.attempts > 1;
        res.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        // Failed cases keep their actual image and diff next to the report; others lose stale ones.
        if (!params.report_dir.empty() && c.frames_case()) {
            keep_frames(params.report_dir, res);
        } else if (!params.report_dir.empty()) {
            const fs::path actual_file =
                params.report_dir / (c.name + (c.animation() ? ".actual.gif" : ".actual.png"));
            const fs::path diff_file = params.report_dir / (c.name + ".diff.png");
            const std::vector<std::byte>& kept =
                c.animation() ? res.actual_animation : res.actual_png;
            if (res.status == Status::failed && !kept.empty()) {
                io::write_file_atomic(actual_file, kept);
                res.actual_file = actual_file;
            } else {
                std::error_code ec;
                fs::remove(actual_file, ec);
            }
            if (res.status == Status::failed && !res.diff_png.empty()) {
                io::write_file_atomic(diff_file, res.diff_png);
                res.diff_file = diff_file;
            } else {
                std::error_code ec;
                fs::remove(diff_file, ec);
            }
        }
        switch (res.status) {
            case Status::passed:
                ++summary.passed;
                break;
            case Status::failed:
                ++summary.failed;
                break;
            case Status::written:
                ++summary.written;
                break;
            case Status::updated:
                ++summary.updated;
                break;
        }
        static constexpr const char* kLabels[] = {"PASS   ", "FAIL   ", "WROTE  ", "UPDATED"};
        console << kLabels[static_cast<int>(res.status)] << " " << c.name << ": " << res.summary
                << " (" << seconds_text(res.seconds) << ")";
        if (sets) {
            console << " [baselines " << res.baseline_set
                    << (res.baseline_fallback ? ", a fallback of " + chain.front() : "") << "]";
        }
        if (!res.fingerprint_changes.empty()) {
            console << " [rendering environment differs from the baseline's: ";
            for (std::size_t i = 0; i < res.fingerprint_changes.size(); ++i) {
                console << (i ? "; " : "") << res.fingerprint_changes[i];
            }
            console << "]";
        }
        if (res.attempts > 1) {
            console << (res.flaky ? " [flaky: passed on attempt " : " [failed all ")
                    << (res.flaky
                            ? std::to_string(res.attempts) + " of " + std::to_string(c.retries + 1)
                            : std::to_string(res.attempts) + " attempts")
                    << "]";
        }
        summary.flaky += res.flaky;
        console << "\n";
        if (res.status == Status::failed) {
            for (const std::string& d : res.details) {
                std::string indented = d;
                for (std::size_t at = indented.find('\n'); at != std::string::npos;
                     at = indented.find('\n', at + 9)) {
                    indented.replace(at, 1, "\n        ");
                }
                console << "        " << indented << "\n";
            }
            if (!res.actual_file.empty())
                console << "        actual " << res.actual_file.string() << "\n";
            if (!res.diff_file.empty())
                console << "        diff   " << res.diff_file.string() << "\n";
        }
        console << std::flush;
        summary.results.push_back(std::move(res));
    }
    check_stop("the report was not written");
    if (!params.report_dir.empty()) {
        summary.html = params.report_dir / "report.html";
        summary.junit = params.report_dir / "junit.xml";
        summary.json = params.report_dir / "report.json";
        const std::string html = html_report(m, params, summary);
        const std::string junit = junit_report(m, params, summary);
        const std::string json = json_report(m, params, summary);
        io::AtomicFile h(summary.html);
        h.write(html);
        io::AtomicFile j(summary.junit);
        j.write(junit);
        io::AtomicFile js(summary.json);
        js.write(json);
        h.commit();
        j.commit();
        js.commit();
    }
    console << "golden: " << summary.passed << " passed, " << summary.failed << " failed, "
            << summary.written << " written, " << summary.updated << " updated of "
            << summary.results.size() << " cases";
    if (summary.flaky) console << " (" << summary.flaky << " flaky)";
    if (params.shard_count > 1) {
        console << " in shard " << params.shard_index << "/" << params.shard_count;
    }
    if (!summary.html.empty()) console << "; report " << summary.html.string();
    console << "\n" << std::flush;
    return summary;
}

}  // namespace phasespace::golden

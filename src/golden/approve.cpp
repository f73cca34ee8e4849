#include "golden/approve.h"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>

#include "core/bounded_read.h"
#include "core/error.h"
#include "golden/baselines.h"
#include "golden/fingerprint.h"
#include "golden/frames_case.h"
#include "io/atomic_file.h"
#include "io/gif_read.h"
#include "io/png.h"

namespace phasespace::golden {

namespace fs = std::filesystem;

namespace {

struct Planned {
    const Case* c = nullptr;
    std::vector<std::byte> png;
    io::Image image;
    fs::path target;  ///< the baseline PNG (a frames case: its hash file)
    /// A frames case: the hash file's text and the kept keyframe images (index -> PNG bytes).
    std::string frame_hashes;
    std::map<std::int64_t, std::vector<std::byte>> keyframes;
};

nlohmann::json read_report(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        throw Error(file.string() + ": no report.json (run golden run --report " +
                        file.parent_path().string() + " first)",
                    exit_code::unreadable);
    }
    try {
        BoundedRead how;
        how.what = "golden report";
        how.cap = std::size_t{1} << 30;  // the report's HTML fragments inline the images
        nlohmann::json j = nlohmann::json::parse(read_bounded(file, how));
        if (j.is_object() && j.contains("cases") && j["cases"].is_array() &&
            j.contains("manifest") && j["manifest"].is_string()) {
            return j;
        }
    } catch (const nlohmann::json::exception& e) {
        throw Error(file.string() + ": not a golden report.json: " + e.what(),
                    exit_code::unreadable);
    }
    throw Error(file.string() + ": not a golden report.json", exit_code::unreadable);
}

Fingerprint fingerprint_of(const nlohmann::json& j) {
    Fingerprint f;
    if (!j.is_object()) return f;
    f.phasespace = j.value("phasespace", "");
    f.backend = j.value("backend", "");
    f.gl_renderer = j.value("gl_renderer", "");
    f.gl_version = j.value("gl_version", "");
    f.glsl = j.value("glsl", "");
    return f;
}

/// True when `file` exists and was modified after `report` was written, or in the same tick
/// of the file system's clock (which advances in steps of milliseconds: a baseline approved
/// right after its run has the report's time, and a second approval must still be refused).
bool newer_than(const fs::path& file, fs::file_time_type report) {
    std::error_code ec;
    const fs::file_time_type t = fs::last_write_time(file, ec);
    return !ec && t >= report;
}

}  // namespace

fs::path report_manifest(const fs::path& report_dir) {
    const nlohmann::json report = read_report(report_dir / "report.json");
    if (report.contains("manifest_absolute") && report["manifest_absolute"].is_string()) {
        return report["manifest_absolute"].get<std::string>();
    }
    return report["manifest"].get<std::string>();
}

std::vector<Approved> approve_baselines(const Manifest& m, const ApproveParams& p) {
    const RunScope scope;
    const fs::path report_file = p.report_dir / "report.json";
    const nlohmann::json report = read_report(report_file);
    const fs::file_time_type report_time = fs::last_write_time(report_file);
    std::error_code ec;
    const fs::path made_from =
        report.contains("manifest_absolute") && report["manifest_absolute"].is_string()
            ? report["manifest_absolute"].get<std::string>()
            : report["manifest"].get<std::string>();
    if (!fs::equivalent(made_from, m.path, ec)) {
        throw InvalidInput(report_file.string() + ": the report was made from " +
                           made_from.string() + ", not " + m.path.string());
    }
    std::map<std::string, const nlohmann::json*> in_report;
    for (const nlohmann::json& c : report["cases"]) {
        if (c.is_object() && c.contains("name") && c["name"].is_string()) {
            in_report[c["name"].get<std::string>()] = &c;
        }
    }
    std::vector<std::string> names = p.cases;
    if (p.all_failed) {
        names.clear();
        for (const nlohmann::json& c : report["cases"]) {
            const bool failed = c.is_object() && c.value("status", "") == "failed";
            const bool kept =
                failed && c.contains("kept") && c["kept"].is_array() && !c["kept"].empty();
            if (kept) names.push_back(c.value("name", ""));
        }
    }
    if (names.empty()) {
        throw InvalidInput(p.all_failed
                               ? report_file.string() + ": no failed case to approve"
                               : std::string("golden approve: name a case or --all-failed"));
    }
    const bool sets = !m.baselines.empty();
    std::string set;
    if (sets) {
        if (report.contains("baseline_write_set") && report["baseline_write_set"].is_string()) {
            set = report["baseline_write_set"].get<std::string>();
        }
        if (set.empty()) set = baseline_set_chain(fingerprint_of(report["fingerprint"])).front();
        if (set.find('/') != std::string::npos || set == "." || set == "..") {
            throw InvalidInput(report_file.string() + ": baseline_write_set '" + set +
                               "' is not a set name");
        }
    }
    // every case checked (and its image read) before anything is written; a baseline may never
    // be the manifest, a scene or a mask (the baselines themselves were read by the run: an
    // in-process run, `golden review`, has them as inputs, so io::refuse_input does not fit)
    std::vector<fs::path> protected_files = {m.path};
    for (const Case& c : m.cases) {
        if (c.kind == CaseKind::scene) protected_files.push_back(c.scene);
        if (!c.tolerance.mask.empty()) protected_files.push_back(c.tolerance.mask);
    }
    const auto refuse_protected = [&](const fs::path& target, const std::string& name) {
        for (const fs::path& input : protected_files) {
            std::error_code e;
            if (fs::equivalent(target, input, e)) {
                throw InvalidInput("golden approve: '" + name + "': its baseline " +
                                   target.string() + " is " + input.string() +
                                   ", an input of the manifest (refused)");
            }
        }
    };
    std::vector<Planned> plan;
    for (const std::string& name : names) {
        const auto r = in_report.find(name);
        if (r == in_report.end()) {
            throw InvalidInput("golden approve: '" + name + "' is not a case of " +
                               report_file.string());
        }
        const Case* c = nullptr;
        for (const Case& k : m.cases) {
            if (k.name == name) c = &k;
        }
        if (!c) {
            throw InvalidInput("golden approve: '" + name + "' is not a case of " +
                               m.path.string() + " (any more)");
        }
        const nlohmann::json& rc = *r->second;
        if (rc.value("status", "") != "failed") {
            throw InvalidInput("golden approve: '" + name + "' " + rc.value("status", "?") +
                               " in " + report_file.string() + ": nothing to approve");
        }
        if (c->frames_case()) {
            const fs::path actual = p.report_dir / (name + ".actual.frames.sha256");
            if (!fs::is_regular_file(actual, ec)) {
                throw InvalidInput("golden approve: '" + name + "' kept no frame hashes in " +
                                   p.report_dir.string() + " (" + rc.value("summary", "") + ")");
            }
            Planned planned;
            planned.c = c;
            BoundedRead how;
            how.what = "frame hash file";
            how.cap = std::size_t{64} << 20;
            planned.frame_hashes = read_bounded(actual, how);
            (void)parse_frame_hashes(planned.frame_hashes, actual);
            planned.target = sets ? m.baselines / set / c->baseline_file : c->baseline;
            for (const std::int64_t k : c->keyframes) {
                const fs::path kept =
                    p.report_dir / (name + ".frame-" + std::to_string(k) + ".actual.png");
                if (!fs::is_regular_file(kept, ec)) continue;  // unchanged keyframe
                planned.keyframes[k] = io::read_png_bytes(kept);
                (void)io::decode_png(planned.keyframes[k], kept.string());
                const fs::path target =
                    planned.target.parent_path() / c->keyframe_file(k).filename();
                if (newer_than(target, report_time)) {
                    throw InvalidInput("golden approve: '" + name + "': its keyframe " +
                                       target.string() +
                                       " changed after the report was written (run golden run "
                                       "again)");
                }
                refuse_protected(target, name);
            }
            if (newer_than(planned.target, report_time)) {
                throw InvalidInput("golden approve: '" + name + "': its baseline " +
                                   planned.target.string() +
                                   " changed after the report was written (run golden run again)");
            }
            refuse_protected(planned.target, name);
            plan.push_back(std::move(planned));
            continue;
        }
        const fs::path actual =
            p.report_dir / (name + (c->animation() ? ".actual.gif" : ".actual.png"));
        if (!fs::is_regular_file(actual, ec)) {
            throw InvalidInput("golden approve: '" + name + "' kept no actual image in " +
                               p.report_dir.string() + " (" + rc.value("summary", "") + ")");
        }
        Planned planned;
        planned.c = c;
        if (c->animation()) {
            planned.png = io::read_gif_bytes(actual);
            planned.image = io::decode_gif(planned.png, actual.string()).frames.front();
        } else {
            planned.png = io::read_png_bytes(actual);
            planned.image = io::decode_png(planned.png, actual.string());
        }
        planned.target = sets ? m.baselines / set / c->baseline_file : c->baseline;
        const fs::path hashes = sets ? m.baselines / set / "hashes.toml" : fs::path();
        if (newer_than(planned.target, report_time) ||
            (c->store != Store::image && sets && newer_than(hashes, report_time))) {
            throw InvalidInput("golden approve: '" + name + "': its baseline " +
                               planned.target.string() +
                               " changed after the report was written (run golden run again)");
        }
        refuse_protected(planned.target, name);
        plan.push_back(std::move(planned));
    }
    const Fingerprint fingerprint = fingerprint_of(report["fingerprint"]);
    const fs::path fingerprint_file = sets ? m.baselines / set / "fingerprint.toml" : m.fingerprint;
    Fingerprints fingerprints = read_fingerprints(fingerprint_file);
    const fs::path hash_file = sets ? m.baselines / set / "hashes.toml" : fs::path();
    Hashes hashes = sets ? read_hashes(hash_file) : Hashes{};
    bool hashes_changed = false;
    std::vector<Approved> out;
    for (const Planned& x : plan) {
        Approved a;
        a.name = x.c->name;
        if (sets) fs::create_directories(x.target.parent_path(), ec);
        if (x.c->frames_case()) {
            // the hash file and the changed keyframes, committed together
            std::vector<std::pair<std::int64_t, std::span<const std::byte>>> pngs;
            for (const auto& [k, png] : x.keyframes) pngs.emplace_back(k, png);
            a.written = write_frames_baseline(*x.c, x.target, x.frame_hashes, pngs);
            fingerprints[x.c->name] = fingerprint;
            a.written.push_back(fingerprint_file);
            out.push_back(std::move(a));
            continue;
        }
        if (x.c->store != Store::hash || !sets) {
            io::write_file_atomic(x.target, x.png, io::InputReplace::allowed);
            a.written.push_back(x.target);
        }
        if (sets) {
            const bool had = hashes.erase(x.c->name) > 0;
            if (x.c->store != Store::image) hashes[x.c->name] = pixel_sha256(x.image);
            if (had || x.c->store != Store::image) {
                hashes_changed = true;
                a.written.push_back(hash_file);
            }
        }
        fingerprints[x.c->name] = fingerprint;
        a.written.push_back(fingerprint_file);
        out.push_back(std::move(a));
    }
    if (hashes_changed) write_hashes(hash_file, hashes);
    write_fingerprints(fingerprint_file, fingerprints);
    return out;
}

}  // namespace phasespace::golden

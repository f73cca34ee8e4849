#include "golden/baselines.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "core/sha256.h"
#include "golden/manifest.h"
#include "golden/side_file.h"
#include "io/atomic_file.h"
#include "toml/include.h"
#include "toml/text.h"

namespace phasespace::golden {
namespace {

namespace fs = std::filesystem;

/// Lower case, every run of characters other than [a-z0-9.] one '-', no '-' at the ends.
std::string key_part(std::string_view text) {
    std::string out;
    for (const char ch : text) {
        const char c = char(std::tolower(static_cast<unsigned char>(ch)));
        if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.') {
            out += c;
        } else if (!out.empty() && out.back() != '-') {
            out += '-';
        }
    }
    while (!out.empty() && out.back() == '-') out.pop_back();
    return out;
}

}  // namespace

std::vector<std::string> baseline_set_chain(const Fingerprint& fp) {
    const bool gl = fp.backend == "osmesa" || fp.backend == "egl";
    if (!gl) return {"nogl", "default"};
    // the renderer's first word: "llvmpipe (LLVM 15.0.6, 256 bits)" -> llvmpipe
    std::string renderer = key_part(fp.gl_renderer.substr(0, fp.gl_renderer.find_first_of(" (")));
    if (renderer.empty()) renderer = "unknown";
    // the driver: "4.5 (Core Profile) Mesa 22.3.6" -> mesa-22.3.6; others: the whole version
    std::string driver;
    if (const std::size_t at = fp.gl_version.find("Mesa "); at != std::string::npos) {
        const std::string rest = fp.gl_version.substr(at + 5);
        driver = "mesa-" + key_part(rest.substr(0, rest.find(' ')));
    } else {
        driver = "gl-" + key_part(fp.gl_version);
    }
    return {renderer + "-" + driver + "-" + fp.backend, renderer + "-" + driver, renderer,
            "default"};
}

std::string pixel_sha256(const io::Image& image) {
    core::Sha256 h;
    std::uint8_t size[8];
    const auto w = std::uint32_t(image.width()), hgt = std::uint32_t(image.height());
    for (int i = 0; i < 4; ++i) {
        size[i] = std::uint8_t(w >> (24 - 8 * i)), size[4 + i] = std::uint8_t(hgt >> (24 - 8 * i));
    }
    h.update(size);
    h.update(image.bytes());
    return h.hex();
}

Hashes read_hashes(const fs::path& path) {
    const std::optional<toml::table> file = read_side_file(path);
    if (!file) return {};
    const toml::table& root = *file;
    Hashes out;
    const toml::node* hashes = root.get("hashes");
    if (!hashes) return out;
    if (!hashes->is_table()) {
        throw ManifestError(where(path, hashes->source()) + ": hashes: expected a table");
    }
    for (auto&& [name, node] : *hashes->as_table()) {
        const auto* s = node.as_string();
        const bool hex = s && s->get().size() == 64 &&
                         s->get().find_first_not_of("0123456789abcdef") == std::string::npos;
        if (!hex) {
            throw ManifestError(where(path, node.source()) + ": hashes." + std::string(name.str()) +
                                ": expected a SHA-256 as 64 lower-case hex digits");
        }
        out[std::string(name.str())] = s->get();
    }
    return out;
}

void write_hashes(const fs::path& path, const Hashes& hashes) {
    std::string text =
        "# SHA-256 of each baseline's decoded pixels (phasespace golden run, store = \"hash\").\n"
        "[hashes]\n";
    for (const auto& [name, hash] : hashes) {
        text += tomlio::toml_string(name) + " = " + tomlio::toml_string(hash) + "\n";
    }
    io::AtomicFile file(path, io::InputReplace::allowed);  // read at the start of the run
    file.write(text);
    file.commit();
}

BaselineLookup find_baseline(const fs::path& root, const std::vector<std::string>& chain,
                             const fs::path& file, const std::string& name,
                             std::map<std::string, Hashes>& hash_cache) {
    for (std::size_t i = 0; i < chain.size(); ++i) {
        const fs::path dir = root / chain[i];
        auto cached = hash_cache.find(chain[i]);
        if (cached == hash_cache.end()) {
            cached = hash_cache.emplace(chain[i], read_hashes(dir / "hashes.toml")).first;
        }
        BaselineLookup b;
        b.set = chain[i];
        b.fallback = i > 0;
        b.image = dir / file;
        std::error_code ec;
        b.has_image = fs::is_regular_file(b.image, ec);
        if (const auto h = cached->second.find(name); h != cached->second.end()) b.hash = h->second;
        if (b.has_image || b.hash) return b;
    }
    BaselineLookup none;
    none.set = chain.front();
    none.image = root / chain.front() / file;
    return none;
}

}  // namespace phasespace::golden

namespace phasespace::golden {

PruneResult prune_baselines(const Manifest& m, bool dry_run) {
    namespace fs = std::filesystem;
    if (m.baselines.empty()) {
        throw InvalidInput(m.path.string() +
                           ": no 'baselines' folder: prune works on baseline sets");
    }
    std::set<std::string> files, names;
    for (const Case& c : m.cases) {
        files.insert(c.baseline_file.string()), names.insert(c.name);
        for (const std::int64_t k : c.keyframes) files.insert(c.keyframe_file(k).string());
    }
    PruneResult result;
    std::error_code ec;
    if (!fs::is_directory(m.baselines, ec)) return result;
    std::vector<fs::path> sets;
    for (const fs::directory_entry& e : fs::directory_iterator(m.baselines)) {
        if (e.is_directory()) sets.push_back(e.path());
    }
    std::sort(sets.begin(), sets.end());
    const fs::path shown = m.baselines.lexically_relative(m.dir);
    for (const fs::path& set : sets) {
        const fs::path label = shown / set.filename();
        std::vector<fs::path> pngs;
        for (const fs::directory_entry& e : fs::recursive_directory_iterator(set)) {
            if (e.is_regular_file() &&
                (e.path().extension() == ".png" || e.path().extension() == ".gif" ||
                 e.path().string().ends_with(".frames.sha256")))
                pngs.push_back(e.path());
        }
        std::sort(pngs.begin(), pngs.end());
        for (const fs::path& png : pngs) {
            const std::string relative = png.lexically_relative(set).string();
            if (files.count(relative)) continue;
            result.unused.push_back((label / relative).string());
            if (!dry_run && !fs::remove(png, ec)) {
                throw WriteError("cannot remove " + png.string() + ": " + ec.message());
            }
        }
        Hashes hashes = read_hashes(set / "hashes.toml");
        bool hashes_changed = false;
        for (auto it = hashes.begin(); it != hashes.end();) {
            if (names.count(it->first)) {
                ++it;
                continue;
            }
            result.unused.push_back((label / "hashes.toml").string() + ": " + it->first);
            it = hashes.erase(it), hashes_changed = true;
        }
        if (hashes_changed && !dry_run) write_hashes(set / "hashes.toml", hashes);
        Fingerprints prints = read_fingerprints(set / "fingerprint.toml");
        bool prints_changed = false;
        for (auto it = prints.begin(); it != prints.end();) {
            if (names.count(it->first)) {
                ++it;
                continue;
            }
            result.unused.push_back((label / "fingerprint.toml").string() + ": " + it->first);
            it = prints.erase(it), prints_changed = true;
        }
        if (prints_changed && !dry_run) write_fingerprints(set / "fingerprint.toml", prints);
    }
    return result;
}

}  // namespace phasespace::golden

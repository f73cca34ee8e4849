// Golden-image manifests: TOML -> validated cases, every error located at its key.
#include "golden/manifest.h"
#include "core/bounded_read.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>

#include "core/format.h"
#include "core/text.h"
#include "toml/guard.h"
#include "toml/include.h"

namespace phasespace::golden {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kToleranceKeys[] = {
    "threshold",      "include_aa",    "alpha_background", "max_diff_pixels",
    "max_diff_ratio", "max_aa_pixels", "ignore",           "mask",
    "min_ssim",       "max_delta_e"};
constexpr std::string_view kTopKeys[] = {"fingerprint", "baselines", "defaults", "case"};

std::string join(std::span<const std::string_view> names) {
    std::string out;
    for (const std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
}

class Reader {
  public:
    explicit Reader(fs::path path) : path_(std::move(path)), dir_(path_.parent_path()) {}

    std::string where(const toml::source_region& r) const {
        if (r.begin.line == 0) return path_.string();
        return path_.string() + ":" + std::to_string(r.begin.line) + ":" +
               std::to_string(r.begin.column);
    }
    [[noreturn]] void fail(const toml::source_region& r, const std::string& key,
                           const std::string& what) const {
        throw ManifestError(where(r) + ": " + (key.empty() ? "" : key + ": ") + one_line(what));
    }
    [[noreturn]] void fail(const toml::node& n, const std::string& key,
                           const std::string& what) const {
        fail(n.source(), key, what);
    }

    void check_keys(const toml::table& t, const std::string& path,
                    std::span<const std::string_view> allowed) const {
        for (auto&& [k, v] : t) {
            if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
            const toml::source_region& r = k.source().begin.line ? k.source() : v.source();
            fail(r, path + (path.empty() ? "" : ".") + std::string(k.str()),
                 "unknown key (allowed: " + join(allowed) + ")");
        }
    }

    std::string string(const toml::node& n, const std::string& key) const {
        if (const auto* s = n.as_string()) return s->get();
        fail(n, key, "expected a string");
    }
    fs::path file_path(const toml::node& n, const std::string& key) const {
        const std::string s = string(n, key);
        if (s.empty()) fail(n, key, "expected a path, got an empty string");
        return dir_ / fs::path(s);
    }
    double number(const toml::node& n, const std::string& key) const {
        double x = 0;
        if (const auto* i = n.as_integer()) {
            x = static_cast<double>(i->get());
        } else if (const auto* f = n.as_floating_point()) {
            x = f->get();
        } else {
            fail(n, key, "expected a number");
        }
        if (!std::isfinite(x)) fail(n, key, "must be finite");
        return x;
    }
    std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo,
                         std::int64_t hi) const {
        const auto* i = n.as_integer();
        if (!i) fail(n, key, "expected an integer");
        if (i->get() < lo || i->get() > hi) {
            fail(n, key,
                 "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " +
                     std::to_string(i->get()));
        }
        return i->get();
    }
    std::vector<std::string> strings(const toml::node& n, const std::string& key) const {
        const auto* a = n.as_array();
        if (!a) fail(n, key, "expected an array of strings");
        std::vector<std::string> out;
        for (const toml::node& e : *a) out.push_back(string(e, key));
        return out;
    }

    /// Reads the tolerance keys of `t` over `tol` (keys absent keep their value).
    void tolerance(const toml::table& t, const std::string& path, Tolerance& tol) const {
        const auto key = [&](std::string_view k) { return path + "." + std::string(k); };
        if (const toml::node* n = t.get("threshold")) {
            tol.threshold = number(*n, key("threshold"));
            if (!(tol.threshold >= 0 && tol.threshold <= 1)) {
                fail(*n, key("threshold"), "must be between 0 and 1");
            }
        }
        if (const toml::node* n = t.get("include_aa")) {
            const auto* b = n->as_boolean();
            if (!b) fail(*n, key("include_aa"), "expected true or false");
            tol.include_aa = b->get();
        }
        if (const toml::node* n = t.get("alpha_background")) {
            const std::string s = string(*n, key("alpha_background"));
            if (s == "checkerboard") {
                tol.background = compare::AlphaBackground::checkerboard;
            } else if (s == "white") {
                tol.background = compare::AlphaBackground::white;
            } else {
                fail(*n, key("alpha_background"), "'" + s + "' is not one of checkerboard, white");
            }
        }
        constexpr std::int64_t kMax = std::int64_t{1} << 40;
        if (const toml::node* n = t.get("max_diff_pixels")) {
            tol.max_diff_pixels = integer(*n, key("max_diff_pixels"), 0, kMax);
        }
        if (const toml::node* n = t.get("max_aa_pixels")) {
            tol.max_aa_pixels = integer(*n, key("max_aa_pixels"), 0, kMax);
        }
        if (const toml::node* n = t.get("max_diff_ratio")) {
            tol.max_diff_ratio = number(*n, key("max_diff_ratio"));
            if (!(*tol.max_diff_ratio >= 0 && *tol.max_diff_ratio <= 1)) {
                fail(*n, key("max_diff_ratio"), "must be between 0 and 1");
            }
        }
        if (const toml::node* n = t.get("min_ssim")) {
            tol.min_ssim = number(*n, key("min_ssim"));
            if (!(*tol.min_ssim >= -1 && *tol.min_ssim <= 1)) {
                fail(*n, key("min_ssim"), "must be between -1 and 1");
            }
        }
        if (const toml::node* n = t.get("max_delta_e")) {
            tol.max_delta_e = number(*n, key("max_delta_e"));
            if (!(*tol.max_delta_e >= 0 && *tol.max_delta_e <= 1000)) {
                fail(*n, key("max_delta_e"), "must be between 0 and 1000");
            }
        }
        if (const toml::node* n = t.get("ignore")) {
            const auto* a = n->as_array();
            if (!a) fail(*n, key("ignore"), "expected an array of [x, y, width, height]");
            tol.ignore.clear();
            for (const toml::node& e : *a) {
                const auto* r = e.as_array();
                if (!r || r->size() != 4) {
                    fail(e, key("ignore"), "expected [x, y, width, height] (4 integers)");
                }
                constexpr std::int64_t kCoord = std::int64_t{1} << 30;
                const std::int64_t x = integer(*r->get(0), key("ignore"), -kCoord, kCoord);
                const std::int64_t y = integer(*r->get(1), key("ignore"), -kCoord, kCoord);
                const std::int64_t w = integer(*r->get(2), key("ignore"), 0, kCoord);
                const std::int64_t h = integer(*r->get(3), key("ignore"), 0, kCoord);
                tol.ignore.push_back({int(x), int(y), int(w), int(h)});
            }
        }
        if (const toml::node* n = t.get("mask")) tol.mask = file_path(*n, key("mask"));
    }

    Store store(const toml::node& n, const std::string& key) const {
        const std::string s = string(n, key);
        if (const std::optional<Store> v = kStoreNames.find(s)) return *v;
        fail(n, key, "'" + s + "' is not one of " + kStoreNames.bar_list());
    }

    Case one_case(const toml::table& t, const std::string& path, const Tolerance& defaults,
                  double default_timeout, Store default_store, bool sets) const {
        static constexpr std::string_view kCaseKeys[] = {"name",
                                                         "scene",
                                                         "set",
                                                         "frame",
                                                         "command",
                                                         "timeout",
                                                         "baseline",
                                                         "threshold",
                                                         "include_aa",
                                                         "alpha_background",
                                                         "max_diff_pixels",
                                                         "max_diff_ratio",
                                                         "max_aa_pixels",
                                                         "ignore",
                                                         "mask",
                                                         "min_ssim",
                                                         "max_delta_e",
                                                         "store",
                                                         "retries",
                                                         "output",
                                                         "dpi",
                                                         "frames",
                                                         "keyframes"};
        check_keys(t, path, kCaseKeys);
        Case c;
        c.where = where(t.source());
        c.tolerance = defaults;
        c.timeout = default_timeout;
        c.store = default_store;
        const toml::node* name = t.get("name");
        if (!name) fail(t.source(), path, "missing key 'name'");
        c.name = string(*name, path + ".name");
        const bool safe = !c.name.empty() && c.name != "." && c.name != ".." &&
                          std::all_of(c.name.begin(), c.name.end(), [](char ch) {
                              return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                                     (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' ||
                                     ch == '.';
                          });
        if (!safe) {
            fail(*name, path + ".name",
                 "'" + c.name + "' must be letters, digits, '-', '_' or '.' (it names files)");
        }
        const toml::node* scene = t.get("scene");
        const toml::node* command = t.get("command");
        if (scene && command)
            fail(*command, path + ".command", "a case has a scene or a command, not both");
        if (!scene && !command) fail(t.source(), path, "needs 'scene' or 'command'");
        if (scene) {
            c.kind = CaseKind::scene;
            c.scene = file_path(*scene, path + ".scene");
            if (const toml::node* n = t.get("set")) c.sets = strings(*n, path + ".set");
            if (const toml::node* n = t.get("frame")) {
                c.frame = integer(*n, path + ".frame", 1, std::int64_t{1} << 40);
            }
        } else {
            c.kind = CaseKind::command;
            for (std::string_view k : {"set", "frame"}) {
                if (const toml::node* n = t.get(k)) {
                    fail(*n, path + "." + std::string(k), "only scene cases take this key");
                }
            }
            const std::string key = path + ".command";
            bool has_out = false;
            if (command->is_string()) {
                c.shell = string(*command, key);
                has_out = c.shell.find("{out}") != std::string::npos;
            } else if (command->is_array()) {
                c.argv = strings(*command, key);
                if (c.argv.empty() || c.argv[0].empty())
                    fail(*command, key, "the program is missing");
                for (const std::string& a : c.argv) has_out |= a.find("{out}") != std::string::npos;
            } else {
                fail(*command, key, "expected an array of arguments or one shell line");
            }
            if (!has_out) fail(*command, key, "has no {out}: where should the PNG go?");
        }
        if (const toml::node* n = t.get("timeout")) {
            c.timeout = number(*n, path + ".timeout");
            if (!(c.timeout > 0 && c.timeout <= 86400)) {
                fail(*n, path + ".timeout", "must be between 0 and 86400 seconds");
            }
        }
        c.baseline = dir_ / (c.name + ".png");
        c.baseline_file = c.name + ".png";
        if (const toml::node* n = t.get("baseline")) {
            c.baseline = file_path(*n, path + ".baseline");
            c.baseline_file = fs::path(string(*n, path + ".baseline")).lexically_normal();
            const std::string f = c.baseline_file.string();
            if (sets && (c.baseline_file.is_absolute() || f.starts_with("..") ||
                         c.baseline_file.filename() == "hashes.toml" ||
                         c.baseline_file.filename() == "fingerprint.toml")) {
                fail(*n, path + ".baseline",
                     "with 'baselines', a path inside the set folder (no '..', not absolute)");
            }
        }
        if (const toml::node* n = t.get("store")) {
            c.store = store(*n, path + ".store");
            if (c.store != Store::image && !sets) {
                fail(*n, path + ".store", "hash baselines need the top-level 'baselines' folder");
            }
        }
        if (const toml::node* fo = t.get("output"); fo && t.get("frames")) {
            const std::string s = string(*fo, path + ".output");
            const std::optional<FramesFrom> f = kFramesFromNames.find(s);
            if (c.kind == CaseKind::scene) {
                fail(*fo, path + ".output", "a scene's frames are rendered: no 'output'");
            }
            if (!f || *f == FramesFrom::scene) {
                fail(*fo, path + ".output",
                     "'" + s +
                         "' is not one of gif|mp4|frames (what the command writes at "
                         "{out} for a frames case)");
            }
            c.frames_from = *f;
        } else if (const toml::node* n = t.get("output")) {
            const std::string s = string(*n, path + ".output");
            const std::optional<Output> o = kOutputNames.find(s);
            if (!o)
                fail(*n, path + ".output", "'" + s + "' is not one of " + kOutputNames.bar_list());
            c.output = *o;
            if (c.output != Output::png && c.frame) {
                fail(*n, path + ".output", "an animation frame is a PNG: no vector output");
            }
        }
        if (const toml::node* n = t.get("dpi")) {
            if (c.output == Output::png) {
                fail(*n, path + ".dpi", "only pdf and svg outputs are rasterised at a dpi");
            }
            c.dpi = number(*n, path + ".dpi");
            if (!(c.dpi >= 10 && c.dpi <= 1200))
                fail(*n, path + ".dpi", "must be between 10 and 1200");
        }
        if (const toml::node* n = t.get("retries")) {
            if (c.kind != CaseKind::command)
                fail(*n, path + ".retries", "only command cases retry");
            c.retries = int(integer(*n, path + ".retries", 0, 10));
        }
        tolerance(t, path, c.tolerance);
        if (const toml::node* n = t.get("frames")) frames_keys(t, *n, path, c);
        if (const toml::node* n = t.get("keyframes"); n && !c.frames) {
            fail(*n, path + ".keyframes", "only frames cases (the 'frames' key) have keyframes");
        }
        return c;
    }

    /// One element of `frames`: a frame number or a "FIRST:LAST[:STEP]" string (1-based, LAST
    /// included).
    FrameSelection::Range frame_range(const toml::node& n, const std::string& key) const {
        constexpr std::int64_t kMax = std::int64_t{1} << 31;
        FrameSelection::Range r;
        if (n.is_integer()) {
            r.start = integer(n, key, 1, kMax);
            r.stop = r.start;
            return r;
        }
        const std::string s = string(n, key);
        const auto bad = [&]() {
            fail(n, key,
                 "'" + s + "' is not a frame range FIRST:LAST[:STEP] (1-based, LAST included)");
        };
        std::vector<std::string> parts{""};
        for (const char ch : s) {
            if (ch == ':') {
                parts.emplace_back();
            } else if (ch >= '0' && ch <= '9' && parts.back().size() < 10) {
                parts.back().push_back(ch);
            } else {
                bad();
            }
        }
        if (parts.size() < 2 || parts.size() > 3) bad();
        if (!parts[0].empty()) r.start = std::stoll(parts[0]);
        if (!parts[1].empty()) r.stop = std::stoll(parts[1]);
        if (parts.size() == 3) {
            if (parts[2].empty()) bad();
            r.step = std::stoll(parts[2]);
        }
        if (r.start < 1) fail(n, key, "'" + s + "': frames are numbered from 1");
        if (r.step < 1) fail(n, key, "'" + s + "': the step must be at least 1");
        if (r.stop && *r.stop < r.start) fail(n, key, "'" + s + "' selects no frame");
        if (r.start > kMax || (r.stop && *r.stop > kMax)) fail(n, key, "'" + s + "': too large");
        return r;
    }

    /// The `frames`, `keyframes` and frame-source keys of an animation case.
    void frames_keys(const toml::table& t, const toml::node& n, const std::string& path,
                     Case& c) const {
        const std::string key = path + ".frames";
        FrameSelection sel;
        if (n.is_string() && n.as_string()->get() == "all") {
            sel.all = true;
        } else if (const auto* a = n.as_array()) {
            if (a->empty()) fail(n, key, "an empty list selects no frame");
            for (const toml::node& e : *a) sel.ranges.push_back(frame_range(e, key));
        } else if (n.is_string() || n.is_integer()) {
            sel.ranges.push_back(frame_range(n, key));
        } else {
            fail(n, key,
                 "expected \"all\", a frame number, a \"FIRST:LAST[:STEP]\" range or a list "
                 "of them");
        }
        c.frames = sel;
        if (const toml::node* f = t.get("frame")) {
            fail(*f, path + ".frame", "a case checks one frame or 'frames', not both");
        }
        if (c.kind == CaseKind::command) {
            const toml::node* o = t.get("output");
            if (!o) {
                fail(n, key,
                     "a command's frames need 'output': gif|mp4|frames"
                     " (what the command writes at {out})");
            }
        }
        if (const toml::node* b = t.get("baseline")) {
            fail(*b, path + ".baseline",
                 "a frames case's baselines are NAME.frames.sha256 and NAME.frame-K.png");
        }
        if (const toml::node* s = t.get("store")) {
            fail(*s, path + ".store", "a frames case stores frame hashes and keyframe images");
        }
        c.store = Store::image;
        c.baseline = dir_ / (c.name + ".frames.sha256");
        c.baseline_file = c.name + ".frames.sha256";
        if (const toml::node* k = t.get("keyframes")) {
            const auto* a = k->as_array();
            if (!a) fail(*k, path + ".keyframes", "expected a list of frame numbers (1-based)");
            for (const toml::node& e : *a) {
                const std::int64_t f = integer(e, path + ".keyframes", 1, std::int64_t{1} << 31);
                if (!sel.contains(f)) {
                    fail(e, path + ".keyframes",
                         "frame " + std::to_string(f) + " is not among the checked frames (" +
                             sel.text() + ")");
                }
                c.keyframes.push_back(f);
            }
            std::sort(c.keyframes.begin(), c.keyframes.end());
            c.keyframes.erase(std::unique(c.keyframes.begin(), c.keyframes.end()),
                              c.keyframes.end());
        }
    }

    Manifest manifest(const toml::table& root) const {
        check_keys(root, "", kTopKeys);
        Manifest m;
        m.path = path_;
        m.dir = dir_;
        m.fingerprint = dir_ / "fingerprint.toml";
        if (const toml::node* n = root.get("fingerprint"))
            m.fingerprint = file_path(*n, "fingerprint");
        if (const toml::node* n = root.get("baselines")) {
            m.baselines = file_path(*n, "baselines");
            if (const toml::node* f = root.get("fingerprint")) {
                fail(*f, "fingerprint",
                     "with 'baselines', each set keeps its own fingerprint.toml");
            }
        }
        const bool sets = !m.baselines.empty();
        Tolerance defaults;
        Store default_store = Store::image;
        double timeout = 300;
        if (const toml::node* n = root.get("defaults")) {
            const auto* t = n->as_table();
            if (!t) fail(*n, "defaults", "expected a table");
            std::vector<std::string_view> allowed(std::begin(kToleranceKeys),
                                                  std::end(kToleranceKeys));
            allowed.push_back("timeout");
            allowed.push_back("store");
            check_keys(*t, "defaults", allowed);
            tolerance(*t, "defaults", defaults);
            if (const toml::node* st = t->get("store")) {
                default_store = store(*st, "defaults.store");
                if (default_store != Store::image && !sets) {
                    fail(*st, "defaults.store",
                         "hash baselines need the top-level 'baselines' folder");
                }
            }
            if (const toml::node* to = t->get("timeout")) {
                timeout = number(*to, "defaults.timeout");
                if (!(timeout > 0 && timeout <= 86400)) {
                    fail(*to, "defaults.timeout", "must be between 0 and 86400 seconds");
                }
            }
        }
        const toml::node* cases = root.get("case");
        if (!cases) throw ManifestError(path_.string() + ": no [[case]]");
        const auto* a = cases->as_array();
        if (!a || !a->is_array_of_tables()) fail(*cases, "case", "expected [[case]] tables");
        std::set<std::string> names;
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string key = "case[" + std::to_string(i) + "]";
            Case c = one_case(*a->get(i)->as_table(), key, defaults, timeout, default_store, sets);
            if (!names.insert(c.name).second) {
                fail(*a->get(i)->as_table()->get("name"), key + ".name",
                     "'" + c.name + "' names another case too");
            }
            m.cases.push_back(std::move(c));
        }
        return m;
    }

  private:
    fs::path path_, dir_;
};

}  // namespace

std::string Case::vector_text() const {
    if (output == Output::png) return "";
    return std::string(", ") + std::string(kOutputNames.name_of(output)) + " rasterised at " +
           format_number(dpi) + " dpi";
}

std::filesystem::path Case::keyframe_file(std::int64_t k) const {
    return baseline_file.parent_path() / (name + ".frame-" + std::to_string(k) + ".png");
}

bool FrameSelection::contains(std::int64_t k) const {
    if (all) return true;
    for (const Range& r : ranges) {
        if (k >= r.start && (!r.stop || k <= *r.stop) && (k - r.start) % r.step == 0) return true;
    }
    return false;
}

std::vector<std::int64_t> FrameSelection::indices(std::int64_t count) const {
    std::vector<std::int64_t> out;
    for (std::int64_t k = 1; k <= count; ++k) {
        if (contains(k)) out.push_back(k);
    }
    return out;
}

std::vector<std::int64_t> FrameSelection::beyond(std::int64_t count) const {
    std::vector<std::int64_t> out;
    for (const Range& r : ranges) {
        if (r.start > count) out.push_back(r.start);
    }
    return out;
}

std::string FrameSelection::text() const {
    if (all) return "all";
    // appended piecewise: GCC 12 warns falsely (-Wrestrict) on ":" + std::string
    std::string out = ranges.size() == 1 ? "" : "[";
    for (const Range& r : ranges) {
        if (&r != &ranges.front()) out.append(", ");
        out.append(std::to_string(r.start));
        if (!r.stop || *r.stop != r.start || r.step != 1) {
            out.push_back(':');
            if (r.stop) out.append(std::to_string(*r.stop));
            if (r.step != 1) out.push_back(':'), out.append(std::to_string(r.step));
        }
    }
    if (ranges.size() != 1) out.push_back(']');
    return out;
}

std::string Case::source_text() const {
    if (kind == CaseKind::scene) {
        std::string s = "scene " + scene.lexically_normal().string();
        if (frame) s += ", frame " + std::to_string(*frame);
        if (frames) s += ", frames " + frames->text();
        for (const std::string& o : sets) s += ", --set " + o;
        return s + vector_text();
    }
    const std::string what = frames ? ", frames " + frames->text() + " of its " +
                                          std::string(kFramesFromNames.name_of(frames_from))
                                    : vector_text();
    if (!shell.empty()) return "command " + shell + what;
    std::string s = "command";
    for (const std::string& a : argv) s += " " + a;
    return s + what;
}

Manifest parse_manifest(std::string_view toml_text, const std::filesystem::path& path) {
    const Reader reader(path);
    // what toml++ 3.3 must not see (toml/guard.h), refused as the scene parser refuses it
    if (const std::optional<tomlio::TomlHazard> h = tomlio::find_toml_hazard(toml_text)) {
        throw ManifestError(path.string() + ":" + std::to_string(h->line) + ":" +
                            std::to_string(h->column) + ": " + one_line(h->what));
    }
    toml::table root;
    try {
        root = toml::parse(toml_text, std::string_view(path.string()));
    } catch (const toml::parse_error& e) {
        throw ManifestError(reader.where(e.source()) + ": " + one_line(e.description()));
    }
    return reader.manifest(root);
}

Manifest load_manifest(const std::filesystem::path& path) {
    return parse_manifest(read_bounded(path, InputKind::manifest), path);
}

compare::CompareParams compare_params(const Tolerance& t) {
    compare::CompareParams p;
    p.pixel.threshold = t.threshold;
    p.pixel.include_aa = t.include_aa;
    p.pixel.background = t.background;
    p.max_diff_pixels = t.max_diff_pixels;
    p.max_diff_ratio = t.max_diff_ratio;
    p.max_aa_pixels = t.max_aa_pixels;
    p.min_ssim = t.min_ssim;
    p.max_delta_e = t.max_delta_e;
    p.ignore = t.ignore;
    return p;
}

}  // namespace phasespace::golden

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
                                                         "dpi"};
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
        if (const toml::node* n = t.get("output")) {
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
        return c;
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

std::string Case::source_text() const {
    if (kind == CaseKind::scene) {
        std::string s = "scene " + scene.lexically_normal().string();
        if (frame) s += ", frame " + std::to_string(*frame);
        for (const std::string& o : sets) s += ", --set " + o;
        return s + vector_text();
    }
    if (!shell.empty()) return "command " + shell + vector_text();
    std::string s = "command";
    for (const std::string& a : argv) s += " " + a;
    return s + vector_text();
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

// Scene files: TOML text -> validated Scene, with every error pointing at its key.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "core/text.h"
#include "scene/names.h"
#include "scene/scene.h"
#include "sim/registry.h"
#include "sim/run.h"
#include "sim/trajectory.h"
#include "toml/guard.h"
#include "toml/include.h"
#include "toml/text.h"

namespace phasespace::scene {
namespace {

constexpr std::int64_t kMaxStates = std::int64_t{1} << 27;  ///< as sim's generators
constexpr std::int64_t kMaxValues = std::int64_t{1} << 20;  ///< values of one model parameter
constexpr int kMinPixels = 16, kMaxPixels = 16384;
constexpr int kMaxGrid = 64;        ///< figure rows, columns
constexpr double kMaxSteps = 1e15;  ///< steps computed from a duration
constexpr std::string_view kOverridePrefix = "--set ";

/// A key as messages show it: at most 64 characters (a longer one is cut, its length given).
std::string shown_key(std::string_view key) {
    if (key.size() <= 64) return std::string(key);
    return std::string(key.substr(0, 48)) + "... (" + std::to_string(key.size()) + " characters)";
}

/// "file:line:column" of a region; nodes set by an override are named by the override.
std::string where(const toml::source_region& r, const std::string& fallback) {
    const std::string file = r.path ? *r.path : fallback;
    if (file.starts_with(kOverridePrefix) || r.begin.line == 0) return file;
    return file + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

std::string type_name(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table:
            return "a table";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a floating-point number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "nothing";
    }
}

std::string join(std::span<const std::string_view> names) {
    std::string out;
    for (const std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
}

std::string number_list(const std::vector<double>& xs) {
    std::string out;
    for (const double x : xs) out += (out.empty() ? "" : ", ") + format_number(x);
    return out;
}

/// A table of the file and its key path ("figure", "panel[0]"; "" for the root).
struct Table {
    const toml::table* t = nullptr;  ///< null when the file does not have it
    std::string path;

    const toml::node* get(std::string_view key) const { return t ? t->get(key) : nullptr; }
    std::string key(std::string_view k) const {
        return path.empty() ? std::string(k) : path + "." + std::string(k);
    }
};

/// Reads nodes of one document, throwing InvalidInput located at the offending node.
class Reader {
  public:
    explicit Reader(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const toml::source_region& r, const std::string& key,
                           const std::string& what) const {
        // the whole message one line: keys and override labels may hold NUL and control bytes,
        // and a NUL would end what() early
        throw InvalidInput(
            one_line(where(r, source_) + ": " + (key.empty() ? "" : key + ": ") + what));
    }
    [[noreturn]] void fail(const toml::node& n, const std::string& key,
                           const std::string& what) const {
        fail(n.source(), key, what);
    }
    /// Fails at the table itself (a missing value, a contradiction between keys).
    [[noreturn]] void fail(const Table& t, const std::string& what) const {
        fail(t.t ? t.t->source() : toml::source_region{}, t.path, what);
    }
    [[noreturn]] void expected(const toml::node& n, const std::string& key,
                               const std::string& what) const {
        fail(n, key, "expected " + what + ", got " + type_name(n));
    }

    /// Rejects keys not in `allowed`, naming the ones that are.
    void check_keys(const Table& t, std::span<const std::string_view> allowed,
                    const std::string& table_name) const {
        if (!t.t) return;
        for (auto&& [k, v] : *t.t) {
            if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
            const toml::source_region& r = k.source().path ? k.source() : v.source();
            fail(r, t.key(shown_key(k.str())),
                 "unknown key (allowed in " + table_name + ": " + join(allowed) + ")");
        }
    }

    Table table(const toml::node* n, const std::string& key) const {
        if (!n) return {nullptr, key};
        if (!n->is_table()) expected(*n, key, "a table");
        return {n->as_table(), key};
    }

    double number(const toml::node& n, const std::string& key) const {
        if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
        if (const auto* f = n.as_floating_point()) return f->get();
        expected(n, key, "a number");
    }
    double finite(const toml::node& n, const std::string& key) const {
        const double x = number(n, key);
        if (!std::isfinite(x)) fail(n, key, "must be finite, got " + format_number(x));
        return x;
    }
    /// A finite number in [lo, hi] (`unit` for the message).
    double finite_in(const toml::node& n, const std::string& key, double lo, double hi,
                     const std::string& unit = "") const {
        const double x = finite(n, key);
        if (!(x >= lo && x <= hi)) {
            fail(n, key,
                 "must be between " + format_number(lo) + " and " + format_number(hi) + unit +
                     ", got " + format_number(x));
        }
        return x;
    }
    double positive(const toml::node& n, const std::string& key) const {
        const double x = finite(n, key);
        if (!(x > 0)) fail(n, key, "must be > 0, got " + format_number(x));
        return x;
    }
    std::int64_t integer(const toml::node& n, const std::string& key) const {
        if (const auto* i = n.as_integer()) return i->get();
        expected(n, key, "an integer");
    }
    std::int64_t integer_in(const toml::node& n, const std::string& key, std::int64_t lo,
                            std::int64_t hi, const std::string& unit = "") const {
        const std::int64_t x = integer(n, key);
        if (x < lo || x > hi) {
            fail(n, key,
                 "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + unit +
                     ", got " + std::to_string(x));
        }
        return x;
    }
    std::int64_t integer_at_least(const toml::node& n, const std::string& key,
                                  std::int64_t lo) const {
        const std::int64_t x = integer(n, key);
        if (x < lo) fail(n, key, "must be >= " + std::to_string(lo) + ", got " + std::to_string(x));
        return x;
    }
    bool boolean(const toml::node& n, const std::string& key) const {
        if (const auto* b = n.as_boolean()) return b->get();
        expected(n, key, "a boolean (true or false)");
    }
    std::string string(const toml::node& n, const std::string& key) const {
        if (const auto* s = n.as_string()) return s->get();
        expected(n, key, "a string");
    }
    template <class E, std::size_t N>
    E choice(const toml::node& n, const std::string& key,
             const std::pair<E, std::string_view> (&names)[N]) const {
        if (!n.is_string()) expected(n, key, "one of " + quoted_names(names));
        const std::string s = n.as_string()->get();
        for (const auto& [e, name] : names) {
            if (name == s) return e;
        }
        fail(n, key, "expected one of " + quoted_names(names) + ", got \"" + s + "\"");
    }
    /// A [a, b] array of two finite numbers; `form` names them ("[min, max]").
    std::array<double, 2> pair(const toml::node& n, const std::string& key,
                               const std::string& form) const {
        const toml::array* a = n.as_array();
        if (!a || a->size() != 2) {
            fail(n, key,
                 "expected an array of two numbers " + form + ", got " +
                     (a ? "an array of " + std::to_string(a->size()) : type_name(n)));
        }
        return {finite((*a)[0], key + "[0]"), finite((*a)[1], key + "[1]")};
    }
    /// [min, max] with min < max (or min <= max when `allow_equal`).
    std::array<double, 2> range(const toml::node& n, const std::string& key,
                                bool allow_equal) const {
        const auto r = pair(n, key, "[min, max]");
        if (!(r[0] < r[1] || (allow_equal && r[0] == r[1]))) {
            fail(n, key,
                 std::string("expected [min, max] with min ") + (allow_equal ? "<=" : "<") +
                     " max, got [" + format_number(r[0]) + ", " + format_number(r[1]) + "]");
        }
        return r;
    }

  private:
    std::string source_;
};

// ------------------------------------------------------------------------------------------
// [figure]

constexpr std::string_view kFigureKeys[] = {"title",   "subtitle", "width",   "height",
                                            "scale",   "theme",    "samples", "rows",
                                            "columns", "share_x",  "share_y", "output"};

void check_output_name(const Reader& r, const toml::node& n, const std::string& key,
                       const std::string& name) {
    if (name.size() < 4 || !name.ends_with(".png")) {
        r.fail(n, key, "expected a file name ending in .png, got \"" + name + "\"");
    }
    if (name.starts_with('/') || name.starts_with('\\')) {
        r.fail(n, key, "must be a file name in the output folder, not an absolute path");
    }
    std::size_t start = 0;
    while (start <= name.size()) {
        std::size_t end = name.find_first_of("/\\", start);
        if (end == std::string::npos) end = name.size();
        if (name.substr(start, end - start) == "..") {
            r.fail(n, key, "must stay inside the output folder (no '..' in \"" + name + "\")");
        }
        start = end + 1;
    }
}

Figure read_figure(const Reader& r, const Table& t) {
    r.check_keys(t, kFigureKeys, "[figure]");
    Figure f;
    if (const auto* n = t.get("title")) f.title = r.string(*n, t.key("title"));
    if (const auto* n = t.get("subtitle")) f.subtitle = r.string(*n, t.key("subtitle"));
    const auto px = [&](const char* key, int& out) {
        if (const auto* n = t.get(key)) {
            out = static_cast<int>(r.integer_in(*n, t.key(key), kMinPixels, kMaxPixels, " px"));
        }
    };
    px("width", f.width);
    px("height", f.height);
    if (const auto* n = t.get("scale")) {
        f.scale = static_cast<float>(r.finite_in(*n, t.key("scale"), 0.25, 8));
    }
    const double out_w = f.width * static_cast<double>(f.scale);
    const double out_h = f.height * static_cast<double>(f.scale);
    if (out_w > kMaxPixels || out_h > kMaxPixels) {
        const std::string what = "width x scale and height x scale must be <= 16384 px, got " +
                                 format_number(out_w) + " x " + format_number(out_h) + " px";
        if (const auto* n = t.get("scale")) r.fail(*n, t.key("scale"), what);
        r.fail(t, what);
    }
    if (const auto* n = t.get("theme")) f.theme = r.choice(*n, t.key("theme"), kThemeNames);
    if (const auto* n = t.get("samples")) {
        f.samples = static_cast<int>(r.integer(*n, t.key("samples")));
        if (f.samples != 1 && f.samples != 4) {
            r.fail(*n, t.key("samples"), "must be 1 or 4, got " + std::to_string(f.samples));
        }
    }
    if (const auto* n = t.get("rows")) {
        f.rows = static_cast<int>(r.integer_in(*n, t.key("rows"), 0, kMaxGrid));
    }
    if (const auto* n = t.get("columns")) {
        f.columns = static_cast<int>(r.integer_in(*n, t.key("columns"), 0, kMaxGrid));
    }
    if (const auto* n = t.get("share_x")) f.share_x = r.boolean(*n, t.key("share_x"));
    if (const auto* n = t.get("share_y")) f.share_y = r.boolean(*n, t.key("share_y"));
    if (const auto* n = t.get("output")) {
        f.output = r.string(*n, t.key("output"));
        check_output_name(r, *n, t.key("output"), f.output);
    }
    return f;
}

// ------------------------------------------------------------------------------------------
// [model]

constexpr std::string_view kModelKeys[] = {"m", "k", "c"};
constexpr std::string_view kRangeKeys[] = {"lin", "log"};

/// What a value must be: > 0 or >= 0.
enum class Sign { positive, non_negative };

double signed_value(const Reader& r, const toml::node& n, const std::string& key, Sign sign) {
    const double x = r.finite(n, key);
    if (sign == Sign::positive && !(x > 0)) {
        r.fail(n, key, "must be > 0, got " + format_number(x));
    }
    if (sign == Sign::non_negative && !(x >= 0)) {
        r.fail(n, key, "must be >= 0, got " + format_number(x));
    }
    return x;
}

/// A number, an array of numbers or (when `ranges`) { lin = [a, b, n] } / { log = [a, b, n] }.
std::vector<double> read_values(const Reader& r, const toml::node& n, const std::string& key,
                                Sign sign, bool ranges) {
    if (n.is_number()) return {signed_value(r, n, key, sign)};
    if (const toml::array* a = n.as_array()) {
        if (a->empty()) r.fail(n, key, "must not be empty");
        std::vector<double> out;
        for (std::size_t i = 0; i < a->size(); ++i) {
            out.push_back(signed_value(r, (*a)[i], key + "[" + std::to_string(i) + "]", sign));
        }
        return out;
    }
    if (ranges && n.is_table()) {
        const Table t{n.as_table(), key};
        r.check_keys(t, kRangeKeys, key);
        const toml::node* lin = t.get("lin");
        const toml::node* log = t.get("log");
        if ((lin == nullptr) == (log == nullptr)) {
            r.fail(t, "expected exactly one of { lin = [a, b, n] } or { log = [a, b, n] }");
        }
        const toml::node& spec = lin ? *lin : *log;
        const std::string spec_key = t.key(lin ? "lin" : "log");
        const toml::array* a = spec.as_array();
        if (!a || a->size() != 3) r.fail(spec, spec_key, "expected an array [a, b, n]");
        const double lo = signed_value(r, (*a)[0], spec_key + "[0]", sign);
        const double hi = signed_value(r, (*a)[1], spec_key + "[1]", sign);
        const auto count = r.integer_in((*a)[2], spec_key + "[2]", 1, kMaxValues);
        if (log && !(lo > 0 && hi > 0)) r.fail(spec, spec_key, "log spacing needs a > 0 and b > 0");
        std::vector<double> out;
        out.reserve(static_cast<std::size_t>(count));
        for (std::int64_t i = 0; i < count; ++i) {
            const double s = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
            out.push_back(log ? lo * std::pow(hi / lo, s) : lo + (hi - lo) * s);
        }
        return out;
    }
    r.expected(n, key,
               ranges ? "a number, an array of numbers or a table { lin = [a, b, n] } / "
                        "{ log = [a, b, n] }"
                      : "a number or an array of numbers");
}

Model read_model(const Reader& r, const Table& t) {
    r.check_keys(t, kModelKeys, "[model]");
    Model m;
    if (const auto* n = t.get("m")) m.m = read_values(r, *n, t.key("m"), Sign::positive, true);
    if (const auto* n = t.get("k")) m.k = read_values(r, *n, t.key("k"), Sign::positive, true);
    if (const auto* n = t.get("c")) m.c = read_values(r, *n, t.key("c"), Sign::non_negative, true);
    return m;
}

// ------------------------------------------------------------------------------------------
// [initial]

/// Which kinds use a key of [initial] (bit i = InitialKind i).
struct InitialKey {
    std::string_view name;
    unsigned kinds;
};
constexpr unsigned bit(InitialKind k) { return 1u << static_cast<unsigned>(k); }
constexpr unsigned kAnyKind = 0x3f;
constexpr InitialKey kInitialKeys[] = {
    {"kind", kAnyKind},
    {"q0", bit(InitialKind::single) | bit(InitialKind::ring) | bit(InitialKind::disk)},
    {"v0", bit(InitialKind::single) | bit(InitialKind::ring) | bit(InitialKind::disk)},
    {"n", bit(InitialKind::ring) | bit(InitialKind::disk) | bit(InitialKind::line) |
              bit(InitialKind::random)},
    {"radius", bit(InitialKind::ring) | bit(InitialKind::disk)},
    {"radius_v", bit(InitialKind::ring) | bit(InitialKind::disk)},
    {"nq", bit(InitialKind::grid)},
    {"nv", bit(InitialKind::grid)},
    {"q_range", bit(InitialKind::grid) | bit(InitialKind::random)},
    {"v_range", bit(InitialKind::grid) | bit(InitialKind::random)},
    {"from", bit(InitialKind::line)},
    {"to", bit(InitialKind::line)},
    {"seed", bit(InitialKind::random)},
};

std::string kinds_text(unsigned kinds) {
    std::vector<std::string> names;
    for (const auto& [kind, name] : kInitialKindNames) {
        if (kinds & bit(kind)) names.push_back("\"" + std::string(name) + "\"");
    }
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    }
    return out;
}

/// The number of initial states, as a double so that no product overflows.
double state_count(const Initial& in) {
    switch (in.kind) {
        case InitialKind::single:
            return 1;
        case InitialKind::grid:
            return static_cast<double>(in.nq) * static_cast<double>(in.nv);
        default:
            return static_cast<double>(in.n);
    }
}

Initial read_initial(const Reader& r, const Table& t, const Model& model) {
    Initial in;
    if (const auto* n = t.get("kind")) in.kind = r.choice(*n, t.key("kind"), kInitialKindNames);
    if (t.t) {
        std::vector<std::string_view> allowed;
        for (const InitialKey& k : kInitialKeys) allowed.push_back(k.name);
        for (auto&& [k, v] : *t.t) {
            const std::string_view name = k.str();  // clang 14 cannot capture a binding
            const auto* known = std::find_if(std::begin(kInitialKeys), std::end(kInitialKeys),
                                             [&](const InitialKey& ik) { return ik.name == name; });
            const toml::source_region& where_key = k.source().path ? k.source() : v.source();
            if (known == std::end(kInitialKeys)) {
                r.fail(where_key, t.key(shown_key(k.str())),
                       "unknown key (allowed in [initial]: " + join(allowed) + ")");
            }
            if (!(known->kinds & bit(in.kind))) {
                r.fail(where_key, t.key(k.str()),
                       "only used with kind = " + kinds_text(known->kinds) +
                           ", not with kind = \"" +
                           std::string(name_of(kInitialKindNames, in.kind)) + "\"");
            }
        }
    }
    if (const auto* n = t.get("q0")) in.q0 = r.finite(*n, t.key("q0"));
    if (const auto* n = t.get("v0")) in.v0 = r.finite(*n, t.key("v0"));
    if (const auto* n = t.get("n")) {
        in.n = static_cast<std::size_t>(r.integer_in(*n, t.key("n"), 1, kMaxStates));
    }
    const auto radius = [&](const char* key) {
        const toml::node* n = t.get(key);
        const double x = r.finite(*n, t.key(key));
        if (!(x >= 0)) r.fail(*n, t.key(key), "must be >= 0, got " + format_number(x));
        return x;
    };
    if (t.get("radius")) in.radius = radius("radius");
    const bool round = in.kind == InitialKind::ring || in.kind == InitialKind::disk;
    if (t.get("radius_v")) {
        in.radius_v = radius("radius_v");
    } else if (round) {
        // a ring that the exact flow keeps round: v scaled by omega = sqrt(k/m)
        in.radius_v = in.radius * std::sqrt(model.k.front() / model.m.front());
        if (!std::isfinite(in.radius_v)) {
            r.fail(t, "radius x sqrt(k/m) of the first spring is not finite; give radius_v");
        }
    }
    if (const auto* n = t.get("nq")) {
        in.nq = static_cast<std::size_t>(r.integer_in(*n, t.key("nq"), 1, kMaxStates));
    }
    if (const auto* n = t.get("nv")) {
        in.nv = static_cast<std::size_t>(r.integer_in(*n, t.key("nv"), 1, kMaxStates));
    }
    if (in.kind == InitialKind::grid && state_count(in) > static_cast<double>(kMaxStates)) {
        r.fail(t, "a grid of nq x nv = " + std::to_string(in.nq) + " x " + std::to_string(in.nv) +
                      " = " + format_count(state_count(in)) +
                      " states is over the limit of 134217728 (2^27)");
    }
    if (const auto* n = t.get("q_range")) in.q_range = r.range(*n, t.key("q_range"), true);
    if (const auto* n = t.get("v_range")) in.v_range = r.range(*n, t.key("v_range"), true);
    if (const auto* n = t.get("from")) in.from = r.pair(*n, t.key("from"), "[q, v]");
    if (const auto* n = t.get("to")) in.to = r.pair(*n, t.key("to"), "[q, v]");
    if (const auto* n = t.get("seed")) {
        in.seed = static_cast<std::uint64_t>(r.integer_at_least(*n, t.key("seed"), 0));
    }
    return in;
}

// ------------------------------------------------------------------------------------------
// [sim]

constexpr std::string_view kSimKeys[] = {"schemes", "dt",      "steps",        "duration",
                                         "every",   "threads", "memory_budget"};

/// No scheme name holds a control character; refused here, as sim's messages would carry it
/// (a NUL would cut the message short).
void check_no_control(const Reader& r, const toml::node& n, const std::string& key,
                      const std::string& names) {
    if (std::any_of(names.begin(), names.end(),
                    [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f; })) {
        r.fail(n, key, "unknown scheme '" + names + "' (scheme names hold no control characters)");
    }
}

std::vector<std::string> read_schemes(const Reader& r, const toml::node& n,
                                      const std::string& key) {
    std::vector<std::string> out;
    if (const auto* s = n.as_string()) {
        check_no_control(r, n, key, s->get());
        try {
            for (const sim::SchemePtr& p : sim::parse_scheme_list(s->get())) {
                out.push_back(p->info().name);
            }
        } catch (const InvalidInput& e) {
            r.fail(n, key, e.what());
        }
        return out;
    }
    const toml::array* a = n.as_array();
    if (!a) r.expected(n, key, "an array of scheme names, \"lecture\" or \"all\"");
    if (a->empty()) r.fail(n, key, "must name at least one scheme");
    for (std::size_t i = 0; i < a->size(); ++i) {
        const std::string k = key + "[" + std::to_string(i) + "]";
        const std::string name = r.string((*a)[i], k);
        check_no_control(r, (*a)[i], k, name);
        try {
            out.push_back(sim::find_scheme(name)->info().name);
        } catch (const InvalidInput& e) {
            r.fail((*a)[i], k, e.what());
        }
        if (std::find(out.begin(), out.end() - 1, out.back()) != out.end() - 1) {
            r.fail((*a)[i], k, "scheme '" + name + "' is listed twice");
        }
    }
    return out;
}

Simulation read_sim(const Reader& r, const Table& t) {
    r.check_keys(t, kSimKeys, "[sim]");
    Simulation s;
    if (const auto* n = t.get("schemes")) s.schemes = read_schemes(r, *n, t.key("schemes"));
    if (const auto* n = t.get("dt")) {
        s.dt = read_values(r, *n, t.key("dt"), Sign::positive, false);
        for (std::size_t i = 1; i < s.dt.size(); ++i) {
            if (std::find(s.dt.begin(), s.dt.begin() + i, s.dt[i]) != s.dt.begin() + i) {
                r.fail(*n->as_array()->get(i), t.key("dt") + "[" + std::to_string(i) + "]",
                       "dt = " + format_number(s.dt[i]) + " is listed twice");
            }
        }
    }
    if (t.get("steps") && t.get("duration")) {
        r.fail(t, "steps and duration contradict each other; give one of them");
    }
    if (const auto* n = t.get("steps")) s.steps = r.integer_at_least(*n, t.key("steps"), 0);
    if (const auto* n = t.get("duration")) {
        s.duration = r.positive(*n, t.key("duration"));
        for (const double dt : s.dt) {
            if (!(std::round(*s.duration / dt) <= kMaxSteps)) {
                r.fail(*n, t.key("duration"),
                       "duration / dt = " + format_number(*s.duration / dt) +
                           " steps is too many (at most 1e15)");
            }
        }
    }
    if (const auto* n = t.get("every")) s.every = r.integer_at_least(*n, t.key("every"), 1);
    if (const auto* n = t.get("threads")) {
        s.threads = static_cast<int>(r.integer_in(*n, t.key("threads"), 0, 4096));
    }
    if (const auto* n = t.get("memory_budget")) {
        std::optional<std::size_t> bytes;
        if (const auto* i = n->as_integer()) {
            if (i->get() > 0) bytes = static_cast<std::size_t>(i->get());
        } else if (const auto* str = n->as_string()) {
            bytes = parse_byte_size(str->get());
        } else {
            r.expected(*n, t.key("memory_budget"),
                       "a size in bytes (an integer, or a string such as \"512M\" or \"2G\")");
        }
        if (!bytes) {
            r.fail(*n, t.key("memory_budget"),
                   "expected a positive size such as 2147483648, \"512M\" or \"2G\"");
        }
        s.memory_budget = *bytes;
    }
    return s;
}

// ------------------------------------------------------------------------------------------
// [[panel]]

constexpr std::string_view kPanelKeys[] = {"kind",
                                           "repeat",
                                           "title",
                                           "schemes",
                                           "dt",
                                           "overlays",
                                           "x_limits",
                                           "y_limits",
                                           "equal_aspect",
                                           "log_y",
                                           "x_label",
                                           "y_label",
                                           "legend",
                                           "convergence_duration",
                                           "convergence_dt",
                                           "convergence_points"};

/// The canonical registry name of `name`, or empty when it is not a scheme.
std::string canonical_scheme(const std::string& name) {
    try {
        return sim::find_scheme(name)->info().name;
    } catch (const InvalidInput&) {
        return {};
    }
}

Panel read_panel(const Reader& r, const Table& t, const Scene& scene) {
    r.check_keys(t, kPanelKeys, "[[panel]]");
    Panel p;
    if (const auto* n = t.get("kind")) p.kind = r.choice(*n, t.key("kind"), kPanelKindNames);
    const std::string kind_name = "\"" + std::string(name_of(kPanelKindNames, p.kind)) + "\"";
    const auto only_with = [&](const char* key, bool allowed, const char* kinds) {
        if (const auto* n = t.get(key); n && !allowed) {
            r.fail(
                *n, t.key(key),
                std::string("only used with kind = ") + kinds + ", not with kind = " + kind_name);
        }
    };
    const bool energy_like = p.kind == PanelKind::energy || p.kind == PanelKind::convergence;
    const bool convergence = p.kind == PanelKind::convergence;
    only_with("log_y", energy_like, "\"energy\" or \"convergence\"");
    only_with("convergence_duration", convergence, "\"convergence\"");
    only_with("convergence_dt", convergence, "\"convergence\"");
    only_with("convergence_points", convergence, "\"convergence\"");

    if (const auto* n = t.get("repeat")) p.repeat = r.choice(*n, t.key("repeat"), kRepeatNames);
    if (const auto* n = t.get("title")) p.title = r.string(*n, t.key("title"));
    if (const auto* n = t.get("schemes")) {
        const toml::array* a = n->as_array();
        if (!a) r.expected(*n, t.key("schemes"), "an array of scheme names");
        if (a->empty()) {
            r.fail(*n, t.key("schemes"),
                   "must name at least one scheme (leave it out for all of sim.schemes)");
        }
        const bool any_scheme = p.kind == PanelKind::stability || convergence;
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string k = t.key("schemes") + "[" + std::to_string(i) + "]";
            const std::string name = r.string((*a)[i], k);
            check_no_control(r, (*a)[i], k, name);
            const std::string canonical = canonical_scheme(name);
            if (any_scheme) {
                try {
                    (void)sim::find_scheme(name);
                } catch (const InvalidInput& e) {
                    r.fail((*a)[i], k, e.what());
                }
            } else if (std::find(scene.sim.schemes.begin(), scene.sim.schemes.end(), canonical) ==
                       scene.sim.schemes.end()) {
                std::string list;
                for (const auto& s : scene.sim.schemes) list += (list.empty() ? "" : ", ") + s;
                r.fail((*a)[i], k, "scheme '" + name + "' is not in sim.schemes (" + list + ")");
            }
            if (std::find(p.schemes.begin(), p.schemes.end(), canonical) != p.schemes.end()) {
                r.fail((*a)[i], k, "scheme '" + name + "' is listed twice");
            }
            p.schemes.push_back(canonical);
        }
    }
    if (const auto* n = t.get("dt")) {
        p.dt = read_values(r, *n, t.key("dt"), Sign::positive, false);
        for (std::size_t i = 0; i < p.dt.size(); ++i) {
            const toml::node& e = n->is_array() ? *n->as_array()->get(i) : *n;
            const std::string k =
                n->is_array() ? t.key("dt") + "[" + std::to_string(i) + "]" : t.key("dt");
            if (std::find(scene.sim.dt.begin(), scene.sim.dt.end(), p.dt[i]) ==
                scene.sim.dt.end()) {
                r.fail(e, k,
                       "dt = " + format_number(p.dt[i]) + " is not in sim.dt (" +
                           number_list(scene.sim.dt) + ")");
            }
            if (std::find(p.dt.begin(), p.dt.begin() + i, p.dt[i]) != p.dt.begin() + i) {
                r.fail(e, k, "dt = " + format_number(p.dt[i]) + " is listed twice");
            }
        }
    }
    if (const auto* n = t.get("overlays")) {
        const toml::array* a = n->as_array();
        if (!a) r.expected(*n, t.key("overlays"), "an array of overlay names");
        const bool round_ensemble =
            scene.initial.kind == InitialKind::ring || scene.initial.kind == InitialKind::disk;
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string k = t.key("overlays") + "[" + std::to_string(i) + "]";
            const Overlay o = r.choice((*a)[i], k, kOverlayNames);
            if (o == Overlay::area && !round_ensemble) {
                r.fail((*a)[i], k,
                       "\"area\" needs a ring or disk ensemble (initial.kind = \"ring\" or "
                       "\"disk\")");
            }
            if (o == Overlay::modified_ellipse && p.kind != PanelKind::phase) {
                r.fail((*a)[i], k,
                       "\"modified-ellipse\" is only drawn on phase panels, not on kind = " +
                           kind_name);
            }
            if (std::find(p.overlays.begin(), p.overlays.end(), o) != p.overlays.end()) {
                r.fail(
                    (*a)[i], k,
                    "overlay \"" + std::string(name_of(kOverlayNames, o)) + "\" is listed twice");
            }
            p.overlays.push_back(o);
        }
    }
    if (const auto* n = t.get("x_limits")) p.x_limits = r.range(*n, t.key("x_limits"), false);
    if (const auto* n = t.get("y_limits")) p.y_limits = r.range(*n, t.key("y_limits"), false);
    p.equal_aspect = p.kind == PanelKind::phase;
    if (const auto* n = t.get("equal_aspect")) {
        p.equal_aspect = r.boolean(*n, t.key("equal_aspect"));
    }
    if (const auto* n = t.get("log_y")) p.log_y = r.boolean(*n, t.key("log_y"));
    if (const auto* n = t.get("x_label")) p.x_label = r.string(*n, t.key("x_label"));
    if (const auto* n = t.get("y_label")) p.y_label = r.string(*n, t.key("y_label"));
    if (const auto* n = t.get("legend")) p.legend = r.boolean(*n, t.key("legend"));
    if (const auto* n = t.get("convergence_duration")) {
        p.convergence_duration = r.positive(*n, t.key("convergence_duration"));
    }
    if (const auto* n = t.get("convergence_dt")) {
        const std::string k = t.key("convergence_dt");
        p.convergence_dt = r.range(*n, k, false);
        if (!(p.convergence_dt[0] > 0)) {
            r.fail(*n, k,
                   "expected [min, max] with 0 < min < max, got min = " +
                       format_number(p.convergence_dt[0]));
        }
    }
    if (const auto* n = t.get("convergence_points")) {
        p.convergence_points =
            static_cast<int>(r.integer_in(*n, t.key("convergence_points"), 2, 64));
    }
    return p;
}

// ------------------------------------------------------------------------------------------
// [animation]

constexpr std::string_view kAnimationKeys[] = {"fps",   "duration", "frames", "time_scale",
                                               "trail", "markers",  "label"};
constexpr std::int64_t kMaxFrames = 1000000;

Animation read_animation(const Reader& r, const Table& t) {
    r.check_keys(t, kAnimationKeys, "[animation]");
    Animation a;
    if (const auto* n = t.get("fps")) a.fps = r.finite_in(*n, t.key("fps"), 1, 240, " frames/s");
    if (t.get("duration") && t.get("frames")) {
        r.fail(t, "duration and frames contradict each other; give one of them");
    }
    if (const auto* n = t.get("duration")) {
        a.duration = r.positive(*n, t.key("duration"));
        if (!(*a.duration * a.fps <= static_cast<double>(kMaxFrames))) {
            r.fail(*n, t.key("duration"),
                   "duration x fps = " + format_number(*a.duration * a.fps) +
                       " frames is too many (at most 1000000)");
        }
    }
    if (const auto* n = t.get("frames"))
        a.frames = r.integer_in(*n, t.key("frames"), 1, kMaxFrames);
    if (const auto* n = t.get("time_scale")) a.time_scale = r.positive(*n, t.key("time_scale"));
    if (const auto* n = t.get("trail")) a.trail = r.positive(*n, t.key("trail"));
    if (const auto* n = t.get("markers")) a.markers = r.boolean(*n, t.key("markers"));
    if (const auto* n = t.get("label")) a.label = r.boolean(*n, t.key("label"));
    return a;
}

// ------------------------------------------------------------------------------------------
// The whole scene: what sim would reject, checked before anything runs.

/// The sim table's key a sim::RunParam is given by.
const char* run_param_key(sim::RunParam param, bool has_duration) {
    switch (param) {
        case sim::RunParam::dt:
            return "dt";
        case sim::RunParam::steps:
            return has_duration ? "duration" : "steps";
        case sim::RunParam::every:
            return "every";
        case sim::RunParam::threads:
            return "threads";
        case sim::RunParam::memory_budget:
            return "memory_budget";
    }
    return nullptr;
}

void validate_runs(const Reader& r, const Table& sim_table, const Table& initial_table,
                   const Scene& scene) {
    const double springs = state_count(scene.initial) * static_cast<double>(scene.model.m.size()) *
                           static_cast<double>(scene.model.k.size()) *
                           static_cast<double>(scene.model.c.size());
    const double budget = static_cast<double>(scene.sim.memory_budget);
    if (sim::ensemble_bytes(springs) > budget) {
        r.fail(initial_table, "an ensemble of " + format_count(springs) +
                                  " springs (initial states x m x k x c) needs " +
                                  format_bytes(sim::ensemble_bytes(springs)) +
                                  ", over the memory budget of " + format_bytes(budget) +
                                  "; use fewer initial states or parameter values, or raise "
                                  "sim.memory_budget");
    }
    double total = 0, work = 0;
    for (const double dt : scene.sim.dt) {
        const sim::RunParams p = run_params(scene, dt);
        try {
            sim::validate(p);
        } catch (const sim::InvalidRunParams& e) {
            const char* key = run_param_key(e.param, scene.sim.duration.has_value());
            if (key && sim_table.get(key))
                r.fail(*sim_table.get(key), sim_table.key(key), e.what());
            r.fail(sim_table, e.what());
        }
        try {
            sim::check_trajectory_budget(static_cast<std::size_t>(springs), p);
        } catch (const sim::InvalidRunParams& e) {
            r.fail(sim_table, std::string(e.what()) +
                                  "; record every n-th step (sim.every), or use fewer steps or "
                                  "springs, or raise the budget (sim.memory_budget) (at dt = " +
                                  format_number(dt) + ")");
        }
        const double samples = static_cast<double>(sim::Trajectory::sample_count(p.steps, p.every));
        total += static_cast<double>(scene.sim.schemes.size()) *
                 sim::Trajectory::bytes(springs, samples);
        work +=
            static_cast<double>(scene.sim.schemes.size()) * springs * static_cast<double>(p.steps);
    }
    if (work > sim::kMaxSpringSteps) {
        const char* key = scene.sim.duration ? "duration" : "steps";
        const std::string what = "the runs take " + format_number(work) +
                                 " spring-steps (springs x steps x schemes x dt), over the limit "
                                 "of 1e12; use fewer steps, springs or runs";
        if (const toml::node* n = sim_table.get(key)) r.fail(*n, sim_table.key(key), what);
        r.fail(sim_table, what);
    }
    if (total > budget) {
        const std::size_t runs = scene.sim.schemes.size() * scene.sim.dt.size();
        r.fail(sim_table,
               "the " + std::to_string(runs) + " runs (schemes x dt) need " + format_bytes(total) +
                   " for their trajectories, over the memory budget of " + format_bytes(budget) +
                   "; record every n-th step (sim.every), use fewer runs, steps or "
                   "springs, or raise sim.memory_budget");
    }
    // The ensemble of the states at the first m, k, c: every state checked by sim itself (the
    // m, k and c lists were checked value by value above).
    try {
        const std::vector<sim::PhasePoint> states = initial_states(scene);
        sim::Ensemble e =
            sim::make_ensemble(states, {scene.model.m.front()}, {scene.model.k.front()},
                               {scene.model.c.front()}, scene.sim.memory_budget);
        sim::validate(e);
    } catch (const InvalidInput& e) {
        r.fail(initial_table, e.what());
    }
}

// ------------------------------------------------------------------------------------------
// Overrides

/// "panel[0].kind" and "panel.0.kind" -> {"panel", "0", "kind"}.
std::vector<std::string> split_key_path(std::string_view path, const std::string& label) {
    std::string normal;
    for (const char ch : path) {
        if (ch == '[') {
            normal += '.';
        } else if (ch != ']') {
            normal += ch;
        }
    }
    std::vector<std::string> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t end = normal.find('.', start);
        std::string seg(trim(std::string_view(normal).substr(start, end - start)));
        if (seg.empty())
            throw InvalidInput(one_line(label + ": empty key in '" + std::string(path) + "'"));
        out.push_back(std::move(seg));
        if (end == std::string::npos) return out;
        start = end + 1;
    }
}

bool is_index(const std::string& s) {
    return !s.empty() && s.size() < 10 &&
           std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

/// The value of an override as a one-key document named by the override, so that its node
/// carries the override as its source; a value that is not TOML is a string.
toml::table parse_override_value(std::string_view value, const std::string& label) {
    const std::string text = "v = " + std::string(value);
    try {
        if (!tomlio::find_toml_hazard(text)) {  // else it is not TOML: a string
            toml::table doc = toml::parse(text, std::string_view(label));
            if (doc.size() == 1 && doc.get("v")) return doc;
        }
    } catch (const toml::parse_error&) {
    }
    try {
        return toml::parse("v = " + tomlio::toml_string(value), std::string_view(label));
    } catch (const toml::parse_error& e) {
        throw InvalidInput(one_line(label + ": " + std::string(e.description())));
    }
}

/// Moves `node` into `table[key]`.
void put(toml::table& table, const std::string& key, toml::node&& node) {
    std::move(node).visit([&](auto&& n) { table.insert_or_assign(key, std::move(n)); });
}

void put(toml::array& array, std::size_t index, toml::node&& node) {
    std::move(node).visit([&](auto&& n) {
        if (index == array.size()) {
            array.push_back(std::move(n));
        } else {
            array.replace(array.cbegin() + static_cast<std::ptrdiff_t>(index), std::move(n));
        }
    });
}

void apply_override(toml::table& root, const std::string& text) {
    const std::string label = std::string(kOverridePrefix) + text;
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos) throw InvalidInput(one_line(label + ": expected key.path=value"));
    const std::vector<std::string> path = split_key_path(trim(text.substr(0, eq)), label);
    toml::table value = parse_override_value(trim(std::string_view(text).substr(eq + 1)), label);
    toml::node* cur = &root;
    std::string at;  // the key path walked so far
    for (std::size_t i = 0; i < path.size(); ++i) {
        const std::string& seg = path[i];
        const bool last = i + 1 == path.size();
        // a missing table (or array, when indexed) is created, carrying the override's source
        toml::table fresh = parse_override_value(
            !last && is_index(path[i + 1]) ? std::string_view("[]") : std::string_view("{}"),
            label);
        toml::node& next = last ? *value.get("v") : *fresh.get("v");
        if (toml::table* t = cur->as_table()) {
            if (last || !t->get(seg)) put(*t, seg, std::move(next));
            cur = t->get(seg);
        } else if (toml::array* a = cur->as_array()) {
            if (!is_index(seg)) {
                throw InvalidInput(one_line(label + ": " + at +
                                            " is an array; expected an index, got '" + seg + "'"));
            }
            const std::size_t index = std::stoul(seg);
            if (index > a->size()) {
                throw InvalidInput(one_line(label + ": " + at + " has " +
                                            std::to_string(a->size()) + " entries; index " + seg +
                                            " is past the end"));
            }
            if (last || index == a->size()) put(*a, index, std::move(next));
            cur = a->get(index);
        } else {
            throw InvalidInput(
                one_line(label + ": " + at + " is " + type_name(*cur) + ", not a table"));
        }
        at += (at.empty() ? "" : ".") + seg;
    }
}

// ------------------------------------------------------------------------------------------

constexpr std::string_view kTopKeys[] = {"figure", "model", "initial", "sim", "panel", "animation"};

Scene convert(const Reader& r, const toml::table& root, const std::filesystem::path& source) {
    for (auto&& [k, v] : root) {
        if (std::find(std::begin(kTopKeys), std::end(kTopKeys), k.str()) != std::end(kTopKeys)) {
            continue;
        }
        const toml::source_region& reg = k.source().path ? k.source() : v.source();
        r.fail(reg, shown_key(k.str()),
               std::string(v.is_table() ? "unknown table" : "unknown key") +
                   " (allowed at the top level: [figure], [model], [initial], [sim], [[panel]], "
                   "[animation])");
    }
    Scene scene;
    scene.source = source;
    scene.figure = read_figure(r, r.table(root.get("figure"), "figure"));
    scene.model = read_model(r, r.table(root.get("model"), "model"));
    const Table initial = r.table(root.get("initial"), "initial");
    scene.initial = read_initial(r, initial, scene.model);
    const Table sim_table = r.table(root.get("sim"), "sim");
    scene.sim = read_sim(r, sim_table);
    if (const toml::node* n = root.get("panel")) {
        const toml::array* a = n->as_array();
        if (!a || !a->is_array_of_tables()) {
            if (!(a && a->empty())) r.expected(*n, "panel", "an array of tables ([[panel]])");
        }
        for (std::size_t i = 0; i < a->size(); ++i) {
            const Table t{(*a)[i].as_table(), "panel[" + std::to_string(i) + "]"};
            scene.panels.push_back(read_panel(r, t, scene));
        }
    }
    if (const toml::node* n = root.get("animation")) {
        scene.animation = read_animation(r, r.table(n, "animation"));
    }
    validate_runs(r, sim_table, initial, scene);
    return scene;
}

}  // namespace

Scene parse_scene(std::string_view toml_text, const std::filesystem::path& source,
                  const std::vector<std::string>& overrides) {
    const std::string name = source.empty() ? "<string>" : source.string();
    if (const std::optional<tomlio::TomlHazard> h = tomlio::find_toml_hazard(toml_text)) {
        throw InvalidInput(one_line(name + ":" + std::to_string(h->line) + ":" +
                                    std::to_string(h->column) + ": " + h->what));
    }
    toml::table root;
    try {
        root = toml::parse(toml_text, std::string_view(name));
    } catch (const toml::parse_error& e) {
        throw InvalidInput(one_line(where(e.source(), name) + ": " + std::string(e.description())));
    }
    try {
        for (const std::string& o : overrides) apply_override(root, o);
        return convert(Reader(name), root,
                       source.empty() ? std::filesystem::path("<string>") : source);
    } catch (const InvalidInput& e) {
        // keys and overrides may hold any character; the message stays one line
        throw InvalidInput(one_line(e.what()));
    }
}

}  // namespace phasespace::scene

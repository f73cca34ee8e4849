// [model]: the springs' parameters, each a value, a list or a lin/log range.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/format.h"
#include "scene/parse_impl.h"
#include "sim/force.h"

namespace phasespace::scene::detail {
namespace {

constexpr std::int64_t kMaxValues = std::int64_t{1} << 20;  ///< values of one model parameter

constexpr std::string_view kModelKeys[] = {"m", "k", "c", "force", "params", "drive"};
constexpr std::string_view kDriveKeys[] = {"F0", "Omega"};
constexpr std::string_view kRangeKeys[] = {"lin", "log"};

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

}  // namespace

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

namespace {

/// [model] force, params and drive into `m`, validated by building the law.
void read_force(const Reader& r, const Table& t, Model& m) {
    const toml::node* force = t.get("force");
    if (force != nullptr) m.force = r.string(*force, t.key("force"));
    if (const auto* n = t.get("params")) {
        const Table p = r.table(n, t.key("params"));
        for (auto&& [k, v] : *p.t) {
            const std::string name(k.str());
            m.params.emplace_back(name, read_values(r, v, p.key(shown_key(name)), Sign::any, true));
        }
    }
    const toml::node* drive = t.get("drive");
    if (drive != nullptr) {
        const Table d = r.table(drive, t.key("drive"));
        r.check_keys(d, kDriveKeys, t.key("drive"));
        for (std::string_view key : kDriveKeys) {
            const toml::node* n = d.get(key);
            if (n == nullptr) r.fail(d, "needs both F0 [N] and Omega [1/s]");
            m.params.emplace_back(std::string(key),
                                  read_values(r, *n, d.key(key), Sign::any, true));
        }
        m.drive = true;
    }
    sim::ForcePtr law;
    try {
        law = m.force_law();
    } catch (const sim::ExpressionError& e) {
        r.fail(*force, t.key("force"), e.what());
    } catch (const InvalidInput& e) {
        const toml::node* params = t.get("params");
        const toml::node* where = drive != nullptr && !sim::is_force_preset(m.force) ? drive
                                  : params != nullptr                                ? params
                                                                                     : force;
        const char* key = where == drive ? "drive" : where == params ? "params" : "force";
        r.fail(*where, t.key(key), e.what());
    }
    if (!law) {
        if (!m.params.empty()) {
            r.fail(*t.get("params"), t.key("params"),
                   "the linear force -k q - c v has no parameters (give force = a preset or an "
                   "expression)");
        }
        return;
    }
    // every given parameter is one of the law's
    for (const auto& [name, values] : m.params) {
        bool known = false;
        std::string allowed;
        for (const sim::ForceParam& p : law->params()) {
            known |= p.name == name;
            allowed += (allowed.empty() ? "" : ", ") + p.name;
        }
        if (!known) {
            r.fail(*t.get("params"), t.key("params." + shown_key(name)),
                   "unknown parameter for force " + law->name() +
                       " (allowed: " + (allowed.empty() ? std::string("none") : allowed) + ")");
        }
    }
    // an expression's names need values
    for (const sim::ForceParam& p : law->params()) {
        bool given = false;
        for (const auto& [name, values] : m.params) given |= name == p.name;
        if (!given && law->preset() == sim::ForcePreset::expression) {
            r.fail(*force, t.key("force"), "parameter " + p.name + " has no value in params");
        }
    }
}

}  // namespace

Model read_model(const Reader& r, const Table& t) {
    r.check_keys(t, kModelKeys, "[model]");
    Model m;
    read_force(r, t, m);
    const bool general = m.force != "linear" || m.drive;
    if (const auto* n = t.get("m")) m.m = read_values(r, *n, t.key("m"), Sign::positive, true);
    if (const auto* n = t.get("k"))
        m.k = read_values(r, *n, t.key("k"), general ? Sign::any : Sign::positive, true);
    if (const auto* n = t.get("c")) m.c = read_values(r, *n, t.key("c"), Sign::non_negative, true);
    return m;
}

}  // namespace phasespace::scene::detail

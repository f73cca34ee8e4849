// [model]: the springs' parameters, each a value, a list or a lin/log range.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/format.h"
#include "scene/parse_impl.h"

namespace phasespace::scene::detail {
namespace {

constexpr std::int64_t kMaxValues = std::int64_t{1} << 20;  ///< values of one model parameter

constexpr std::string_view kModelKeys[] = {"m", "k", "c"};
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

Model read_model(const Reader& r, const Table& t) {
    r.check_keys(t, kModelKeys, "[model]");
    Model m;
    if (const auto* n = t.get("m")) m.m = read_values(r, *n, t.key("m"), Sign::positive, true);
    if (const auto* n = t.get("k")) m.k = read_values(r, *n, t.key("k"), Sign::positive, true);
    if (const auto* n = t.get("c")) m.c = read_values(r, *n, t.key("c"), Sign::non_negative, true);
    return m;
}

}  // namespace phasespace::scene::detail

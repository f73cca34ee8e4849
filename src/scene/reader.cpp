// The node readers of scene files: each value checked where it is read.

#include "scene/reader.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/text.h"

namespace phasespace::scene::detail {

std::string shown_key(std::string_view key) {
    if (key.size() <= 64) return std::string(key);
    return std::string(key.substr(0, 48)) + "... (" + std::to_string(key.size()) + " characters)";
}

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

void Reader::fail(const toml::source_region& r, const std::string& key,
                  const std::string& what) const {
    // the whole message one line: keys and override labels may hold NUL and control bytes,
    // and a NUL would end what() early
    throw InvalidInput(one_line(where(r, source_) + ": " + (key.empty() ? "" : key + ": ") + what));
}

void Reader::check_keys(const Table& t, std::span<const std::string_view> allowed,
                        const std::string& table_name) const {
    if (!t.t) return;
    for (auto&& [k, v] : *t.t) {
        if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
        const toml::source_region& r = k.source().path ? k.source() : v.source();
        fail(r, t.key(shown_key(k.str())),
             "unknown key (allowed in " + table_name + ": " + join(allowed) + ")");
    }
}

Table Reader::table(const toml::node* n, const std::string& key) const {
    if (!n) return {nullptr, key};
    if (!n->is_table()) expected(*n, key, "a table");
    return {n->as_table(), key};
}

double Reader::number(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) return f->get();
    expected(n, key, "a number");
}

double Reader::finite(const toml::node& n, const std::string& key) const {
    const double x = number(n, key);
    if (!std::isfinite(x)) fail(n, key, "must be finite, got " + format_number(x));
    return x;
}

double Reader::finite_in(const toml::node& n, const std::string& key, double lo, double hi,
                         const std::string& unit) const {
    const double x = finite(n, key);
    if (!(x >= lo && x <= hi)) {
        fail(n, key,
             "must be between " + format_number(lo) + " and " + format_number(hi) + unit +
                 ", got " + format_number(x));
    }
    return x;
}

double Reader::positive(const toml::node& n, const std::string& key) const {
    const double x = finite(n, key);
    if (!(x > 0)) fail(n, key, "must be > 0, got " + format_number(x));
    return x;
}

std::int64_t Reader::integer(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return i->get();
    expected(n, key, "an integer");
}

std::int64_t Reader::integer_in(const toml::node& n, const std::string& key, std::int64_t lo,
                                std::int64_t hi, const std::string& unit) const {
    const std::int64_t x = integer(n, key);
    if (x < lo || x > hi) {
        fail(n, key,
             "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + unit +
                 ", got " + std::to_string(x));
    }
    return x;
}

std::int64_t Reader::integer_at_least(const toml::node& n, const std::string& key,
                                      std::int64_t lo) const {
    const std::int64_t x = integer(n, key);
    if (x < lo) fail(n, key, "must be >= " + std::to_string(lo) + ", got " + std::to_string(x));
    return x;
}

bool Reader::boolean(const toml::node& n, const std::string& key) const {
    if (const auto* b = n.as_boolean()) return b->get();
    expected(n, key, "a boolean (true or false)");
}

std::string Reader::string(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (!s) expected(n, key, "a string");
    // a 10 MB title took 3 GB to lay out: text is bounded where it is read
    if (s->get().size() > kMaxStringBytes) {
        fail(n, key,
             "a string of " + std::to_string(s->get().size()) + " bytes, over the limit of " +
                 std::to_string(kMaxStringBytes));
    }
    return s->get();
}

std::array<double, 2> Reader::pair(const toml::node& n, const std::string& key,
                                   const std::string& form) const {
    const toml::array* a = n.as_array();
    if (!a || a->size() != 2) {
        fail(n, key,
             "expected an array of two numbers " + form + ", got " +
                 (a ? "an array of " + std::to_string(a->size()) : type_name(n)));
    }
    return {finite((*a)[0], key + "[0]"), finite((*a)[1], key + "[1]")};
}

std::array<double, 2> Reader::range(const toml::node& n, const std::string& key,
                                    bool allow_equal) const {
    const auto r = pair(n, key, "[min, max]");
    if (!(r[0] < r[1] || (allow_equal && r[0] == r[1]))) {
        fail(n, key,
             std::string("expected [min, max] with min ") + (allow_equal ? "<=" : "<") +
                 " max, got [" + format_number(r[0]) + ", " + format_number(r[1]) + "]");
    }
    return r;
}

}  // namespace phasespace::scene::detail

// [sim]: the schemes, time steps and run length.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "core/text.h"
#include "scene/parse_impl.h"
#include "sim/registry.h"

namespace phasespace::scene::detail {
namespace {

constexpr double kMaxSteps = 1e15;  ///< steps computed from a duration

constexpr std::string_view kSimKeys[] = {"schemes",
                                         "dt",
                                         "steps",
                                         "duration",
                                         "every",
                                         "threads",
                                         "memory_budget",
                                         "work_budget",
                                         "output_budget",
                                         "newton_tolerance",
                                         "newton_iterations"};

/// A size in bytes: a positive integer or a string such as "512M".
std::size_t read_size(const Reader& r, const toml::node& n, const std::string& key) {
    std::optional<std::size_t> bytes;
    if (const auto* i = n.as_integer()) {
        if (i->get() > 0) bytes = static_cast<std::size_t>(i->get());
    } else if (const auto* str = n.as_string()) {
        bytes = parse_byte_size(str->get());
    } else {
        r.expected(n, key, "a size in bytes (an integer, or a string such as \"512M\" or \"2G\")");
    }
    if (!bytes) r.fail(n, key, "expected a positive size such as 2147483648, \"512M\" or \"2G\"");
    return *bytes;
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

}  // namespace

void check_no_control(const Reader& r, const toml::node& n, const std::string& key,
                      const std::string& names) {
    if (std::any_of(names.begin(), names.end(),
                    [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f; })) {
        r.fail(n, key, "unknown scheme '" + names + "' (scheme names hold no control characters)");
    }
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
    if (const auto* n = t.get("newton_tolerance")) {
        s.newton_tolerance = r.finite(*n, t.key("newton_tolerance"));
        if (!(s.newton_tolerance > 0 && s.newton_tolerance < 1))
            r.fail(*n, t.key("newton_tolerance"), "must be > 0 and < 1");
    }
    if (const auto* n = t.get("newton_iterations")) {
        s.newton_iterations =
            static_cast<int>(r.integer_in(*n, t.key("newton_iterations"), 1, 10000));
    }
    if (const auto* n = t.get("memory_budget"))
        s.memory_budget = read_size(r, *n, t.key("memory_budget"));
    if (const auto* n = t.get("output_budget"))
        s.output_budget = read_size(r, *n, t.key("output_budget"));
    if (const auto* n = t.get("work_budget")) s.work_budget = r.positive(*n, t.key("work_budget"));
    return s;
}

}  // namespace phasespace::scene::detail

#include "sim/registry.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "sim/schemes/backward_euler.h"
#include "sim/schemes/butcher.h"
#include "sim/schemes/forward_euler.h"
#include "sim/schemes/heun.h"
#include "sim/schemes/implicit_midpoint.h"
#include "sim/schemes/midpoint.h"
#include "sim/schemes/ralston.h"
#include "sim/schemes/rk3.h"
#include "sim/schemes/rk4.h"
#include "sim/schemes/symplectic_euler.h"
#include "sim/schemes/symplectic_euler_q.h"
#include "sim/schemes/velocity_verlet.h"
#include "sim/schemes/yoshida4.h"

namespace phasespace::sim {
namespace {

SchemePtr borrow(const Scheme& s) { return SchemePtr(SchemePtr{}, &s); }

SchemePtr tableau(std::string name, std::string title, std::string_view spec, int color_slot = -1) {
    return make_explicit_runge_kutta(std::move(name), std::move(title), parse_butcher_tableau(spec),
                                     color_slot);
}

const std::vector<SchemePtr>& registry() {
    static const std::vector<SchemePtr> schemes = {
        borrow(forward_euler()),
        borrow(heun()),
        borrow(rk4()),
        borrow(backward_euler()),
        borrow(symplectic_euler()),
        borrow(symplectic_euler_q()),
        borrow(velocity_verlet()),
        borrow(implicit_midpoint()),
        borrow(midpoint()),
        borrow(ralston()),
        borrow(rk3()),
        borrow(yoshida4()),
        tableau("rk38", "RK4 3/8-rule", "1/3;-1/3,1;1,-1,1:1/8,3/8,3/8,1/8", 12),
    };
    return schemes;
}

constexpr std::size_t kLectureSchemes = 5;
constexpr std::string_view kTableauPrefix = "tableau:";

std::string known_names() {
    std::string names;
    for (const SchemePtr& s : registry()) names += (names.empty() ? "" : ", ") + s->info().name;
    return names + ", tableau:A-rows:b";
}

}  // namespace

std::span<const SchemePtr> builtin_schemes() { return registry(); }

std::span<const SchemePtr> lecture_schemes() {
    return std::span(registry()).first(kLectureSchemes);
}

SchemePtr find_scheme(std::string_view name) {
    for (const SchemePtr& s : registry()) {
        if (s->info().name == name) return s;
    }
    if (name.starts_with(kTableauPrefix)) {
        const std::string_view spec = name.substr(kTableauPrefix.size());
        return tableau(std::string(name), "RK tableau " + std::string(spec), spec);
    }
    throw InvalidInput("unknown scheme '" + std::string(name) + "' (known: " + known_names() + ")");
}

std::vector<SchemePtr> parse_scheme_list(std::string_view list) {
    if (list == "all") return registry();
    if (list == "lecture") {
        const auto five = lecture_schemes();
        return {five.begin(), five.end()};
    }
    std::vector<SchemePtr> out;
    std::size_t start = 0;
    while (start <= list.size()) {
        std::size_t end = list.find(',', start);
        // a tableau spec contains commas: it runs to the end of the list
        if (list.substr(start).starts_with(kTableauPrefix)) end = std::string_view::npos;
        const std::string_view name = list.substr(start, end - start);
        if (name.empty())
            throw InvalidInput("empty scheme name in list '" + std::string(list) + "'");
        SchemePtr s = find_scheme(name);
        const bool duplicate = std::any_of(out.begin(), out.end(), [&](const SchemePtr& o) {
            return o->info().name == s->info().name;
        });
        if (duplicate) throw InvalidInput("scheme '" + std::string(name) + "' is listed twice");
        out.push_back(std::move(s));
        if (end == std::string_view::npos) break;
        start = end + 1;
    }
    return out;
}

}  // namespace phasespace::sim

// [initial]: the initial states, with the keys each kind uses.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/format.h"
#include "scene/names.h"
#include "scene/parse_impl.h"
#include "sim/initial_conditions.h"

namespace phasespace::scene::detail {
namespace {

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
    std::vector<std::string_view> names;
    for (const auto& [kind, name] : kInitialKindNames) {
        if (kinds & bit(kind)) names.push_back(name);
    }
    return quoted_list(names);
}

}  // namespace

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
                           std::string(kInitialKindNames.name_of(in.kind)) + "\"");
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
        in.radius_v = sim::default_radius_v(in.radius, model.m.front(), model.k.front());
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

}  // namespace phasespace::scene::detail

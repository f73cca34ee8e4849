#include "animation/frame_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "analysis/energy.h"
#include "core/error.h"
#include "scene/cost.h"
#include "sim/registry.h"
#include "sim/run.h"

namespace phasespace::animation {

double FramePlan::time(std::int64_t k) const {
    // k * time_scale is exact for the scales one writes (3.75, 0.5, 2) and k < 2^40: one
    // rounding, in the division, so that 80 * 3.75 / 15 is 20 exactly
    return std::min(static_cast<double>(k) * time_scale / fps, run_end);
}

FramePlan plan_frames(const scene::Scene& s) {
    const scene::Animation a = s.animation.value_or(scene::Animation{});
    FramePlan plan;
    plan.fps = a.fps;
    plan.time_scale = a.time_scale;
    for (const double dt : s.sim.dt) {
        plan.run_end =
            std::max(plan.run_end, static_cast<double>(scene::run_params(s, dt).steps) * dt);
    }
    plan.frames = scene::animation_frames(s);  // the cost model's count (scene/cost.h)
    return plan;
}

scene::Scene animation_scene(scene::Scene s) {
    if (!s.animation) s.animation = scene::Animation{};
    const double end = plan_frames(s).run_end;
    for (scene::Panel& p : s.panels) {
        const bool in_time =
            p.kind == scene::PanelKind::energy || p.kind == scene::PanelKind::position;
        if (in_time && !p.x_limits && end > 0) p.x_limits = std::array<double, 2>{0, end};
    }
    return s;
}

namespace {

/// The largest E / E_0 (at most 3) of spring 0 of `spring` at any step of the run `params`
/// describes under `scheme`, stepped in pieces of 4096 steps until the run ends or reaches 3.
double highest_energy_ratio(const sim::Scheme& scheme, const sim::Ensemble& spring,
                            sim::RunParams params) {
    const double m = spring.m[0], k = spring.k[0];
    const double e0 = analysis::energy(m, k, spring.q[0], spring.v[0]);
    const std::int64_t total = params.steps;
    params.every = 1;
    sim::Ensemble e = spring;
    sim::Trajectory t;
    double hi = 0;
    for (std::int64_t done = 0; done < total && hi < 3;) {
        params.steps = std::min<std::int64_t>(4096, total - done);
        sim::run(scheme, e, params, &t);
        for (std::size_t smp = 1; smp < t.samples(); ++smp) {
            const double y = analysis::energy(m, k, t.q(0, smp), t.v(0, smp)) / e0;
            if (std::isfinite(y)) hi = std::max(hi, std::min(y, 3.0));
        }
        done += params.steps;
    }
    return hi;
}

}  // namespace

scene::Scene with_energy_limits(scene::Scene s) {
    // the ensemble (10^7 springs: seconds) only for an energy panel that needs its limits
    if (std::none_of(s.panels.begin(), s.panels.end(), [](const scene::Panel& p) {
            return p.kind == scene::PanelKind::energy && !p.y_limits && !p.log_y;
        }))
        return s;
    const sim::Ensemble all = scene::make_ensemble(s);
    if (all.size() == 0) return s;
    // the time panels show the first spring only
    sim::Ensemble first;
    for (auto [to, from] :
         {std::pair{&first.q, &all.q}, std::pair{&first.v, &all.v}, std::pair{&first.m, &all.m},
          std::pair{&first.k, &all.k}, std::pair{&first.c, &all.c}})
        to->push_back(from->front());
    const double e0 = analysis::energy(first.m[0], first.k[0], first.q[0], first.v[0]);
    std::map<std::pair<std::string, double>, double> highest;  // per run: max E / E_0, <= 3
    const auto run_high = [&](const std::string& name, double dt) {
        const auto key = std::pair{name, dt};
        if (const auto it = highest.find(key); it != highest.end()) return it->second;
        return highest[key] =
                   highest_energy_ratio(*sim::find_scheme(name), first, scene::run_params(s, dt));
    };
    for (scene::Panel& p : s.panels) {
        if (p.kind != scene::PanelKind::energy || p.y_limits || p.log_y || !(e0 > 0)) continue;
        double hi = 1.05;
        for (const std::string& name : p.schemes.empty() ? s.sim.schemes : p.schemes)
            for (const double dt : p.dt.empty() ? s.sim.dt : p.dt)
                hi = std::max(hi, run_high(name, dt));
        p.y_limits = std::array<double, 2>{0, hi * 1.05};
    }
    return s;
}

std::string frame_name(std::int64_t k, std::int64_t frames) {
    const std::size_t digits = std::max<std::size_t>(5, std::to_string(frames).size());
    std::string number = std::to_string(k + 1);
    if (number.size() < digits) number.insert(0, digits - number.size(), '0');
    return "frame_" + number + ".png";
}

std::vector<std::filesystem::path> frame_files(const std::filesystem::path& folder) {
    std::vector<std::pair<long long, std::filesystem::path>> found;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = e.path().filename().string();
        if (name.size() < 11 || name.rfind("frame_", 0) != 0 ||
            name.substr(name.size() - 4) != ".png")
            continue;
        const std::string digits = name.substr(6, name.size() - 10);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
            digits.size() > 18)
            continue;
        found.emplace_back(std::stoll(digits), e.path());
    }
    if (ec) throw InvalidInput("--from-frames " + folder.string() + ": " + ec.message());
    std::sort(found.begin(), found.end());
    for (std::size_t i = 0; i < found.size(); ++i) {
        if (found[i].first != static_cast<long long>(i) + found.front().first) {
            throw InvalidInput("--from-frames " + folder.string() + ": frame " +
                               std::to_string(static_cast<long long>(i) + found.front().first) +
                               " is missing (the frames must be numbered without gaps)");
        }
    }
    if (found.empty())
        throw InvalidInput("--from-frames " + folder.string() + ": no frame_NNNNN.png files");
    std::vector<std::filesystem::path> out;
    for (auto& [n, path] : found) out.push_back(std::move(path));
    return out;
}

}  // namespace phasespace::animation

// [animation]: how `phasespace animate` turns the run into frames.

#include <cstdint>
#include <string>

#include "core/format.h"
#include "scene/parse_impl.h"

namespace phasespace::scene::detail {
namespace {

constexpr std::string_view kAnimationKeys[] = {"fps",   "duration", "frames", "time_scale",
                                               "trail", "markers",  "label"};
constexpr std::int64_t kMaxFrames = 1000000;

}  // namespace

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

}  // namespace phasespace::scene::detail

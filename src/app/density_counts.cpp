#include "app/density_counts.h"

#include <cstring>
#include <span>

#include "app/sample_output.h"
#include "core/bounded_read.h"
#include "core/check.h"
#include "core/error.h"
#include "figure/density_stream.h"
#include "figure/runs.h"
#include "figure/scene_figure.h"
#include "io/atomic_file.h"
#include "io/npy.h"
#include "io/png.h"
#include "plot/figure.h"

namespace phasespace::app {
namespace {

const std::vector<io::NpyField> kCountFields = {{"count", "<u4"}};

/// The largest counts file read: 2^28 bins (a 16384^2 panel).
constexpr std::size_t kMaxCountBytes = (std::size_t{1} << 28) * 4 + 4096;

void write_counts(const std::filesystem::path& out, const std::vector<std::uint32_t>& counts) {
    std::string bytes = io::npy_header(kCountFields, counts.size());
    const std::size_t head = bytes.size();
    bytes.resize(head + counts.size() * 4);
    for (std::size_t i = 0; i < counts.size(); ++i) {
        const std::uint32_t c = counts[i];
        const unsigned char le[4] = {
            static_cast<unsigned char>(c), static_cast<unsigned char>(c >> 8),
            static_cast<unsigned char>(c >> 16), static_cast<unsigned char>(c >> 24)};
        std::memcpy(bytes.data() + head + 4 * i, le, 4);
    }
    io::write_file_atomic(out, std::as_bytes(std::span(bytes.data(), bytes.size())));
}

std::vector<std::uint32_t> read_counts(const std::filesystem::path& in) {
    const std::string bytes = read_bounded(in, BoundedRead{.what = "density counts",
                                                           .cap = kMaxCountBytes,
                                                           .header_bytes = 0,
                                                           .cap_from_header = {}});
    const io::NpyHeader h = io::npy_parse_header(bytes, in);
    if (h.descr != "[('count', '<u4')]")
        throw ReadError(in.string() +
                        ": not density counts (a structured array of one field, "
                        "count '<u4'; its dtype is " +
                        h.descr + ")");
    if (bytes.size() != h.header_bytes + h.records * 4)
        throw ReadError(in.string() + ": " + std::to_string(bytes.size() - h.header_bytes) +
                        " data bytes for " + std::to_string(h.records) + " counts");
    std::vector<std::uint32_t> out(h.records);
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + h.header_bytes);
    for (std::size_t i = 0; i < out.size(); ++i, p += 4)
        out[i] = p[0] | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
                 (std::uint32_t{p[3]} << 24);
    return out;
}

/// The layout of `fig` as `renderer` draws `scene`.
plot::FigureLayout layout_of(figure::SceneRenderer& renderer, const scene::Scene& s,
                             const plot::Figure& fig) {
    render::Canvas& canvas = renderer.canvas_for(s);
    return plot::layout_figure(fig, figure::scene_theme(s), canvas.font(), s.figure.width,
                               s.figure.height);
}

}  // namespace

void check_density_shardable(const scene::Scene& s, const std::string& flag) {
    if (s.animation) throw InvalidInput(flag + ": " + s.source.string() + " is an animation");
    for (std::size_t i = 0; i < s.panels.size(); ++i) {
        const scene::Panel& p = s.panels[i];
        const std::string name =
            flag + ": panel " + std::to_string(i + 1) + " of " + s.source.string();
        if (p.kind != scene::PanelKind::phase || p.draw != scene::Draw::density)
            throw InvalidInput(name + " is not a phase panel with draw = \"density\"");
        if (!p.x_limits || !p.y_limits)
            throw InvalidInput(name +
                               " needs x_limits and y_limits (the window may not depend "
                               "on the springs of a shard)");
        if (!p.overlays.empty() || p.color_by != scene::ColorBy::none)
            throw InvalidInput(name + " has overlays or color_by, which need every spring");
    }
}

void write_density_counts(figure::SceneRenderer& renderer, const scene::Scene& s,
                          const std::string& springs, const std::filesystem::path& out,
                          core::StopToken stop) {
    check_density_shardable(s, "--density-counts");
    figure::StreamOptions options;
    options.stop = stop;
    options.undone = out.string() + " was not written";
    if (!springs.empty()) {
        // the ensemble's size counted, not built: the stream builds it once
        const auto n = static_cast<std::size_t>(scene::state_count(s) * s.model.combinations());
        const SpringSlice slice = parse_spring_slice(springs, n);
        options.first_spring = slice.begin, options.end_spring = slice.end;
    }
    render::Canvas& canvas = renderer.canvas_for(s);
    const figure::StreamedStill still =
        figure::stream_still(s, canvas.font(), canvas.scale(), std::move(options));
    std::vector<std::uint32_t> counts;
    for (const plot::Panel& p : still.figure.figure.panels) {
        if (!p.density) continue;
        PHASESPACE_CHECK(p.density->counts.has_value());
        counts.insert(counts.end(), p.density->counts->counts.begin(),
                      p.density->counts->counts.end());
    }
    stop.throw_if_requested(options.undone);
    write_counts(out, counts);
}

void render_density_from(figure::SceneRenderer& renderer, const scene::Scene& s,
                         const std::filesystem::path& in, const std::filesystem::path& dest) {
    check_density_shardable(s, "--density-from");
    const std::vector<std::uint32_t> counts = read_counts(in);
    figure::SimulateOptions options;
    options.end_spring = 1;
    std::vector<sim::BatchRun> runs;
    figure::simulate_scene(s, runs, options);
    figure::SceneFigure fig = figure::build_scene_figure(s, runs);
    const plot::FigureLayout layout = layout_of(renderer, s, fig.figure);
    const float scale = renderer.canvas_for(s).scale();
    std::size_t at = 0;
    for (std::size_t i = 0; i < fig.figure.panels.size(); ++i) {
        plot::Panel& p = fig.figure.panels[i];
        if (!p.density) continue;
        plot::DensityGrid g = plot::density_shape(layout.panels[i], scale);
        g.counts.resize(static_cast<std::size_t>(g.width) * g.height);
        if (counts.size() - at < g.counts.size())
            throw InvalidInput("--density-from " + in.string() + ": " +
                               std::to_string(counts.size()) + " counts, too few for the panels");
        std::copy_n(counts.begin() + static_cast<std::ptrdiff_t>(at), g.counts.size(),
                    g.counts.begin());
        at += g.counts.size();
        p.density->points.clear();
        p.density->counts = std::move(g);
    }
    if (at != counts.size())
        throw InvalidInput("--density-from " + in.string() + ": " + std::to_string(counts.size()) +
                           " counts for panels of " + std::to_string(at) + " bins");
    io::write_png(dest, renderer.render_figure(s, fig.figure));
}

void sum_density_counts(const std::vector<std::string>& shards, const std::filesystem::path& out) {
    std::vector<std::uint32_t> sum;
    for (std::size_t k = 0; k < shards.size(); ++k) {
        const std::vector<std::uint32_t> c = read_counts(shards[k]);
        if (k == 0) sum.assign(c.size(), 0);
        if (c.size() != sum.size())
            throw InvalidInput("merge --density: " + shards[k] + " holds " +
                               std::to_string(c.size()) + " counts, " + shards[0] + " " +
                               std::to_string(sum.size()));
        for (std::size_t i = 0; i < c.size(); ++i) sum[i] += c[i];
    }
    write_counts(out, sum);
}

}  // namespace phasespace::app

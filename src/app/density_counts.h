#pragma once
// Density panels sharded by springs: `render --springs A:B --density-counts FILE.npy` writes
// the counts a slice of the ensemble puts in each density panel, `merge --density` sums the
// shards' counts, and `render --density-from FILE.npy` draws the figure from the summed counts
// (the same bytes as the single run's figure). The NPY is a 1-D structured array with one
// field, count ('<u4'): the density panels' bins one after the other in panel order, each
// row-major with its top row first (plot::DensityGrid).

#include <filesystem>
#include <string>
#include <vector>

#include "core/stop.h"
#include "figure/render.h"
#include "scene/scene.h"

namespace phasespace::app {

/// Throws InvalidInput (naming `flag`) unless every panel of `scene` can be drawn from summed
/// counts: phase panels with draw = "density", x_limits and y_limits, no overlays and no
/// color_by (what depends on every spring), and no animation.
void check_density_shardable(const scene::Scene& scene, const std::string& flag);

/// Steps springs `springs` ("A:B" as simulate --springs; empty: all) of `scene` and writes the
/// counts of its density panels to `out` (claimed and written atomically), streamed
/// (figure::stream_still: no trajectory). Once `stop` asks to stop (seen between tiles of
/// springs), throws core::Interrupted and writes nothing.
void write_density_counts(figure::SceneRenderer& renderer, const scene::Scene& scene,
                          const std::string& springs, const std::filesystem::path& out,
                          core::StopToken stop = {});

/// The figure of `scene` with its density panels drawn from the counts in `counts` (as
/// write_density_counts or merge --density wrote them), written as a PNG to `dest`. Only the
/// scene's first spring is stepped (for nothing the figure shows).
void render_density_from(figure::SceneRenderer& renderer, const scene::Scene& scene,
                         const std::filesystem::path& counts, const std::filesystem::path& dest);

/// The sum of the shards' counts (same length) written to `out` ('-': standard output).
void sum_density_counts(const std::vector<std::string>& shards, const std::filesystem::path& out);

}  // namespace phasespace::app

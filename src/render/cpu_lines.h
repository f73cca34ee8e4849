#pragma once
// The CPU path for large batches of opaque solid polylines (no dashes, round caps and joins):
// the same geometry as shaders/polyline.geom (each segment's capsule, cut on the joint's
// bisector at gentle joints so that a pixel there is shaded once, by the nearer segment) and
// the same coverage as shaders/polyline.frag (a 1 px box across the line), blended "over"
// in draw order straight into the framebuffer's premultiplied RGBA8 pixels.
//
// Why: on llvmpipe every segment costs two triangles of set-up and binning and a fragment
// shader call per 4 x 4 block it touches; a thousand dense orbits spend most of a figure's
// time there (tests/benchmarks/render_bench.cpp: Render/cpu_lines, Render/orbits). Here a
// segment costs a few short rows of arithmetic.
//
// Rows are cut into bands that threads take in turn; every pixel is computed by one thread
// from the segments in draw order, so the bytes do not depend on the thread count.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace phasespace::render {

/// A polyline vertex as the Canvas records it and the GL line shaders read it.
struct LineVertex {
    glm::vec2 pos;        ///< output px, origin top-left, y down
    std::uint32_t color;  ///< straight-alpha RGBA8, r in the lowest byte
    float arc;            ///< arc length from the polyline's start, px
    glm::vec4 style;      ///< half width, dash, gap (px), cap (LineCap as a number)
};
static_assert(sizeof(LineVertex) == 32);

/// One polyline: vertices [first, first + count) of the vertex array, laid out as a line strip
/// with adjacency (its first and last points repeated), so it has count - 3 segments.
struct LineRange {
    std::size_t first;
    std::size_t count;
};

class CpuLines {
  public:
    /// Rows per band: the unit of work of one thread.
    static constexpr int band_rows = 32;

    /// Blends the polylines `lines` of `vertices` (opaque colours, solid, round caps; other
    /// vertices are drawn as if they were) over `pixels`: premultiplied RGBA8, width x height,
    /// rows bottom-up as glReadPixels gives them. threads <= 0: all cores.
    void draw(std::span<const LineVertex> vertices, std::span<const LineRange> lines,
              std::span<std::uint8_t> pixels, int width, int height, int threads = 0);

  private:
    std::vector<std::uint32_t> bin_start_;  // per band: where its segments start in entries_
    std::vector<std::uint32_t> entries_;    // segments (index of their first vertex) by band
};

}  // namespace phasespace::render

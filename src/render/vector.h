#pragma once
// The vector back end: a Canvas's draw list (draw_list.h) drawn through cairo onto PDF or SVG
// pages, beside the GL one that draws it into pixels. The same primitives at the same places:
// polylines with their widths, caps, dashes and per-vertex colours (round joins), markers of
// every shape, rectangles, even-odd polygons, text as real text (the font's outlines, embedded
// as a subset, selectable and searchable) at the pens the layout gives the atlas quads. A
// region (Canvas::begin_region: a panel's fills and series) with many segments is drawn as one
// image at the canvas' output resolution instead, as matplotlib's `rasterized=True`.
//
// Nothing of PDF or SVG is written here: cairo writes the files; the bytes depend on the draws
// only (no creation date unless VectorParams::creation_time says so).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "text/font.h"

namespace phasespace::render {

class DrawList;

enum class VectorFormat { pdf, svg };

/// The document's settings.
struct VectorParams {
    VectorFormat format = VectorFormat::pdf;
    /// Seconds since 1970 (UTC) written as the PDF's creation and modification dates (as
    /// $SOURCE_DATE_EPOCH gives them); none: no date, so the same draws give the same bytes.
    std::optional<std::int64_t> creation_time;
    std::string title;  ///< PDF metadata; empty: none
    /// A region (Canvas::begin_region) with RegionRaster::automatic is drawn as an image when
    /// its lines have more segments than this.
    std::size_t raster_min_segments = 20000;
};

/// What one page is drawn from: the draws in output px (`px_width` x `px_height`, the
/// canvas' output size) and the font of their texts; the page is `pt_width` x `pt_height`
/// points (1/72 in) and the draws are scaled to fill it.
struct VectorPage {
    const DrawList& draws;
    const text::Font& font;
    int px_width = 0, px_height = 0;
    double pt_width = 0, pt_height = 0;
};

/// Counts of what add_page drew, for tests and benchmarks.
struct VectorPageStats {
    int regions_rasterised = 0;
    std::size_t vector_segments = 0;  ///< polyline segments drawn as vector paths
};

/// A PDF (one page per add_page) or SVG (one page) document being written into memory.
class VectorDocument {
  public:
    /// Throws Error when cairo cannot create the surface.
    explicit VectorDocument(const VectorParams& params = {});
    ~VectorDocument();
    VectorDocument(const VectorDocument&) = delete;
    VectorDocument& operator=(const VectorDocument&) = delete;

    /// Draws one page. An SVG document takes one page only (throws InvalidInput at a second);
    /// throws ReadError (exit code 3) when FreeType cannot read the font to embed it.
    VectorPageStats add_page(const VectorPage& page);
    /// Pages added so far.
    int pages() const;
    /// Ends the document and returns its bytes; throws Error when cairo reports a failure.
    std::string finish();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The command-line name of `format` ("pdf", "svg").
const char* vector_format_name(VectorFormat format);

}  // namespace phasespace::render

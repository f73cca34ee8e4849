#include "render/vector.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "core/error.h"
#include "render/cpu_lines.h"
#include "render/draw_list.h"

namespace phasespace::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rgba {
    double r, g, b, a;
};

Rgba unpack(std::uint32_t c) {
    return {(c & 255) / 255.0, (c >> 8 & 255) / 255.0, (c >> 16 & 255) / 255.0,
            (c >> 24 & 255) / 255.0};
}

/// The mean of two packed colours, channel by channel (rounded as pack() rounds).
std::uint32_t mean_color(std::uint32_t a, std::uint32_t b) {
    std::uint32_t out = 0;
    for (int shift = 0; shift < 32; shift += 8) {
        const std::uint32_t x = (a >> shift & 255) + (b >> shift & 255);
        out |= ((x + 1) / 2) << shift;
    }
    return out;
}

void set_source(cairo_t* cr, std::uint32_t packed) {
    const Rgba c = unpack(packed);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

void set_source(cairo_t* cr, Color c) {
    cairo_set_source_rgba(cr, std::clamp(c.r, 0.0f, 1.0f), std::clamp(c.g, 0.0f, 1.0f),
                          std::clamp(c.b, 0.0f, 1.0f), std::clamp(c.a, 0.0f, 1.0f));
}

cairo_line_cap_t cairo_cap(float cap) {
    switch (static_cast<LineCap>(static_cast<int>(cap))) {
        case LineCap::butt:
            return CAIRO_LINE_CAP_BUTT;
        case LineCap::square:
            return CAIRO_LINE_CAP_SQUARE;
        case LineCap::round:
            break;
    }
    return CAIRO_LINE_CAP_ROUND;
}

/// "D:YYYYMMDDHHmmSS" is what PDF wants; cairo takes ISO 8601 and converts it.
std::string iso_date(std::int64_t seconds) {
    const auto t = static_cast<std::time_t>(seconds);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

/// The process' FreeType library: made once, kept to the end (cairo's font faces may outlive
/// any document that made them).
FT_Library freetype() {
    static FT_Library library = [] {
        FT_Library lib = nullptr;
        if (FT_Init_FreeType(&lib) != 0) throw Error("cannot initialise FreeType");
        return lib;
    }();
    return library;
}

const cairo_user_data_key_t kFaceKey{};

void done_face(void* face) { FT_Done_Face(static_cast<FT_Face>(face)); }

/// Segments of a polyline command: its vertex count less the adjacency copies, less one.
std::size_t segments_of(const DrawCommand& c) {
    return c.kind == DrawKind::lines || c.kind == DrawKind::translucent_lines
               ? static_cast<std::size_t>(std::max(c.count - 3, 0))
               : 0;
}

/// The closed outline of the marker shapes plus (shape 3) and cross (4): the union of two
/// bars of half thickness `arm`, as shaders/marker.frag draws them.
void bars_path(cairo_t* cr, glm::vec2 center, glm::vec2 half, bool cross) {
    const float arm = std::max(0.18f * half.x, 0.6f);
    const glm::vec2 h = cross ? glm::vec2(half.x) : half;
    const glm::vec2 outline[12] = {{arm, h.y},   {arm, arm},  {h.x, arm},   {h.x, -arm},
                                   {arm, -arm},  {arm, -h.y}, {-arm, -h.y}, {-arm, -arm},
                                   {-h.x, -arm}, {-h.x, arm}, {-arm, arm},  {-arm, h.y}};
    for (int k = 0; k < 12; ++k) {
        glm::vec2 p = outline[k];
        if (cross) p = glm::vec2(p.x - p.y, p.x + p.y) * 0.70710678f;
        if (k == 0) {
            cairo_move_to(cr, center.x + p.x, center.y + p.y);
        } else {
            cairo_line_to(cr, center.x + p.x, center.y + p.y);
        }
    }
    cairo_close_path(cr);
}

/// `svg` with the ids cairo numbers from counters of the process (surfaceN, imageN, patternN,
/// clipN, maskN, sourceN, filterN: cairo's surface ids count every surface the process made)
/// renumbered 1, 2, ... per kind in order of first appearance, so that a document's bytes do
/// not depend on what the process drew before (a server, a watch, a handout's pages).
std::string renumber_svg_ids(const std::string& svg) {
    static constexpr std::string_view kKinds[] = {"surface", "image",  "pattern", "clip",
                                                  "mask",    "source", "filter"};
    std::vector<std::vector<std::pair<std::string, int>>> seen(std::size(kKinds));
    std::string out;
    out.reserve(svg.size());
    std::size_t i = 0;
    while (i < svg.size()) {
        const char ch = svg[i];
        out += ch;
        ++i;
        if (ch != '"' && ch != '#') continue;  // an id="..." value or a #reference
        for (std::size_t kind = 0; kind < std::size(kKinds); ++kind) {
            const std::string_view k = kKinds[kind];
            if (svg.compare(i, k.size(), k) != 0) continue;
            std::size_t end = i + k.size();
            while (end < svg.size() && svg[end] >= '0' && svg[end] <= '9') ++end;
            if (end == i + k.size()) break;  // no number: another word
            if (end < svg.size() && svg[end] != '"' && svg[end] != ')') break;
            const std::string number = svg.substr(i + k.size(), end - i - k.size());
            auto& ids = seen[kind];
            auto it = std::find_if(ids.begin(), ids.end(),
                                   [&](const auto& p) { return p.first == number; });
            if (it == ids.end()) {
                ids.emplace_back(number, static_cast<int>(ids.size()) + 1);
                it = ids.end() - 1;
            }
            out += k;
            out += std::to_string(it->second);
            i = end;
            break;
        }
    }
    return out;
}

}  // namespace

const char* vector_format_name(VectorFormat format) {
    return format == VectorFormat::svg ? "svg" : "pdf";
}

struct VectorDocument::Impl {
    VectorParams params;
    std::string bytes;
    cairo_surface_t* surface = nullptr;
    cairo_font_options_t* font_options = nullptr;
    // The cairo font face of the font last used, by the address of its file bytes.
    const unsigned char* face_data = nullptr;
    cairo_font_face_t* face = nullptr;
    int pages = 0;
    bool finished = false;
    CpuLines cpu_lines;  ///< the raster regions' dense lines

    explicit Impl(const VectorParams& p) : params(p) {
        font_options = cairo_font_options_create();
        // Outlines as the font draws them, at the layout's positions: no hinting of either.
        cairo_font_options_set_hint_style(font_options, CAIRO_HINT_STYLE_NONE);
        cairo_font_options_set_hint_metrics(font_options, CAIRO_HINT_METRICS_OFF);
    }

    ~Impl() {
        if (surface) cairo_surface_destroy(surface);
        if (face) cairo_font_face_destroy(face);
        cairo_font_options_destroy(font_options);
    }

    void start(double w, double h) {
        if (params.format == VectorFormat::pdf) {
            surface = cairo_pdf_surface_create_for_stream(append_bytes, &bytes, w, h);
            cairo_pdf_surface_restrict_to_version(surface, CAIRO_PDF_VERSION_1_5);
            // cairo dates a PDF by the clock unless told otherwise; a date it cannot read (the
            // empty one) leaves the date out.
            const std::string date =
                params.creation_time ? iso_date(*params.creation_time) : std::string();
            cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
            cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
            cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "phasespace");
            if (!params.title.empty()) {
                cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE,
                                               params.title.c_str());
            }
        } else {
            surface = cairo_svg_surface_create_for_stream(append_bytes, &bytes, w, h);
            cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
            cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PT);
        }
        if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
            throw Error(std::string("cairo cannot create the ") +
                        vector_format_name(params.format) +
                        " surface: " + cairo_status_to_string(cairo_surface_status(surface)));
        }
    }

    cairo_font_face_t* font_face(const text::Font& font) {
        const std::span<const unsigned char> file = font.file_bytes();
        if (face && face_data == file.data()) return face;
        if (face) cairo_font_face_destroy(face);
        face = nullptr;
        FT_Face ft = nullptr;
        if (const FT_Error e = FT_New_Memory_Face(freetype(), file.data(),
                                                  static_cast<FT_Long>(file.size()), 0, &ft);
            e != 0) {
            throw ReadError("the font cannot be embedded in the " +
                            std::string(vector_format_name(params.format)) +
                            ": FreeType cannot read it (error " + std::to_string(e) + ")");
        }
        cairo_font_face_t* cf = cairo_ft_font_face_create_for_ft_face(ft, 0);
        if (cairo_font_face_set_user_data(cf, &kFaceKey, ft, done_face) != CAIRO_STATUS_SUCCESS) {
            cairo_font_face_destroy(cf);
            FT_Done_Face(ft);
            throw Error("cairo cannot use the font for the vector output");
        }
        face = cf;
        face_data = file.data();
        return face;
    }
};

namespace {

/// Draws a page's commands with cairo: the vector pass and the raster regions share it.
class Painter {
  public:
    Painter(cairo_t* cr, const DrawList& list, const text::Font& font, cairo_font_face_t* face,
            const cairo_font_options_t* options)
        : cr_(cr), list_(list), font_(font), face_(face), options_(options) {}

    std::size_t segments = 0;

    /// Commands [from, to).
    void commands(std::size_t from, std::size_t to) {
        seek(from);
        const std::vector<DrawCommand>& cmds = list_.commands();
        for (std::size_t i = from; i < to; ++i) command(cmds[i]);
    }

    /// The next command() is command `at` (it finds its text run).
    void seek(std::size_t at) {
        const std::vector<DrawCommand>& cmds = list_.commands();
        text_index_ = 0;
        for (std::size_t i = 0; i < at; ++i) text_index_ += cmds[i].kind == DrawKind::text;
    }

    void command(const DrawCommand& c) {
        switch (c.kind) {
            case DrawKind::lines:
            case DrawKind::translucent_lines:
                polyline(c);
                break;
            case DrawKind::markers:
                for (int k = 0; k < c.count; ++k) marker(list_.marker_vertices()[c.first + k]);
                break;
            case DrawKind::polygon:
                polygon(c);
                break;
            case DrawKind::text:
                text(list_.text_runs()[text_index_++]);
                break;
            case DrawKind::image:
                image(c);
                break;
        }
    }

  private:
    void polyline(const DrawCommand& c) {
        const std::vector<LineVertex>& all = list_.line_vertices();
        const std::span<const LineVertex> v(all.data() + c.first + 1,
                                            static_cast<std::size_t>(c.count - 2));
        if (v.size() < 2) return;
        segments += v.size() - 1;
        const glm::vec4 style = v[0].style;
        cairo_set_line_width(cr_, 2.0 * style.x);
        cairo_set_line_cap(cr_, cairo_cap(style.w));
        cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
        if (style.z > 0) {
            const double dashes[2] = {style.y, style.z};
            cairo_set_dash(cr_, dashes, 2, 0);
        } else {
            cairo_set_dash(cr_, nullptr, 0, 0);
        }
        const bool one_color = std::all_of(
            v.begin(), v.end(), [&](const LineVertex& x) { return x.color == v[0].color; });
        if (one_color) {
            cairo_move_to(cr_, v[0].pos.x, v[0].pos.y);
            for (std::size_t k = 1; k < v.size(); ++k) cairo_line_to(cr_, v[k].pos.x, v[k].pos.y);
            set_source(cr_, v[0].color);
            cairo_stroke(cr_);
            return;
        }
        // A ramp: each segment in the mean of its end colours, runs of equal colour as one path.
        std::size_t k = 0;
        while (k + 1 < v.size()) {
            const std::uint32_t color = mean_color(v[k].color, v[k + 1].color);
            cairo_move_to(cr_, v[k].pos.x, v[k].pos.y);
            while (k + 1 < v.size() && mean_color(v[k].color, v[k + 1].color) == color) {
                cairo_line_to(cr_, v[k + 1].pos.x, v[k + 1].pos.y);
                ++k;
            }
            set_source(cr_, color);
            cairo_stroke(cr_);
        }
    }

    void marker(const MarkerVertex& m) {
        const int shape = static_cast<int>(m.shape);
        const glm::vec2 c = m.center, h = m.half;
        cairo_new_path(cr_);
        switch (static_cast<MarkerShape>(shape)) {
            case MarkerShape::disc:
                cairo_arc(cr_, c.x, c.y, h.x, 0, 2 * kPi);
                cairo_close_path(cr_);
                break;
            case MarkerShape::square:
                cairo_rectangle(cr_, c.x - h.x, c.y - h.y, 2 * h.x, 2 * h.y);
                break;
            case MarkerShape::diamond:
                cairo_move_to(cr_, c.x + h.x, c.y);
                cairo_line_to(cr_, c.x, c.y + h.y);
                cairo_line_to(cr_, c.x - h.x, c.y);
                cairo_line_to(cr_, c.x, c.y - h.y);
                cairo_close_path(cr_);
                break;
            case MarkerShape::plus:
            case MarkerShape::cross:
                bars_path(cr_, c, h, static_cast<MarkerShape>(shape) == MarkerShape::cross);
                break;
        }
        const bool outline = (m.outline >> 24) != 0 && m.outline_width > 0;
        if ((m.fill >> 24) != 0) {
            set_source(cr_, m.fill);
            cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_WINDING);
            if (outline) {
                cairo_fill_preserve(cr_);
            } else {
                cairo_fill(cr_);
            }
        }
        if (outline) {
            cairo_set_dash(cr_, nullptr, 0, 0);
            cairo_set_line_width(cr_, m.outline_width);
            cairo_set_line_join(cr_, static_cast<MarkerShape>(shape) == MarkerShape::diamond
                                         ? CAIRO_LINE_JOIN_MITER
                                         : CAIRO_LINE_JOIN_ROUND);
            set_source(cr_, m.outline);
            cairo_stroke(cr_);
        }
        cairo_new_path(cr_);
    }

    void polygon(const DrawCommand& c) {
        const std::vector<LineVertex>& v = list_.line_vertices();
        cairo_new_path(cr_);
        for (int k = 0; k < c.count; ++k) {
            const glm::vec2 p = v[static_cast<std::size_t>(c.first + k)].pos;
            if (k == 0) {
                cairo_move_to(cr_, p.x, p.y);
            } else {
                cairo_line_to(cr_, p.x, p.y);
            }
        }
        cairo_close_path(cr_);
        cairo_set_fill_rule(cr_, CAIRO_FILL_RULE_EVEN_ODD);
        set_source(cr_, c.color);
        cairo_fill(cr_);
    }

    /// An image command: its pixels as a cairo image (premultiplied native-endian ARGB), painted
    /// over its rectangle unfiltered, as the GL canvas samples it (PDF and SVG embed it).
    void image(const DrawCommand& c) {
        const io::Image& pixels = list_.images()[static_cast<std::size_t>(c.first)];
        const int w = pixels.width(), h = pixels.height();
        cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
        if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
            cairo_surface_destroy(surface);
            throw Error("cairo cannot hold a " + std::to_string(w) + " x " + std::to_string(h) +
                        " image");
        }
        unsigned char* data = cairo_image_surface_get_data(surface);
        const int stride = cairo_image_surface_get_stride(surface);
        const std::uint8_t* src = pixels.bytes().data();
        for (int y = 0; y < h; ++y) {
            auto* row =
                reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
            for (int x = 0; x < w; ++x, src += 4) {
                const std::uint32_t a = src[3];
                const auto mul = [a](std::uint32_t v) { return (v * a + 127) / 255; };
                row[x] = a << 24 | mul(src[0]) << 16 | mul(src[1]) << 8 | mul(src[2]);
            }
        }
        cairo_surface_mark_dirty(surface);
        cairo_save(cr_);
        cairo_rectangle(cr_, c.lo.x, c.lo.y, c.hi.x - c.lo.x, c.hi.y - c.lo.y);
        cairo_clip(cr_);
        cairo_translate(cr_, c.lo.x, c.lo.y);
        cairo_scale(cr_, (c.hi.x - c.lo.x) / w, (c.hi.y - c.lo.y) / h);
        cairo_set_source_surface(cr_, surface, 0, 0);
        cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
        cairo_paint(cr_);
        cairo_restore(cr_);
        cairo_surface_destroy(surface);
    }

    /// The run's glyphs at the layout's pens, in runs of one size, each glyph one cluster of
    /// its character's UTF-8 (what makes the text searchable and selectable).
    void text(const TextRun& run) {
        const std::vector<text::PlacedGlyph> glyphs =
            font_.glyphs(run.markup, run.anchor, run.style);
        if (glyphs.empty()) return;
        cairo_set_font_face(cr_, face_);
        cairo_set_font_options(cr_, options_);
        set_source(cr_, run.color);
        std::size_t k = 0;
        while (k < glyphs.size()) {
            const float size = glyphs[k].size_px;
            std::size_t end = k;
            while (end < glyphs.size() && glyphs[end].size_px == size) ++end;
            cairo_matrix_t m;
            if (run.style.vertical) {
                cairo_matrix_init(&m, 0, -size, size, 0, 0, 0);  // reads bottom to top
            } else {
                cairo_matrix_init_scale(&m, size, size);
            }
            cairo_set_font_matrix(cr_, &m);
            std::vector<cairo_glyph_t> cg;
            std::vector<cairo_text_cluster_t> clusters;
            std::string utf8;
            for (std::size_t i = k; i < end; ++i) {
                const std::size_t before = utf8.size();
                append_utf8(utf8, glyphs[i].codepoint);
                cg.push_back({static_cast<unsigned long>(glyphs[i].index), glyphs[i].pen.x,
                              glyphs[i].pen.y});
                clusters.push_back({static_cast<int>(utf8.size() - before), 1});
            }
            cairo_show_text_glyphs(cr_, utf8.data(), static_cast<int>(utf8.size()), cg.data(),
                                   static_cast<int>(cg.size()), clusters.data(),
                                   static_cast<int>(clusters.size()),
                                   static_cast<cairo_text_cluster_flags_t>(0));
            k = end;
        }
    }

    static void append_utf8(std::string& out, char32_t c) {
        if (c < 0x80) {
            out += static_cast<char>(c);
        } else if (c < 0x800) {
            out += static_cast<char>(0xC0 | (c >> 6));
            out += static_cast<char>(0x80 | (c & 0x3F));
        } else if (c < 0x10000) {
            out += static_cast<char>(0xE0 | (c >> 12));
            out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (c & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (c >> 18));
            out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (c & 0x3F));
        }
    }

    cairo_t* cr_;
    const DrawList& list_;
    const text::Font& font_;
    cairo_font_face_t* face_;
    const cairo_font_options_t* options_;
    std::size_t text_index_ = 0;
};

/// Draws commands [from, to) into `image` (a cairo image surface whose pixel 0, 0 is output px
/// `origin`) through `painter`, which draws on it; runs of opaque solid polylines go to the CPU
/// line path (cpu_lines.h), as the GL canvas draws dense ones, at its speed.
void rasterise(Painter& painter, cairo_surface_t* image, const DrawList& list, std::size_t from,
               std::size_t to, glm::ivec2 origin, CpuLines& cpu_lines) {
    const std::vector<DrawCommand>& cmds = list.commands();
    const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
    const int stride = cairo_image_surface_get_stride(image);
    const bool alpha = cairo_image_surface_get_format(image) == CAIRO_FORMAT_ARGB32;
    std::vector<LineVertex> vertices;
    std::vector<LineRange> ranges;
    std::vector<std::uint8_t> rgba;
    painter.seek(from);
    std::size_t i = from;
    while (i < to) {
        if (cmds[i].kind != DrawKind::lines || !cmds[i].solid) {
            painter.command(cmds[i++]);
            continue;
        }
        vertices.clear();
        ranges.clear();
        const glm::vec2 shift(origin);
        for (; i < to && cmds[i].kind == DrawKind::lines && cmds[i].solid; ++i) {
            const DrawCommand& c = cmds[i];
            ranges.push_back({vertices.size(), static_cast<std::size_t>(c.count)});
            for (int k = 0; k < c.count; ++k) {
                LineVertex v = list.line_vertices()[static_cast<std::size_t>(c.first + k)];
                v.pos -= shift;
                vertices.push_back(v);
            }
        }
        // cairo's premultiplied native-endian ARGB (B, G, R, A bytes), rows top-down <->
        // premultiplied RGBA bytes, rows bottom-up (as glReadPixels gives them)
        cairo_surface_flush(image);
        unsigned char* data = cairo_image_surface_get_data(image);
        rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
        for (int y = 0; y < h; ++y) {
            const unsigned char* src = data + static_cast<std::ptrdiff_t>(y) * stride;
            std::uint8_t* dst = rgba.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
            for (int x = 0; x < w; ++x, src += 4, dst += 4) {
                dst[0] = src[2], dst[1] = src[1], dst[2] = src[0];
                dst[3] = alpha ? src[3] : 255;
            }
        }
        cpu_lines.draw(vertices, ranges, rgba, w, h);
        for (int y = 0; y < h; ++y) {
            unsigned char* dst = data + static_cast<std::ptrdiff_t>(y) * stride;
            const std::uint8_t* src = rgba.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
            for (int x = 0; x < w; ++x, src += 4, dst += 4) {
                dst[0] = src[2], dst[1] = src[1], dst[2] = src[0], dst[3] = src[3];
            }
        }
        cairo_surface_mark_dirty(image);
    }
}

/// Fills the rectangle 0, 0 .. w, h with `background` (nothing when it is transparent).
void paint_background(cairo_t* cr, Color background, double w, double h) {
    if (!(background.a > 0)) return;
    cairo_rectangle(cr, 0, 0, w, h);
    set_source(cr, background);
    cairo_fill(cr);
}

}  // namespace

VectorDocument::VectorDocument(const VectorParams& params)
    : impl_(std::make_unique<Impl>(params)) {}
VectorDocument::~VectorDocument() = default;

int VectorDocument::pages() const { return impl_->pages; }

VectorPageStats VectorDocument::add_page(const VectorPage& page) {
    Impl& d = *impl_;
    if (d.finished) throw Error("add_page() after finish()");
    if (d.params.format == VectorFormat::svg && d.pages > 0) {
        throw InvalidInput("an SVG file holds one figure; give one scene, or a .pdf for several");
    }
    if (!d.surface) {
        d.start(page.pt_width, page.pt_height);
    } else if (d.params.format == VectorFormat::pdf) {
        cairo_pdf_surface_set_size(d.surface, page.pt_width, page.pt_height);
    }
    cairo_font_face_t* face = d.font_face(page.font);
    cairo_t* cr = cairo_create(d.surface);
    cairo_scale(cr, page.pt_width / page.px_width, page.pt_height / page.px_height);
    const DrawList& list = page.draws;
    paint_background(cr, list.background(), page.px_width, page.px_height);

    // Which regions become images.
    const std::vector<DrawCommand>& cmds = list.commands();
    std::vector<const Region*> raster;
    for (const Region& r : list.regions()) {
        if (r.raster == RegionRaster::never || r.last <= r.first) continue;
        std::size_t n = 0;
        for (int i = r.first; i < r.last; ++i) n += segments_of(cmds[static_cast<std::size_t>(i)]);
        if (r.raster == RegionRaster::always || n > d.params.raster_min_segments) {
            raster.push_back(&r);
        }
    }

    VectorPageStats stats;
    Painter vector(cr, list, page.font, face, d.font_options);
    std::size_t at = 0;
    int previous_end = 0;
    for (const Region* r : raster) {
        vector.commands(at, static_cast<std::size_t>(r->first));
        // The image: the region's rectangle as it looks once its content is drawn, from the
        // page background up (what was drawn in it since the last region, then the content).
        const int x0 = static_cast<int>(std::floor(r->min.x)),
                  y0 = static_cast<int>(std::floor(r->min.y));
        const int x1 = static_cast<int>(std::ceil(r->max.x)),
                  y1 = static_cast<int>(std::ceil(r->max.y));
        if (x1 > x0 && y1 > y0) {
            const bool opaque = list.background().a >= 1;
            cairo_surface_t* image = cairo_image_surface_create(
                opaque ? CAIRO_FORMAT_RGB24 : CAIRO_FORMAT_ARGB32, x1 - x0, y1 - y0);
            cairo_t* ic = cairo_create(image);
            cairo_translate(ic, -x0, -y0);
            cairo_rectangle(ic, r->min.x, r->min.y, r->max.x - r->min.x, r->max.y - r->min.y);
            cairo_clip(ic);
            paint_background(ic, list.background(), page.px_width, page.px_height);
            Painter pixels(ic, list, page.font, face, d.font_options);
            rasterise(pixels, image, list, static_cast<std::size_t>(previous_end),
                      static_cast<std::size_t>(r->last), {x0, y0}, d.cpu_lines);
            cairo_destroy(ic);
            cairo_surface_flush(image);
            cairo_save(cr);
            cairo_rectangle(cr, r->min.x, r->min.y, r->max.x - r->min.x, r->max.y - r->min.y);
            cairo_clip(cr);
            cairo_set_source_surface(cr, image, x0, y0);
            cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
            cairo_paint(cr);
            cairo_restore(cr);
            cairo_surface_destroy(image);
            ++stats.regions_rasterised;
        }
        at = static_cast<std::size_t>(r->last);
        previous_end = r->last;
    }
    vector.commands(at, cmds.size());
    stats.vector_segments = vector.segments;
    cairo_show_page(cr);
    const cairo_status_t status = cairo_status(cr);
    cairo_destroy(cr);
    if (status != CAIRO_STATUS_SUCCESS) {
        throw Error(std::string("cairo failed drawing a page: ") + cairo_status_to_string(status));
    }
    ++d.pages;
    return stats;
}

std::string VectorDocument::finish() {
    Impl& d = *impl_;
    if (!d.finished && d.surface) {
        cairo_surface_finish(d.surface);
        const cairo_status_t status = cairo_surface_status(d.surface);
        if (status != CAIRO_STATUS_SUCCESS) {
            throw Error(std::string("cairo failed writing the ") +
                        vector_format_name(d.params.format) + ": " +
                        cairo_status_to_string(status));
        }
    }
    d.finished = true;
    if (d.params.format == VectorFormat::svg) return renumber_svg_ids(d.bytes);
    return std::move(d.bytes);
}

}  // namespace phasespace::render

#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/error.h"
#include "render/cpu_lines.h"
#include "render/gl_objects.h"
#include "render/shader_library.h"

namespace phasespace::render {

namespace {

/// Straight-alpha colour packed as RGBA8 (r in the lowest byte), as the shaders read it.
std::uint32_t pack(Color c) {
    auto byte = [](float v) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
    };
    return byte(c.r) | byte(c.g) << 8 | byte(c.b) << 16 | byte(c.a) << 24;
}
bool opaque(std::uint32_t packed) { return (packed >> 24) == 255; }

struct MarkerVertex {
    glm::vec2 center;
    glm::vec2 half;
    std::uint32_t fill;
    std::uint32_t outline;
    float outline_width;
    float shape;
};
static_assert(sizeof(MarkerVertex) == 32);

struct TextVertex {
    glm::vec2 pos;
    glm::vec2 uv;
    std::uint32_t color;
    float px_per_unit;
};
static_assert(sizeof(TextVertex) == 24);

enum class Kind { lines, translucent_lines, markers, polygon, text };

/// One recorded draw: a range of the vertex array of its kind.
struct Command {
    Kind kind;
    GLint first;
    GLsizei count;
    Color color{};         // polygon fill
    glm::vec2 lo{}, hi{};  // polygon bounding box, output px
    bool solid = false;    // lines: no dashes, round caps (drawn by the lean shader variant)
};

constexpr float merge_distance = 0.5f;  // output px: closer points are merged
constexpr int depth_band = 256;         // depth units per two-pass draw (8-bit levels)
constexpr int max_bands = 65000;        // (2^24 - 1) / 256, minus slack

std::string with_define(std::string source, std::string_view define) {
    const std::size_t eol = source.find('\n');
    const std::size_t at = eol == std::string::npos ? source.size() : eol + 1;
    source.insert(at, "#define " + std::string(define) + " 1\n");
    return source;
}

}  // namespace

struct Canvas::Impl {
    RenderParams params;
    std::unique_ptr<GlContext> context;
    const GladGLContext* gl = nullptr;

    gl::Program line_program, line_solid_program, line_depth_program, marker_program, fill_program,
        text_program;
    gl::Buffer line_buffer, marker_buffer, text_buffer;
    // Bytes allocated in each buffer: they only grow, so a frame's upload is a copy into
    // memory the driver already has (re-allocating tens of MB each frame costs page faults).
    std::size_t line_capacity = 0, marker_capacity = 0, text_capacity = 0;
    gl::VertexArray line_vao, fill_vao, marker_vao, text_vao;

    // Text: the font and its atlas texture (uploaded at the first render after set_font).
    std::optional<text::Font> font;
    gl::Texture atlas;

    // Targets; re-created when the size changes.
    int target_width = 0, target_height = 0;
    // Without MSAA the colour target is a texture, so that the CPU line path can upload
    // into it; with MSAA a multisample renderbuffer, resolved into resolve_rb.
    gl::Renderbuffer color_rb, depth_stencil_rb, resolve_rb;
    gl::Texture color_tex;
    CpuLines cpu_lines;
    std::vector<std::uint8_t> cpu_pixels;
    std::vector<LineRange> cpu_ranges;
    gl::Framebuffer fbo, resolve_fbo;
    // The saved layer (save_layer): a copy of fbo and the depth/stencil counters.
    gl::Renderbuffer layer_color_rb, layer_depth_stencil_rb;
    gl::Framebuffer layer_fbo;
    bool layer_saved = false;
    int layer_band = 0, layer_stencil_ref = 0;

    // The frame.
    Color background{0, 0, 0, 0};
    std::vector<LineVertex> line_vertices;
    std::vector<MarkerVertex> marker_vertices;
    std::vector<TextVertex> text_vertices;
    std::vector<Command> commands;
    std::size_t segments = 0, cpu_segments = 0;

    // Per-render counters of the depth/stencil tricks.
    int band = 0;
    int stencil_ref = 0;

    explicit Impl(const RenderParams& p) : params(p) {
        if (params.samples != 1 && params.samples != 4) {
            throw InvalidInput("samples must be 1 or 4, not " + std::to_string(params.samples));
        }
        if (!(params.scale > 0) || !std::isfinite(params.scale)) {
            throw InvalidInput("render scale must be positive");
        }
        context = create_context({params.backend, 16, 16});
        gl = &context->gl();
        build_programs(ShaderLibrary(params.shader_dir));
        create_vertex_arrays();
    }

    ~Impl() {
        // GL names must be deleted with their own context current.
        try {
            context->make_current();
        } catch (const Error&) {
        }
    }

    /// How far past a shape's edge its quad reaches: every pixel centre with coverage (within
    /// half a pixel of the edge), with MSAA every sample of such a pixel.
    float aa_margin() const { return params.samples > 1 ? 1.0f : 0.5f; }

    int output_width() const { return static_cast<int>(std::lround(params.width * params.scale)); }
    int output_height() const {
        return static_cast<int>(std::lround(params.height * params.scale));
    }

    void build_programs(const ShaderLibrary& library) {
        // Link errors name the files: "<dir>/polyline.vert + polyline.geom + polyline.frag".
        auto files = [&](std::initializer_list<const char*> names) {
            std::string joined;
            for (const char* n : names)
                joined += joined.empty() ? library.origin(n) : " + " + std::string(n);
            return joined;
        };
        auto compile = [&](GLenum type, const std::string& file, std::string_view define = {}) {
            std::string source = library.source(file);
            if (!define.empty()) source = with_define(std::move(source), define);
            return gl::compile_shader(*gl, type, source, library.origin(file));
        };
        {
            const gl::Shader vert = compile(GL_VERTEX_SHADER, "polyline.vert");
            const gl::Shader geom = compile(GL_GEOMETRY_SHADER, "polyline.geom");
            const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "polyline.frag");
            const gl::Shader frag_depth =
                compile(GL_FRAGMENT_SHADER, "polyline.frag", "PHASESPACE_DEPTH");
            const gl::Shader geom_solid =
                compile(GL_GEOMETRY_SHADER, "polyline.geom", "PHASESPACE_SOLID");
            const gl::Shader frag_solid =
                compile(GL_FRAGMENT_SHADER, "polyline.frag", "PHASESPACE_SOLID");
            line_program =
                gl::link_program(*gl, {&vert, &geom, &frag},
                                 files({"polyline.vert", "polyline.geom", "polyline.frag"}));
            line_solid_program = gl::link_program(
                *gl, {&vert, &geom_solid, &frag_solid},
                files({"polyline.vert", "polyline.geom", "polyline.frag"}) + " (solid variant)");
            line_depth_program = gl::link_program(
                *gl, {&vert, &geom, &frag_depth},
                files({"polyline.vert", "polyline.geom", "polyline.frag"}) + " (depth variant)");
        }
        {
            const gl::Shader vert = compile(GL_VERTEX_SHADER, "marker.vert");
            const gl::Shader geom = compile(GL_GEOMETRY_SHADER, "marker.geom");
            const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "marker.frag");
            marker_program = gl::link_program(*gl, {&vert, &geom, &frag},
                                              files({"marker.vert", "marker.geom", "marker.frag"}));
        }
        {
            const gl::Shader vert = compile(GL_VERTEX_SHADER, "fill.vert");
            const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "fill.frag");
            fill_program = gl::link_program(*gl, {&vert, &frag}, files({"fill.vert", "fill.frag"}));
        }
        {
            const gl::Shader vert = compile(GL_VERTEX_SHADER, "text.vert");
            const gl::Shader frag = compile(GL_FRAGMENT_SHADER, "text.frag");
            text_program = gl::link_program(*gl, {&vert, &frag}, "text shaders");
            set_uniform(text_program, "u_atlas", 0);
        }
        for (const gl::Program* p :
             {&line_program, &line_solid_program, &line_depth_program, &marker_program}) {
            set_uniform(*p, "u_margin", aa_margin());
        }
    }

    void set_uniform(const gl::Program& program, const char* name, float value) const {
        gl->ProgramUniform1f(program.id(), gl->GetUniformLocation(program.id(), name), value);
    }
    void set_uniform(const gl::Program& program, const char* name, int value) const {
        gl->ProgramUniform1i(program.id(), gl->GetUniformLocation(program.id(), name), value);
    }
    void set_uniform(const gl::Program& program, const char* name, glm::vec2 value) const {
        gl->ProgramUniform2f(program.id(), gl->GetUniformLocation(program.id(), name), value.x,
                             value.y);
    }
    void set_uniform(const gl::Program& program, const char* name, glm::vec4 value) const {
        gl->ProgramUniform4f(program.id(), gl->GetUniformLocation(program.id(), name), value.x,
                             value.y, value.z, value.w);
    }

    void create_vertex_arrays() {
        line_buffer = gl::Buffer(*gl);
        marker_buffer = gl::Buffer(*gl);
        text_buffer = gl::Buffer(*gl);
        line_vao = gl::VertexArray(*gl);
        text_vao = gl::VertexArray(*gl);
        fill_vao = gl::VertexArray(*gl);
        marker_vao = gl::VertexArray(*gl);
        const GLuint lv = line_vao.id();
        gl->VertexArrayVertexBuffer(lv, 0, line_buffer.id(), 0, sizeof(LineVertex));
        auto attrib = [&](GLuint vao, GLuint index, GLint size, GLenum type, bool normalized,
                          std::size_t offset) {
            gl->EnableVertexArrayAttrib(vao, index);
            gl->VertexArrayAttribFormat(vao, index, size, type, normalized ? GL_TRUE : GL_FALSE,
                                        static_cast<GLuint>(offset));
            gl->VertexArrayAttribBinding(vao, index, 0);
        };
        attrib(lv, 0, 2, GL_FLOAT, false, offsetof(LineVertex, pos));
        attrib(lv, 1, 4, GL_UNSIGNED_BYTE, true, offsetof(LineVertex, color));
        attrib(lv, 2, 1, GL_FLOAT, false, offsetof(LineVertex, arc));
        attrib(lv, 3, 4, GL_FLOAT, false, offsetof(LineVertex, style));
        const GLuint fv = fill_vao.id();
        gl->VertexArrayVertexBuffer(fv, 0, line_buffer.id(), 0, sizeof(LineVertex));
        attrib(fv, 0, 2, GL_FLOAT, false, offsetof(LineVertex, pos));
        const GLuint mv = marker_vao.id();
        gl->VertexArrayVertexBuffer(mv, 0, marker_buffer.id(), 0, sizeof(MarkerVertex));
        attrib(mv, 0, 2, GL_FLOAT, false, offsetof(MarkerVertex, center));
        attrib(mv, 1, 2, GL_FLOAT, false, offsetof(MarkerVertex, half));
        attrib(mv, 2, 4, GL_UNSIGNED_BYTE, true, offsetof(MarkerVertex, fill));
        attrib(mv, 3, 4, GL_UNSIGNED_BYTE, true, offsetof(MarkerVertex, outline));
        attrib(mv, 4, 1, GL_FLOAT, false, offsetof(MarkerVertex, outline_width));
        attrib(mv, 5, 1, GL_FLOAT, false, offsetof(MarkerVertex, shape));
        const GLuint tv = text_vao.id();
        gl->VertexArrayVertexBuffer(tv, 0, text_buffer.id(), 0, sizeof(TextVertex));
        attrib(tv, 0, 2, GL_FLOAT, false, offsetof(TextVertex, pos));
        attrib(tv, 1, 2, GL_FLOAT, false, offsetof(TextVertex, uv));
        attrib(tv, 2, 4, GL_UNSIGNED_BYTE, true, offsetof(TextVertex, color));
        attrib(tv, 3, 1, GL_FLOAT, false, offsetof(TextVertex, px_per_unit));
        gl::check_error(*gl, "vertex arrays");
    }

    void ensure_targets() {
        const int w = output_width(), h = output_height();
        if (w == target_width && h == target_height && fbo) return;
        if (w < 1 || h < 1) {
            throw InvalidInput("render size must be at least 1x1, not " + std::to_string(w) + "x" +
                               std::to_string(h));
        }
        GLint max_size = 0, max_samples = 0;
        gl->GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
        gl->GetIntegerv(GL_MAX_SAMPLES, &max_samples);
        if (w > max_size || h > max_size) {
            throw Error("render size " + std::to_string(w) + "x" + std::to_string(h) +
                        " exceeds this GL's maximum of " + std::to_string(max_size));
        }
        if (params.samples > max_samples) {
            throw Error(std::to_string(params.samples) + " samples requested, this GL has " +
                        std::to_string(max_samples));
        }
        fbo.reset();
        resolve_fbo.reset();
        layer_fbo.reset();
        layer_saved = false;
        depth_stencil_rb = gl::Renderbuffer(*gl);
        fbo = gl::Framebuffer(*gl);
        const int s = params.samples > 1 ? params.samples : 0;
        if (s > 0) {
            color_tex.reset();
            color_rb = gl::Renderbuffer(*gl);
            gl->NamedRenderbufferStorageMultisample(color_rb.id(), s, GL_RGBA8, w, h);
            gl->NamedFramebufferRenderbuffer(fbo.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                             color_rb.id());
        } else {
            color_rb.reset();
            color_tex = gl::Texture(*gl, GL_TEXTURE_2D);
            gl->TextureStorage2D(color_tex.id(), 1, GL_RGBA8, w, h);
            gl->NamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, color_tex.id(), 0);
        }
        gl->NamedRenderbufferStorageMultisample(depth_stencil_rb.id(), s, GL_DEPTH24_STENCIL8, w,
                                                h);
        gl->NamedFramebufferRenderbuffer(fbo.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                         depth_stencil_rb.id());
        check_complete(fbo, "render framebuffer");
        if (s > 0) {
            resolve_rb = gl::Renderbuffer(*gl);
            resolve_fbo = gl::Framebuffer(*gl);
            gl->NamedRenderbufferStorage(resolve_rb.id(), GL_RGBA8, w, h);
            gl->NamedFramebufferRenderbuffer(resolve_fbo.id(), GL_COLOR_ATTACHMENT0,
                                             GL_RENDERBUFFER, resolve_rb.id());
            check_complete(resolve_fbo, "resolve framebuffer");
        } else {
            resolve_rb.reset();
        }
        gl::check_error(*gl, "framebuffer " + std::to_string(w) + "x" + std::to_string(h));
        target_width = w;
        target_height = h;
    }

    void check_complete(const gl::Framebuffer& f, const char* what) const {
        const GLenum status = gl->CheckNamedFramebufferStatus(f.id(), GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            throw Error(std::string(what) + " is incomplete (status " + std::to_string(status) +
                        ")");
        }
    }

    // --- recording -------------------------------------------------------------------------

    void add_polyline(std::span<const glm::vec2> points, std::span<const Color> colors,
                      Color uniform_color, const LineStyle& style) {
        const float s = params.scale;
        const glm::vec4 line_style{0.5f * std::max(style.width, 0.0f) * s,
                                   std::max(style.dash, 0.0f) * s, std::max(style.gap, 0.0f) * s,
                                   static_cast<float>(static_cast<int>(style.cap))};
        std::size_t i = 0;
        while (i < points.size()) {
            while (i < points.size() && !(std::isfinite(points[i].x) && std::isfinite(points[i].y)))
                ++i;
            std::size_t end = i;
            while (end < points.size() && std::isfinite(points[end].x) &&
                   std::isfinite(points[end].y))
                ++end;
            if (end > i) add_run(points, colors, uniform_color, line_style, i, end);
            i = end;
        }
    }

    /// One run of finite points [begin, end): close points merged, arc lengths, as one line
    /// strip with adjacency (the end points repeated, which marks the caps). Written straight
    /// into line_vertices.
    void add_run(std::span<const glm::vec2> points, std::span<const Color> colors,
                 Color uniform_color, glm::vec4 line_style, std::size_t begin, std::size_t end) {
        const float s = params.scale;
        const bool one_color = colors.empty();
        const std::uint32_t uniform_packed = pack(uniform_color);
        auto color_at = [&](std::size_t k) { return one_color ? uniform_packed : pack(colors[k]); };
        std::vector<LineVertex>& v = line_vertices;
        const std::size_t first = v.size();
        const std::size_t start = first + 1;  // v[first] becomes a copy of the first vertex
        glm::vec2 last = points[begin] * s;   // == v.back().pos, kept out of memory
        float arc = 0.0f;                     // == v.back().arc
        v.push_back({last, color_at(begin), arc, line_style});
        v.push_back(v.back());
        for (std::size_t k = begin + 1; k < end; ++k) {
            const glm::vec2 p = points[k] * s;
            const float d = glm::distance(p, last);
            if (d >= merge_distance) {
                arc += d;
                last = p;
                v.push_back({p, color_at(k), arc, line_style});
            } else if (k == end - 1) {
                // The last point was too close to the one kept before it: it replaces that
                // one, so the line ends exactly where it should.
                if (v.size() - start > 1) v.pop_back();
                v.push_back(
                    {p, color_at(k), v.back().arc + glm::distance(p, v.back().pos), line_style});
            }
        }
        const std::span<LineVertex> run(v.data() + start, v.size() - start);
        if (params.simplify_tolerance > 0) {
            v.resize(start + simplify(run, one_color || uniform_colors(run)));
        }
        if (v.size() - start == 1) v.push_back(v.back());  // a dot: one zero-length segment
        bool all_opaque = opaque(uniform_packed);
        if (!one_color) {
            all_opaque = true;
            for (std::size_t k = start; k < v.size(); ++k)
                all_opaque = all_opaque && opaque(v[k].color);
        }
        v.push_back(v.back());
        const auto count = static_cast<GLsizei>(v.size() - first);
        const bool solid = line_style.z <= 0.0f && line_style.w == 0.0f;  // no gap, round caps
        commands.push_back({all_opaque ? Kind::lines : Kind::translucent_lines,
                            static_cast<GLint>(first),
                            count,
                            {},
                            {},
                            {},
                            solid});
    }

    static bool uniform_colors(std::span<const LineVertex> vertices) {
        for (const LineVertex& v : vertices)
            if (v.color != vertices.front().color) return false;
        return true;
    }

    /// Drops vertices of `run` that lie within simplify_tolerance of the chord that replaces
    /// them, in order along it, with colours within one level of the interpolated ones; the
    /// kept ones move to the front. Returns how many are kept. `one_color`: every vertex of the
    /// run has the same colour.
    std::size_t simplify(std::span<LineVertex> run, bool one_color) const {
        constexpr std::size_t max_span = 16;
        const float tolerance = params.simplify_tolerance;
        auto fits = [&](std::size_t a, std::size_t c) {
            const glm::vec2 p = run[a].pos, chord = run[c].pos - p;
            const float length = glm::length(chord);
            const float arc = run[c].arc - run[a].arc;
            if (length <= 0 || arc <= 0) return false;
            for (std::size_t k = a + 1; k < c; ++k) {
                const glm::vec2 d = run[k].pos - p;
                if (std::abs(chord.x * d.y - chord.y * d.x) > tolerance * length) return false;
                const float along = glm::dot(chord, d) / length;
                if (along < 0 || along > length) return false;
                if (one_color) continue;
                const float f = (run[k].arc - run[a].arc) / arc;
                for (int shift = 0; shift < 32; shift += 8) {
                    const float ca = static_cast<float>(run[a].color >> shift & 255u);
                    const float cc = static_cast<float>(run[c].color >> shift & 255u);
                    const float ck = static_cast<float>(run[k].color >> shift & 255u);
                    if (std::abs(ca + (cc - ca) * f - ck) > 1.0f) return false;
                }
            }
            return true;
        };
        std::size_t kept = 0;  // run[0..kept] is the simplified line so far
        for (std::size_t a = 0; a + 1 < run.size();) {
            std::size_t e = a + 1;
            while (e + 1 < run.size() && e + 1 - a <= max_span && fits(a, e + 1)) ++e;
            run[++kept] = run[e];
            a = e;
        }
        return kept + 1;
    }

    void add_marker(glm::vec2 center, glm::vec2 half, MarkerShape shape, Color fill, Color outline,
                    float outline_width) {
        const float s = params.scale;
        const auto first = static_cast<GLint>(marker_vertices.size());
        marker_vertices.push_back({center * s, half * s, pack(fill), pack(outline),
                                   std::max(outline_width, 0.0f) * s,
                                   static_cast<float>(static_cast<int>(shape))});
        commands.push_back({Kind::markers, first, 1});
    }

    void add_polygon(std::span<const glm::vec2> points, Color fill) {
        const float s = params.scale;
        if (points.size() < 3) return;
        const auto first = static_cast<GLint>(line_vertices.size());
        glm::vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
        const std::uint32_t color = pack(fill);
        for (const glm::vec2& q : points) {
            if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
            const glm::vec2 p = q * s;
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
            line_vertices.push_back({p, color, 0.0f, glm::vec4(0.0f)});
        }
        const auto count = static_cast<GLsizei>(line_vertices.size()) - first;
        if (count < 3) {
            line_vertices.resize(static_cast<std::size_t>(first));
            return;
        }
        // The closed outline as a strip with adjacency: last, 0, 1, ..., last, 0, 1.
        const auto fan = static_cast<std::size_t>(first);
        const auto n = static_cast<std::size_t>(count);
        line_vertices.reserve(line_vertices.size() + n + 3 + 4);  // no reallocation below
        line_vertices.push_back(line_vertices[fan + n - 1]);
        for (std::size_t k = 0; k < n; ++k) line_vertices.push_back(line_vertices[fan + k]);
        line_vertices.push_back(line_vertices[fan]);
        line_vertices.push_back(line_vertices[fan + 1]);
        // The cover quad, beyond the edge fringe.
        const glm::vec2 a = lo - 2.0f, b = hi + 2.0f;
        for (glm::vec2 p : {a, glm::vec2{b.x, a.y}, glm::vec2{a.x, b.y}, b}) {
            line_vertices.push_back({p, color, 0.0f, glm::vec4(0.0f)});
        }
        commands.push_back({Kind::polygon, first, count, fill, a, b});
    }

    void add_text(std::string_view markup, glm::vec2 anchor, const text::TextStyle& style,
                  Color color) {
        if (!font) set_font(text::Font::load_default());
        const float s = params.scale;
        text::TextStyle scaled = style;
        scaled.size_px = style.size_px * s;
        const std::vector<text::GlyphQuad> quads = font->layout(markup, anchor * s, scaled);
        if (quads.empty()) return;
        const auto first = static_cast<GLint>(text_vertices.size());
        const std::uint32_t packed = pack(color);
        for (const text::GlyphQuad& q : quads) {
            const float ppu = font->sdf_px_per_unit(q.size_px > 0 ? q.size_px : scaled.size_px);
            for (int k : {0, 1, 2, 0, 2, 3}) {
                text_vertices.push_back({q.pos[k], q.uv[k], packed, ppu});
            }
        }
        commands.push_back({Kind::text, first, static_cast<GLsizei>(text_vertices.size()) - first});
    }

    void set_font(const text::Font& f) {
        font = f;
        atlas.reset();
    }

    /// Uploads the font's atlas as an R8 texture (row 0 = the atlas' top row = v 0).
    void ensure_atlas() {
        if (atlas || !font) return;
        atlas = gl::Texture(*gl, GL_TEXTURE_2D);
        const GLuint id = atlas.id();
        gl->TextureStorage2D(id, 1, GL_R8, font->atlas_width(), font->atlas_height());
        gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl->TextureSubImage2D(id, 0, 0, 0, font->atlas_width(), font->atlas_height(), GL_RED,
                              GL_UNSIGNED_BYTE, font->atlas().data());
        gl->TextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        gl->TextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl->TextureParameteri(id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        gl->TextureParameteri(id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        set_uniform(text_program, "u_edge", font->sdf_edge());
        gl::check_error(*gl, "font atlas texture");
    }

    // --- rendering -------------------------------------------------------------------------

    void save_layer() {
        context->make_current();
        if (!fbo) throw Error("save_layer() before draw()");
        const int w = target_width, h = target_height;
        if (!layer_fbo) {
            const int s = params.samples > 1 ? params.samples : 0;
            layer_color_rb = gl::Renderbuffer(*gl);
            layer_depth_stencil_rb = gl::Renderbuffer(*gl);
            layer_fbo = gl::Framebuffer(*gl);
            gl->NamedRenderbufferStorageMultisample(layer_color_rb.id(), s, GL_RGBA8, w, h);
            gl->NamedRenderbufferStorageMultisample(layer_depth_stencil_rb.id(), s,
                                                    GL_DEPTH24_STENCIL8, w, h);
            gl->NamedFramebufferRenderbuffer(layer_fbo.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                             layer_color_rb.id());
            gl->NamedFramebufferRenderbuffer(layer_fbo.id(), GL_DEPTH_STENCIL_ATTACHMENT,
                                             GL_RENDERBUFFER, layer_depth_stencil_rb.id());
            check_complete(layer_fbo, "layer framebuffer");
        }
        gl->BlitNamedFramebuffer(fbo.id(), layer_fbo.id(), 0, 0, w, h, 0, 0, w, h,
                                 GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT,
                                 GL_NEAREST);
        gl::check_error(*gl, "saving a layer");
        layer_band = band;
        layer_stencil_ref = stencil_ref;
        layer_saved = true;
    }

    std::uint64_t draws_hash() const {
        std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the bytes
        const auto add = [&h](const void* data, std::size_t n) {
            const auto* b = static_cast<const unsigned char*>(data);
            for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
        };
        add(&background, sizeof background);
        add(line_vertices.data(), line_vertices.size() * sizeof(LineVertex));
        add(marker_vertices.data(), marker_vertices.size() * sizeof(MarkerVertex));
        add(text_vertices.data(), text_vertices.size() * sizeof(TextVertex));
        for (const Command& c : commands) {
            add(&c.kind, sizeof c.kind), add(&c.first, sizeof c.first);
            add(&c.count, sizeof c.count), add(&c.color, sizeof c.color);
            add(&c.lo, sizeof c.lo), add(&c.hi, sizeof c.hi);
        }
        return h;
    }

    void draw(bool over_layer = false) {
        context->make_current();
        ensure_targets();
        if (over_layer && !layer_saved) throw Error("draw_over_layer() without a saved layer");
        const int w = target_width, h = target_height;
        const glm::vec2 viewport{static_cast<float>(w), static_cast<float>(h)};
        for (const gl::Program* p : {&line_program, &line_solid_program, &line_depth_program,
                                     &marker_program, &fill_program, &text_program}) {
            set_uniform(*p, "u_viewport", viewport);
        }
        gl->BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
        gl->Viewport(0, 0, w, h);
        gl->Disable(GL_SCISSOR_TEST);
        gl->Disable(GL_DEPTH_TEST);
        gl->Disable(GL_STENCIL_TEST);
        gl->Disable(GL_CULL_FACE);
        gl->ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        gl->DepthMask(GL_TRUE);
        gl->StencilMask(0xFF);
        const float a = std::clamp(background.a, 0.0f, 1.0f);
        if (over_layer) {
            gl->BlitNamedFramebuffer(
                layer_fbo.id(), fbo.id(), 0, 0, w, h, 0, 0, w, h,
                GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT, GL_NEAREST);
            gl::check_error(*gl, "restoring a layer");
            gl->BindFramebuffer(GL_FRAMEBUFFER, fbo.id());
            band = layer_band;
            stencil_ref = layer_stencil_ref;
        } else {
            gl->ClearColor(background.r * a, background.g * a, background.b * a, a);
            gl->ClearDepth(1.0);
            gl->ClearStencil(0);
            gl->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
            band = 0;
            stencil_ref = 0;
        }
        gl->DepthMask(GL_FALSE);
        gl->Enable(GL_BLEND);
        gl->BlendEquation(GL_FUNC_ADD);
        gl->BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied "over"

        upload(line_buffer, line_capacity, line_vertices);
        upload(marker_buffer, marker_capacity, marker_vertices);
        upload(text_buffer, text_capacity, text_vertices);
        if (!text_vertices.empty()) ensure_atlas();

        segments = 0;
        cpu_segments = 0;
        std::vector<GLint> firsts;
        std::vector<GLsizei> counts;
        for (std::size_t i = 0; i < commands.size();) {
            const Command& c = commands[i];
            std::size_t j = i + 1;
            switch (c.kind) {
                case Kind::lines: {
                    firsts.clear();
                    counts.clear();
                    std::size_t batch = 0;
                    for (j = i; j < commands.size() && commands[j].kind == Kind::lines &&
                                commands[j].solid == c.solid;
                         ++j) {
                        firsts.push_back(commands[j].first);
                        counts.push_back(commands[j].count);
                        batch += static_cast<std::size_t>(commands[j].count - 3);
                    }
                    segments += batch;
                    if (c.solid && params.samples == 1 && params.cpu_lines_min_segments >= 0 &&
                        batch >= static_cast<std::size_t>(params.cpu_lines_min_segments)) {
                        draw_lines_on_cpu(firsts, counts);
                        cpu_segments += batch;
                    } else {
                        draw_lines(c.solid, firsts, counts);
                    }
                    break;
                }
                case Kind::translucent_lines:
                    segments += static_cast<std::size_t>(c.count - 3);
                    draw_translucent_lines(c);
                    break;
                case Kind::markers: {
                    GLsizei n = 0;
                    for (j = i; j < commands.size() && commands[j].kind == Kind::markers &&
                                commands[j].first == c.first + n;
                         ++j) {
                        n += commands[j].count;
                    }
                    gl->UseProgram(marker_program.id());
                    gl->BindVertexArray(marker_vao.id());
                    gl->DrawArrays(GL_POINTS, c.first, n);
                    break;
                }
                case Kind::polygon:
                    draw_polygon(c);
                    break;
                case Kind::text: {
                    GLsizei n = 0;
                    for (j = i; j < commands.size() && commands[j].kind == Kind::text &&
                                commands[j].first == c.first + n;
                         ++j) {
                        n += commands[j].count;
                    }
                    gl->UseProgram(text_program.id());
                    gl->BindVertexArray(text_vao.id());
                    gl->BindTextureUnit(0, atlas.id());
                    gl->DrawArrays(GL_TRIANGLES, c.first, n);
                    break;
                }
            }
            i = j;
        }
        gl->Finish();
        gl::check_error(*gl, "rendering");
    }

    void draw_lines(bool solid, const std::vector<GLint>& firsts,
                    const std::vector<GLsizei>& counts) {
        if (solid) {
            gl->UseProgram(line_solid_program.id());
        } else {
            gl->UseProgram(line_program.id());
            set_uniform(line_program, "u_mode", 0);
        }
        gl->BindVertexArray(line_vao.id());
        gl->MultiDrawArrays(GL_LINE_STRIP_ADJACENCY, firsts.data(), counts.data(),
                            static_cast<GLsizei>(firsts.size()));
    }

    /// The CPU line path (cpu_lines.h): the frame so far is read back, the lines are blended
    /// into it in draw order, and it is uploaded again; GL draws on from there.
    void draw_lines_on_cpu(const std::vector<GLint>& firsts, const std::vector<GLsizei>& counts) {
        const int w = target_width, h = target_height;
        cpu_pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
        gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl->ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, cpu_pixels.data());
        cpu_ranges.clear();
        for (std::size_t k = 0; k < firsts.size(); ++k) {
            cpu_ranges.push_back(
                {static_cast<std::size_t>(firsts[k]), static_cast<std::size_t>(counts[k])});
        }
        cpu_lines.draw(line_vertices, cpu_ranges, cpu_pixels, w, h);
        gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl->TextureSubImage2D(color_tex.id(), 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE,
                              cpu_pixels.data());
        gl::check_error(*gl, "drawing lines on the CPU");
    }

    /// Copies `vertices` to the start of `buffer`, growing its storage only when too small.
    template <class Vertex>
    void upload(const gl::Buffer& buffer, std::size_t& capacity,
                const std::vector<Vertex>& vertices) {
        const std::size_t bytes = vertices.size() * sizeof(Vertex);
        if (bytes > capacity) {
            capacity = std::max(bytes, capacity + capacity / 2);
            gl->NamedBufferData(buffer.id(), static_cast<GLsizeiptr>(capacity), nullptr,
                                GL_DYNAMIC_DRAW);
        }
        if (bytes > 0) {
            gl->NamedBufferSubData(buffer.id(), 0, static_cast<GLsizeiptr>(bytes), vertices.data());
        }
    }

    /// The top of a fresh depth band; later bands lie in front of earlier ones.
    float next_band() {
        if (band >= max_bands) {
            gl->DepthMask(GL_TRUE);
            gl->Clear(GL_DEPTH_BUFFER_BIT);
            band = 0;
        }
        const int top = 16777214 - band * depth_band;
        ++band;
        return static_cast<float>(top);
    }
    /// A stencil value no pixel holds yet.
    int next_stencil_ref() {
        if (++stencil_ref > 255) {
            gl->StencilMask(0xFF);
            gl->Clear(GL_STENCIL_BUFFER_BIT);
            stencil_ref = 1;
        }
        return stencil_ref;
    }

    /// Two passes so overlapping segment quads of one polyline blend once per pixel, with the
    /// highest coverage: the depth pass keeps it in the depth buffer (higher coverage, lower
    /// depth), the colour pass draws the fragment equal to it, once (stencil).
    void draw_translucent_lines(const Command& c) {
        gl->UseProgram(line_depth_program.id());
        set_uniform(line_depth_program, "u_mode", 1);
        set_uniform(line_depth_program, "u_depth_top", next_band());
        const int ref = next_stencil_ref();
        gl->BindVertexArray(line_vao.id());
        gl->Enable(GL_DEPTH_TEST);
        gl->ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        gl->DepthMask(GL_TRUE);
        gl->DepthFunc(GL_LESS);
        gl->DrawArrays(GL_LINE_STRIP_ADJACENCY, c.first, c.count);
        gl->ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        gl->DepthMask(GL_FALSE);
        gl->DepthFunc(GL_EQUAL);
        gl->Enable(GL_STENCIL_TEST);
        gl->StencilMask(0xFF);
        gl->StencilFunc(GL_NOTEQUAL, ref, 0xFF);
        gl->StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
        gl->DrawArrays(GL_LINE_STRIP_ADJACENCY, c.first, c.count);
        gl->Disable(GL_STENCIL_TEST);
        gl->Disable(GL_DEPTH_TEST);
    }

    /// Stencil-then-cover with an antialiased edge. Stencil bit 0: inside (even-odd, at pixel
    /// centres); bit 1: done. The edge fringe keeps the distance to the nearest edge in the
    /// depth buffer and draws coverage 0.5 +- distance inside / outside, then the cover quad
    /// fills the rest of the inside and zeroes the stencil.
    void draw_polygon(const Command& c) {
        const int h = target_height;
        auto pixel = [](float v, int size) {  // clamped before the cast: no overflow
            return static_cast<int>(std::clamp(v, 0.0f, static_cast<float>(size)));
        };
        const int x0 = pixel(std::floor(c.lo.x), target_width);
        const int y0 = pixel(std::floor(c.lo.y), h);
        const int x1 = pixel(std::ceil(c.hi.x), target_width);
        const int y1 = pixel(std::ceil(c.hi.y), h);
        if (x1 <= x0 || y1 <= y0) return;
        gl->Enable(GL_SCISSOR_TEST);
        gl->Scissor(x0, h - y1, x1 - x0, y1 - y0);
        gl->StencilMask(0xFF);
        gl->Clear(GL_STENCIL_BUFFER_BIT);
        gl->Disable(GL_SCISSOR_TEST);

        gl->Enable(GL_STENCIL_TEST);
        gl->ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        gl->UseProgram(fill_program.id());
        gl->BindVertexArray(fill_vao.id());
        gl->StencilMask(0x01);
        gl->StencilFunc(GL_ALWAYS, 0, 0xFF);
        gl->StencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
        gl->DrawArrays(GL_TRIANGLE_FAN, c.first, c.count);

        gl->UseProgram(line_depth_program.id());
        set_uniform(line_depth_program, "u_mode", 2);
        set_uniform(line_depth_program, "u_depth_top", next_band());
        gl->BindVertexArray(line_vao.id());
        gl->Disable(GL_STENCIL_TEST);
        gl->Enable(GL_DEPTH_TEST);
        gl->DepthMask(GL_TRUE);
        gl->DepthFunc(GL_LESS);
        gl->DrawArrays(GL_LINE_STRIP_ADJACENCY, c.first + c.count, c.count + 3);

        gl->ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        gl->DepthMask(GL_FALSE);
        gl->DepthFunc(GL_EQUAL);
        gl->Enable(GL_STENCIL_TEST);
        gl->StencilMask(0x02);
        gl->StencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
        for (const bool inside : {true, false}) {
            set_uniform(line_depth_program, "u_inside", inside ? 1 : 0);
            gl->StencilFunc(GL_EQUAL, inside ? 1 : 0, 0x03);
            gl->DrawArrays(GL_LINE_STRIP_ADJACENCY, c.first + c.count, c.count + 3);
        }
        gl->Disable(GL_DEPTH_TEST);

        gl->UseProgram(fill_program.id());
        const float a = std::clamp(c.color.a, 0.0f, 1.0f);
        set_uniform(fill_program, "u_color", glm::vec4(glm::vec3(c.color) * a, a));
        gl->BindVertexArray(fill_vao.id());
        gl->StencilMask(0xFF);
        gl->StencilFunc(GL_EQUAL, 1, 0x03);
        gl->StencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
        gl->DrawArrays(GL_TRIANGLE_STRIP, c.first + 2 * c.count + 3, 4);
        gl->Disable(GL_STENCIL_TEST);
    }

    /// Resolves MSAA, reads the pixels, flips them to top-down rows and un-premultiplies.
    void read_back(io::Image& image) {
        context->make_current();
        if (!fbo) throw Error("read_into() before draw()");
        const int w = target_width, h = target_height;
        GLuint source = fbo.id();
        if (resolve_fbo) {
            gl->BlitNamedFramebuffer(fbo.id(), resolve_fbo.id(), 0, 0, w, h, 0, 0, w, h,
                                     GL_COLOR_BUFFER_BIT, GL_NEAREST);
            source = resolve_fbo.id();
        }
        if (image.width() != w || image.height() != h) image = io::Image(w, h);
        gl->BindFramebuffer(GL_READ_FRAMEBUFFER, source);
        gl->ReadBuffer(GL_COLOR_ATTACHMENT0);
        gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl->ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.bytes().data());
        gl->BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        gl::check_error(*gl, "reading back the frame");

        std::uint8_t* px = image.bytes().data();
        const std::size_t row = static_cast<std::size_t>(w) * 4;
        std::vector<std::uint8_t> tmp(row);
        for (int y = 0; y < h / 2; ++y) {
            std::uint8_t* top = px + static_cast<std::size_t>(y) * row;
            std::uint8_t* bottom = px + static_cast<std::size_t>(h - 1 - y) * row;
            std::copy(top, top + row, tmp.data());
            std::copy(bottom, bottom + row, top);
            std::copy(tmp.data(), tmp.data() + row, bottom);
        }
        const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
        for (std::size_t i = 0; i < n; ++i) {
            std::uint8_t* p = px + i * 4;
            const unsigned alpha = p[3];
            if (alpha == 255) continue;
            if (alpha == 0) {
                p[0] = p[1] = p[2] = 0;
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                const unsigned v = (p[k] * 255u + alpha / 2) / alpha;
                p[k] = static_cast<std::uint8_t>(std::min(v, 255u));
            }
        }
    }
};

Canvas::Canvas(const RenderParams& params) : impl_(std::make_unique<Impl>(params)) {}
Canvas::~Canvas() = default;
Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;

int Canvas::width() const { return impl_->output_width(); }
int Canvas::height() const { return impl_->output_height(); }
float Canvas::scale() const { return impl_->params.scale; }
int Canvas::samples() const { return impl_->params.samples; }
void Canvas::set_cpu_lines_min_segments(int segments) {
    impl_->params.cpu_lines_min_segments = segments;
}
void Canvas::resize(int width, int height) {
    impl_->params.width = width;
    impl_->params.height = height;
}
GlContext& Canvas::context() { return *impl_->context; }

void Canvas::clear(Color background) {
    impl_->background = background;
    impl_->line_vertices.clear();
    impl_->marker_vertices.clear();
    impl_->text_vertices.clear();
    impl_->commands.clear();
}

void Canvas::polyline(std::span<const glm::vec2> points, const LineStyle& style) {
    impl_->add_polyline(points, {}, style.color, style);
}
void Canvas::polyline(std::span<const glm::vec2> points, std::span<const Color> colors,
                      const LineStyle& style) {
    if (colors.size() != points.size()) {
        throw InvalidInput("polyline has " + std::to_string(points.size()) + " points but " +
                           std::to_string(colors.size()) + " colours");
    }
    impl_->add_polyline(points, colors, style.color, style);
}
void Canvas::line(glm::vec2 a, glm::vec2 b, const LineStyle& style) {
    const glm::vec2 points[] = {a, b};
    impl_->add_polyline(points, {}, style.color, style);
}
void Canvas::marker(glm::vec2 center, const MarkerStyle& style) {
    impl_->add_marker(center, glm::vec2(0.5f * style.size), style.shape, style.fill, style.outline,
                      style.outline_width);
}
void Canvas::markers(std::span<const glm::vec2> centers, const MarkerStyle& style) {
    for (const glm::vec2& c : centers) marker(c, style);
}
void Canvas::rect(glm::vec2 min, glm::vec2 max, Color fill, Color outline, float outline_width) {
    const glm::vec2 lo = glm::min(min, max), hi = glm::max(min, max);
    impl_->add_marker(0.5f * (lo + hi), 0.5f * (hi - lo), MarkerShape::square, fill, outline,
                      outline_width);
}
void Canvas::polygon(std::span<const glm::vec2> points, Color fill,
                     const std::optional<LineStyle>& outline) {
    impl_->add_polygon(points, fill);
    if (outline && points.size() >= 2) {
        std::vector<glm::vec2> closed(points.begin(), points.end());
        closed.push_back(points.front());
        impl_->add_polyline(closed, {}, outline->color, *outline);
    }
}

void Canvas::set_font(const text::Font& font) { impl_->set_font(font); }
const text::Font& Canvas::font() {
    if (!impl_->font) impl_->set_font(text::Font::load_default());
    return *impl_->font;
}
void Canvas::text(std::string_view markup, glm::vec2 anchor, const text::TextStyle& style,
                  Color color) {
    impl_->add_text(markup, anchor, style, color);
}

io::Image Canvas::render() {
    io::Image image;
    render_into(image);
    return image;
}
void Canvas::render_into(io::Image& image) {
    impl_->draw();
    impl_->read_back(image);
}
void Canvas::draw() { impl_->draw(); }
void Canvas::save_layer() { impl_->save_layer(); }
void Canvas::draw_over_layer() { impl_->draw(true); }
bool Canvas::has_layer() const { return impl_->layer_saved; }
std::uint64_t Canvas::draws_hash() const { return impl_->draws_hash(); }
void Canvas::read_into(io::Image& image) { impl_->read_back(image); }
std::size_t Canvas::segment_count() const { return impl_->segments; }
std::size_t Canvas::cpu_segment_count() const { return impl_->cpu_segments; }

}  // namespace phasespace::render

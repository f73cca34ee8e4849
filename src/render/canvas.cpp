#include "render/canvas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/error.h"
#include "render/canvas_programs.h"
#include "render/cpu_lines.h"
#include "render/draw_list.h"
#include "render/gl_objects.h"
#include "render/layer.h"
#include "render/shader_library.h"
#include "render/targets.h"

namespace phasespace::render {

namespace {

constexpr int depth_band = 256;   // depth units per two-pass draw (8-bit levels)
constexpr int max_bands = 65000;  // (2^24 - 1) / 256, minus slack

}  // namespace

struct Canvas::Impl {
    RenderParams params;
    std::unique_ptr<GlContext> context;
    const GladGLContext* gl = nullptr;

    CanvasPrograms programs;
    gl::Buffer line_buffer, marker_buffer, text_buffer;
    // Bytes allocated in each buffer: they only grow, so a frame's upload is a copy into
    // memory the driver already has (re-allocating tens of MB each frame costs page faults).
    std::size_t line_capacity = 0, marker_capacity = 0, text_capacity = 0;
    gl::VertexArray line_vao, fill_vao, marker_vao, text_vao;
    gl::VertexArray image_vao;  // no attributes: the image quad is made from gl_VertexID

    // The image draws' texture, re-created when an image of another size comes.
    gl::Texture image_texture;
    int image_texture_width = 0, image_texture_height = 0;

    // Text: the font and its atlas texture (uploaded at the first render after set_font).
    std::optional<text::Font> font;
    gl::Texture atlas;

    // Targets; re-created when the size changes.
    RenderTargets targets;
    CpuLines cpu_lines;
    std::vector<std::uint8_t> cpu_pixels;
    std::vector<LineRange> cpu_ranges;
    Layer layer;

    // The frame.
    DrawList list;
    std::size_t segments = 0, cpu_segments = 0;
    std::uint64_t draws_done = 0;  ///< draw() calls so far
    // Per-render counters of the depth/stencil tricks.
    DepthStencilCounters counters;
    /// draw_within()'s scissor box (GL rows) while it draws, which draws' own scissors keep to
    std::optional<std::array<int, 4>> clip;

    explicit Impl(const RenderParams& p) : params(p), list(p.scale, p.simplify_tolerance) {
        if (params.samples != 1 && params.samples != 4) {
            throw InvalidInput("samples must be 1 or 4, not " + std::to_string(params.samples));
        }
        if (!(params.scale > 0) || !std::isfinite(params.scale)) {
            throw InvalidInput("render scale must be positive");
        }
        if (params.record_only) return;
        context = create_context({params.backend, 16, 16});
        gl = &context->gl();
        programs = build_canvas_programs(*gl, ShaderLibrary(params.shader_dir), aa_margin());
        create_vertex_arrays();
    }

    ~Impl() {
        // GL names must be deleted with their own context current.
        try {
            if (context) context->make_current();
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

    template <class T>
    void set_uniform(const gl::Program& program, const char* name, T value) const {
        render::set_uniform(*gl, program, name, value);
    }

    void create_vertex_arrays() {
        line_buffer = gl::Buffer(*gl);
        marker_buffer = gl::Buffer(*gl);
        text_buffer = gl::Buffer(*gl);
        line_vao = gl::VertexArray(*gl);
        text_vao = gl::VertexArray(*gl);
        fill_vao = gl::VertexArray(*gl);
        marker_vao = gl::VertexArray(*gl);
        image_vao = gl::VertexArray(*gl);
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
        if (targets.ensure(*gl, output_width(), output_height(), params.samples)) layer.drop();
    }

    void add_text(std::string_view markup, glm::vec2 anchor, const text::TextStyle& style,
                  Color color) {
        if (!font) set_font(text::Font::load_default());
        list.add_text(*font, markup, anchor, style, color);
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
        set_uniform(programs.text, "u_edge", font->sdf_edge());
        gl::check_error(*gl, "font atlas texture");
    }

    // --- rendering -------------------------------------------------------------------------

    void require_context() const {
        if (!context) throw Error("a recording canvas (RenderParams::record_only) does not draw");
    }

    void save_layer(const std::span<const PixelRect>* rects = nullptr) {
        require_context();
        context->make_current();
        if (!targets.ready()) throw Error("save_layer() before draw()");
        if (rects != nullptr && layer.saved()) {
            layer.save_rect(*gl, targets.framebuffer(), 0, 0, 0, 0, counters);
            for (const PixelRect& rect : *rects) {
                const GlRect r = gl_rect(rect);
                if (r.x1 > r.x0 && r.y1 > r.y0)
                    layer.save_rect(*gl, targets.framebuffer(), r.x0, r.y0, r.x1, r.y1, counters);
            }
            return;
        }
        layer.save(*gl, targets.framebuffer(), targets.width(), targets.height(), params.samples,
                   counters);
    }

    /// `rect` (top-down) in GL's rows (bottom-up), clamped to the targets.
    struct GlRect {
        int x0, y0, x1, y1;
    };
    GlRect gl_rect(const PixelRect& rect) const {
        const int w = targets.width(), h = targets.height();
        const int x0 = std::clamp(rect.x0, 0, w), x1 = std::clamp(rect.x1, 0, w);
        const int y0 = std::clamp(rect.y0, 0, h), y1 = std::clamp(rect.y1, 0, h);
        return {x0, h - y1, x1, h - y0};
    }

    void draw(bool over_layer = false, const std::span<const PixelRect>* restore = nullptr) {
        require_context();
        context->make_current();
        ensure_targets();  // new targets drop the layer: draw_over_layer() then throws
        if (over_layer && !layer.saved()) throw Error("draw_over_layer() without a saved layer");
        begin_frame(over_layer, restore);
        upload(line_buffer, line_capacity, list.line_vertices());
        upload(marker_buffer, marker_capacity, list.marker_vertices());
        upload(text_buffer, text_capacity, list.text_vertices());
        if (!list.text_vertices().empty()) ensure_atlas();

        segments = 0;
        cpu_segments = 0;
        ++draws_done;
        const std::vector<DrawCommand>& commands = list.commands();
        for (std::size_t i = 0; i < commands.size();) i = draw_commands_from(i);
        gl->Finish();
        gl::check_error(*gl, "rendering");
    }

    /// Binds the framebuffer and sets the state every draw starts from; the frame starts from
    /// the saved layer or is cleared to the background.
    void begin_frame(bool over_layer, const std::span<const PixelRect>* restore) {
        const int w = targets.width(), h = targets.height();
        const glm::vec2 viewport{static_cast<float>(w), static_cast<float>(h)};
        for (const gl::Program* p :
             {&programs.line, &programs.line_solid, &programs.line_depth, &programs.marker,
              &programs.fill, &programs.text, &programs.image}) {
            set_uniform(*p, "u_viewport", viewport);
        }
        gl->BindFramebuffer(GL_FRAMEBUFFER, targets.framebuffer().id());
        gl->Viewport(0, 0, w, h);
        gl->Disable(GL_SCISSOR_TEST);
        gl->Disable(GL_DEPTH_TEST);
        gl->Disable(GL_STENCIL_TEST);
        gl->Disable(GL_CULL_FACE);
        gl->ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        gl->DepthMask(GL_TRUE);
        gl->StencilMask(0xFF);
        const Color background = list.background();
        const float a = std::clamp(background.a, 0.0f, 1.0f);
        if (over_layer && restore != nullptr) {
            counters = layer.restore_rect(*gl, targets.framebuffer(), 0, 0, 0, 0);
            for (const PixelRect& rect : *restore) {
                const GlRect r = gl_rect(rect);
                if (r.x1 > r.x0 && r.y1 > r.y0)
                    layer.restore_rect(*gl, targets.framebuffer(), r.x0, r.y0, r.x1, r.y1);
            }
        } else if (over_layer) {
            counters = layer.restore(*gl, targets.framebuffer(), w, h);
        } else {
            gl->ClearColor(background.r * a, background.g * a, background.b * a, a);
            gl->ClearDepth(1.0);
            gl->ClearStencil(0);
            gl->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
            counters = {};
        }
        gl->DepthMask(GL_FALSE);
        gl->Enable(GL_BLEND);
        gl->BlendEquation(GL_FUNC_ADD);
        gl->BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied "over"
    }

    /// Draws the command at `i` and those after it that go in the same GL call; returns the
    /// index of the first command not drawn.
    std::size_t draw_commands_from(std::size_t i) {
        const DrawCommand& c = list.commands()[i];
        switch (c.kind) {
            case DrawKind::lines:
                return draw_line_batch(i);
            case DrawKind::translucent_lines:
                segments += static_cast<std::size_t>(c.count - 3);
                draw_translucent_lines(c);
                return i + 1;
            case DrawKind::markers: {
                GLsizei n = 0;
                const std::size_t j = contiguous_run(i, n);
                gl->UseProgram(programs.marker.id());
                gl->BindVertexArray(marker_vao.id());
                gl->DrawArrays(GL_POINTS, c.first, n);
                return j;
            }
            case DrawKind::polygon:
                draw_polygon(c);
                return i + 1;
            case DrawKind::image:
                draw_image(c);
                return i + 1;
            case DrawKind::text: {
                GLsizei n = 0;
                const std::size_t j = contiguous_run(i, n);
                gl->UseProgram(programs.text.id());
                gl->BindVertexArray(text_vao.id());
                gl->BindTextureUnit(0, atlas.id());
                gl->DrawArrays(GL_TRIANGLES, c.first, n);
                return j;
            }
        }
        return i + 1;
    }

    /// An image command: its pixels uploaded into the image texture (RGBA8, row 0 at v 0), drawn
    /// as a quad over its rectangle with nearest filtering, premultiplied in the shader.
    void draw_image(const DrawCommand& c) {
        const io::Image& image = list.images()[static_cast<std::size_t>(c.first)];
        if (!image_texture || image_texture_width != image.width() ||
            image_texture_height != image.height()) {
            image_texture = gl::Texture(*gl, GL_TEXTURE_2D);
            const GLuint id = image_texture.id();
            gl->TextureStorage2D(id, 1, GL_RGBA8, image.width(), image.height());
            gl->TextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            gl->TextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            gl->TextureParameteri(id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            gl->TextureParameteri(id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            image_texture_width = image.width();
            image_texture_height = image.height();
        }
        gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl->TextureSubImage2D(image_texture.id(), 0, 0, 0, image.width(), image.height(), GL_RGBA,
                              GL_UNSIGNED_BYTE, image.bytes().data());
        set_uniform(programs.image, "u_lo", c.lo);
        set_uniform(programs.image, "u_hi", c.hi);
        gl->UseProgram(programs.image.id());
        gl->BindVertexArray(image_vao.id());
        gl->BindTextureUnit(0, image_texture.id());
        gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        gl::check_error(*gl, "drawing an image");
    }

    /// The end of the run of commands from `i` of i's kind whose vertices follow each other,
    /// and in `n` how many vertices they have.
    std::size_t contiguous_run(std::size_t i, GLsizei& n) const {
        const std::vector<DrawCommand>& commands = list.commands();
        const DrawCommand& c = commands[i];
        n = 0;
        std::size_t j = i;
        for (;
             j < commands.size() && commands[j].kind == c.kind && commands[j].first == c.first + n;
             ++j) {
            n += commands[j].count;
        }
        return j;
    }

    /// The opaque polylines from `i` of one variant (solid or not) in one call: on the CPU
    /// when they are many (RenderParams::cpu_lines_min_segments), else in one GL multi-draw.
    std::size_t draw_line_batch(std::size_t i) {
        const std::vector<DrawCommand>& commands = list.commands();
        const DrawCommand& c = commands[i];
        batch_firsts.clear();
        batch_counts.clear();
        std::size_t batch = 0;
        std::size_t j = i;
        for (; j < commands.size() && commands[j].kind == DrawKind::lines &&
               commands[j].solid == c.solid;
             ++j) {
            batch_firsts.push_back(commands[j].first);
            batch_counts.push_back(commands[j].count);
            batch += static_cast<std::size_t>(commands[j].count - 3);
        }
        segments += batch;
        if (c.solid && params.samples == 1 && params.cpu_lines_min_segments >= 0 &&
            batch >= static_cast<std::size_t>(params.cpu_lines_min_segments)) {
            draw_lines_on_cpu(batch_firsts, batch_counts);
            cpu_segments += batch;
        } else {
            draw_lines(c.solid, batch_firsts, batch_counts);
        }
        return j;
    }
    std::vector<GLint> batch_firsts;  // draw_line_batch's scratch
    std::vector<GLsizei> batch_counts;

    void draw_lines(bool solid, const std::vector<GLint>& firsts,
                    const std::vector<GLsizei>& counts) {
        if (solid) {
            gl->UseProgram(programs.line_solid.id());
        } else {
            gl->UseProgram(programs.line.id());
            set_uniform(programs.line, "u_mode", 0);
        }
        gl->BindVertexArray(line_vao.id());
        gl->MultiDrawArrays(GL_LINE_STRIP_ADJACENCY, firsts.data(), counts.data(),
                            static_cast<GLsizei>(firsts.size()));
    }

    /// The CPU line path (cpu_lines.h): the part of the frame the lines can reach is read back
    /// into a frame-sized buffer, at its place (the lines keep their coordinates, so the bytes
    /// are those of a whole-frame read-back), the lines are blended into it in draw order, and
    /// that part is uploaded again; GL draws on from there. A batch of a few tick marks costs
    /// its rectangle, not twice the frame (a density figure has a batch per tick).
    void draw_lines_on_cpu(const std::vector<GLint>& firsts, const std::vector<GLsizei>& counts) {
        const int w = targets.width(), h = targets.height();
        cpu_pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
        cpu_ranges.clear();
        for (std::size_t k = 0; k < firsts.size(); ++k) {
            cpu_ranges.push_back(
                {static_cast<std::size_t>(firsts[k]), static_cast<std::size_t>(counts[k])});
        }
        // every pixel a segment covers lies within half its width + 0.5 px of it (cpu_lines.h)
        const std::vector<LineVertex>& v = list.line_vertices();
        glm::vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
        for (const LineRange& r : cpu_ranges)
            for (std::size_t i = r.first; i < r.first + r.count; ++i) {
                const glm::vec2 p = v[i].pos;
                if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
                const float reach = v[i].style.x + 2.5f;
                lo = glm::min(lo, p - reach);
                hi = glm::max(hi, p + reach);
            }
        if (lo.x > hi.x) return;  // no finite vertex: nothing to draw
        const auto clamp_to = [](float x, int n) {
            return static_cast<int>(std::clamp(x, 0.0f, static_cast<float>(n)));
        };
        const PixelRect top_down{clamp_to(std::floor(lo.x), w), clamp_to(std::floor(lo.y), h),
                                 clamp_to(std::ceil(hi.x), w), clamp_to(std::ceil(hi.y), h)};
        if (top_down.empty()) return;
        const GlRect r = gl_rect(top_down);
        std::uint8_t* at = cpu_pixels.data() + (static_cast<std::size_t>(r.y0) * w + r.x0) * 4;
        gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl->PixelStorei(GL_PACK_ROW_LENGTH, w);
        gl->ReadPixels(r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0, GL_RGBA, GL_UNSIGNED_BYTE, at);
        gl->PixelStorei(GL_PACK_ROW_LENGTH, 0);
        cpu_lines.draw(v, cpu_ranges, cpu_pixels, w, h);
        gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl->PixelStorei(GL_UNPACK_ROW_LENGTH, w);
        gl->TextureSubImage2D(targets.color_texture().id(), 0, r.x0, r.y0, r.x1 - r.x0, r.y1 - r.y0,
                              GL_RGBA, GL_UNSIGNED_BYTE, at);
        gl->PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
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
        if (counters.band >= max_bands) {
            gl->DepthMask(GL_TRUE);
            gl->Clear(GL_DEPTH_BUFFER_BIT);
            counters.band = 0;
        }
        const int top = 16777214 - counters.band * depth_band;
        ++counters.band;
        return static_cast<float>(top);
    }
    /// A stencil value no pixel holds yet.
    int next_stencil_ref() {
        if (++counters.stencil_ref > 255) {
            gl->StencilMask(0xFF);
            gl->Clear(GL_STENCIL_BUFFER_BIT);
            counters.stencil_ref = 1;
        }
        return counters.stencil_ref;
    }

    /// Two passes so overlapping segment quads of one polyline blend once per pixel, with the
    /// highest coverage: the depth pass keeps it in the depth buffer (higher coverage, lower
    /// depth), the colour pass draws the fragment equal to it, once (stencil).
    void draw_translucent_lines(const DrawCommand& c) {
        gl->UseProgram(programs.line_depth.id());
        set_uniform(programs.line_depth, "u_mode", 1);
        set_uniform(programs.line_depth, "u_depth_top", next_band());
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
    void draw_polygon(const DrawCommand& c) {
        const int h = targets.height();
        auto pixel = [](float v, int size) {  // clamped before the cast: no overflow
            return static_cast<int>(std::clamp(v, 0.0f, static_cast<float>(size)));
        };
        const int x0 = pixel(std::floor(c.lo.x), targets.width());
        const int y0 = pixel(std::floor(c.lo.y), h);
        const int x1 = pixel(std::ceil(c.hi.x), targets.width());
        const int y1 = pixel(std::ceil(c.hi.y), h);
        if (x1 <= x0 || y1 <= y0) return;
        gl->Enable(GL_SCISSOR_TEST);
        scissor_within_clip(x0, h - y1, x1, h - y0);
        gl->StencilMask(0xFF);
        gl->Clear(GL_STENCIL_BUFFER_BIT);
        end_scissor();

        gl->Enable(GL_STENCIL_TEST);
        gl->ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        gl->UseProgram(programs.fill.id());
        gl->BindVertexArray(fill_vao.id());
        gl->StencilMask(0x01);
        gl->StencilFunc(GL_ALWAYS, 0, 0xFF);
        gl->StencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
        gl->DrawArrays(GL_TRIANGLE_FAN, c.first, c.count);

        gl->UseProgram(programs.line_depth.id());
        set_uniform(programs.line_depth, "u_mode", 2);
        set_uniform(programs.line_depth, "u_depth_top", next_band());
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
            set_uniform(programs.line_depth, "u_inside", inside ? 1 : 0);
            gl->StencilFunc(GL_EQUAL, inside ? 1 : 0, 0x03);
            gl->DrawArrays(GL_LINE_STRIP_ADJACENCY, c.first + c.count, c.count + 3);
        }
        gl->Disable(GL_DEPTH_TEST);

        gl->UseProgram(programs.fill.id());
        const float a = std::clamp(c.color.a, 0.0f, 1.0f);
        set_uniform(programs.fill, "u_color", glm::vec4(glm::vec3(c.color) * a, a));
        gl->BindVertexArray(fill_vao.id());
        gl->StencilMask(0xFF);
        gl->StencilFunc(GL_EQUAL, 1, 0x03);
        gl->StencilOp(GL_ZERO, GL_ZERO, GL_ZERO);
        gl->DrawArrays(GL_TRIANGLE_STRIP, c.first + 2 * c.count + 3, 4);
        gl->Disable(GL_STENCIL_TEST);
    }

    /// Sets the scissor box to GL's [x0, x1) x [y0, y1) within draw_within()'s clip.
    void scissor_within_clip(int x0, int y0, int x1, int y1) {
        if (clip) {
            x0 = std::max(x0, (*clip)[0]), y0 = std::max(y0, (*clip)[1]);
            x1 = std::min(x1, (*clip)[2]), y1 = std::min(y1, (*clip)[3]);
        }
        gl->Scissor(x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0));
    }
    /// Ends a draw's own scissor: back to draw_within()'s clip, or none.
    void end_scissor() {
        if (!clip) {
            gl->Disable(GL_SCISSOR_TEST);
            return;
        }
        const auto& c = *clip;
        gl->Scissor(c[0], c[1], c[2] - c[0], c[3] - c[1]);
    }

    /// Whether the CPU line path could draw some of the list (it reads back and rewrites the
    /// whole frame, past any scissor).
    bool may_draw_lines_on_cpu() const {
        if (params.samples != 1 || params.cpu_lines_min_segments < 0) return false;
        std::size_t solid = 0;
        for (const DrawCommand& c : list.commands())
            if (c.kind == DrawKind::lines && c.solid)
                solid += static_cast<std::size_t>(c.count - 3);
        return solid >= static_cast<std::size_t>(params.cpu_lines_min_segments);
    }

    /// Canvas::draw_within: one pass of the draws per rectangle, each restoring the layer there
    /// and drawing under a scissor of it (every pass with the layer's counters: the pixels are
    /// those of a whole draw_over_layer()).
    bool draw_within(std::span<const PixelRect> rects) {
        require_context();
        context->make_current();
        ensure_targets();
        if (!layer.saved()) throw Error("draw_within() without a saved layer");
        if (may_draw_lines_on_cpu()) return false;
        upload(line_buffer, line_capacity, list.line_vertices());
        upload(marker_buffer, marker_capacity, list.marker_vertices());
        upload(text_buffer, text_capacity, list.text_vertices());
        if (!list.text_vertices().empty()) ensure_atlas();
        ++draws_done;
        std::size_t pass_segments = 0;
        for (const PixelRect& rect : rects) {
            const GlRect r = gl_rect(rect);
            if (r.x1 <= r.x0 || r.y1 <= r.y0) continue;
            const PixelRect one[] = {rect};
            const std::span<const PixelRect> restore = one;
            begin_frame(true, &restore);
            clip = {r.x0, r.y0, r.x1, r.y1};
            gl->Enable(GL_SCISSOR_TEST);
            end_scissor();
            segments = 0;
            cpu_segments = 0;
            const std::vector<DrawCommand>& commands = list.commands();
            for (std::size_t i = 0; i < commands.size();) i = draw_commands_from(i);
            pass_segments = segments;
            clip.reset();
            gl->Disable(GL_SCISSOR_TEST);
        }
        segments = pass_segments;
        gl->Finish();
        gl::check_error(*gl, "rendering");
        return true;
    }

    std::vector<DrawPrint> draw_prints() const {
        return list.prints(output_width(), output_height(), aa_margin());
    }

    void read_back(io::Image& image) {
        require_context();
        context->make_current();
        if (!targets.ready()) throw Error("read_into() before draw()");
        targets.read_back(*gl, image);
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
GlContext& Canvas::context() {
    impl_->require_context();
    return *impl_->context;
}
void Canvas::begin_region(glm::vec2 min, glm::vec2 max, RegionRaster raster) {
    impl_->list.begin_region(min, max, raster);
}
void Canvas::end_region() { impl_->list.end_region(); }
const DrawList& Canvas::draw_list() const { return impl_->list; }

void Canvas::clear(Color background) { impl_->list.clear(background); }
void Canvas::reserve_line_points(std::size_t points) { impl_->list.reserve_line_points(points); }

void Canvas::polyline(std::span<const glm::vec2> points, const LineStyle& style) {
    impl_->list.add_polyline(points, {}, style.color, style);
}
void Canvas::polyline(std::span<const glm::vec2> points, std::span<const Color> colors,
                      const LineStyle& style) {
    if (colors.size() != points.size()) {
        throw InvalidInput("polyline has " + std::to_string(points.size()) + " points but " +
                           std::to_string(colors.size()) + " colours");
    }
    impl_->list.add_polyline(points, colors, style.color, style);
}
void Canvas::line(glm::vec2 a, glm::vec2 b, const LineStyle& style) {
    const glm::vec2 points[] = {a, b};
    impl_->list.add_polyline(points, {}, style.color, style);
}
void Canvas::marker(glm::vec2 center, const MarkerStyle& style) {
    impl_->list.add_marker(center, glm::vec2(0.5f * style.size), style.shape, style.fill,
                           style.outline, style.outline_width);
}
void Canvas::markers(std::span<const glm::vec2> centers, const MarkerStyle& style) {
    for (const glm::vec2& c : centers) marker(c, style);
}
void Canvas::rect(glm::vec2 min, glm::vec2 max, Color fill, Color outline, float outline_width) {
    const glm::vec2 lo = glm::min(min, max), hi = glm::max(min, max);
    impl_->list.add_marker(0.5f * (lo + hi), 0.5f * (hi - lo), MarkerShape::square, fill, outline,
                           outline_width);
}
void Canvas::polygon(std::span<const glm::vec2> points, Color fill,
                     const std::optional<LineStyle>& outline) {
    impl_->list.add_polygon(points, fill);
    if (outline && points.size() >= 2) {
        std::vector<glm::vec2> closed(points.begin(), points.end());
        closed.push_back(points.front());
        impl_->list.add_polyline(closed, {}, outline->color, *outline);
    }
}

io::Image& Canvas::image(glm::vec2 min, glm::vec2 max, int width, int height) {
    return impl_->list.add_image(min, max, width, height);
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
void Canvas::save_layer(std::span<const PixelRect> rects) { impl_->save_layer(&rects); }
void Canvas::draw_over_layer() { impl_->draw(true); }
void Canvas::draw_over_layer(std::span<const PixelRect> restore) { impl_->draw(true, &restore); }
std::uint64_t Canvas::draws_done() const { return impl_->draws_done; }
PixelRect Canvas::draws_bounds() const {
    return impl_->list.bounds(impl_->output_width(), impl_->output_height(), impl_->aa_margin());
}
std::vector<PixelRect> Canvas::draws_rects() const {
    return impl_->list.rects(impl_->output_width(), impl_->output_height(), impl_->aa_margin());
}
void Canvas::read_rects_into(io::Image& image, std::span<const PixelRect> rects) {
    impl_->require_context();
    impl_->context->make_current();
    if (!impl_->targets.ready()) throw Error("read_rects_into() before draw()");
    for (const PixelRect& r : rects)
        impl_->targets.read_back_rect(*impl_->gl, image, r.x0, r.y0, r.x1, r.y1);
}
bool Canvas::draw_within(std::span<const PixelRect> rects) { return impl_->draw_within(rects); }
std::vector<DrawPrint> Canvas::draw_prints() const { return impl_->draw_prints(); }
bool Canvas::has_layer() const { return impl_->layer.saved(); }
std::uint64_t Canvas::draws_hash() const { return impl_->list.hash(); }
void Canvas::read_into(io::Image& image) { impl_->read_back(image); }
std::size_t Canvas::segment_count() const { return impl_->segments; }
std::size_t Canvas::cpu_segment_count() const { return impl_->cpu_segments; }

}  // namespace phasespace::render

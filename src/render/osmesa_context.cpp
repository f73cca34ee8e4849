// The OSMesa backend: a core 4.5 context from OSMesaCreateContextAttribs with a small RGBA
// buffer of its own (rendering goes into FBOs).
#include <GL/osmesa.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "render/gl_context.h"
#include "render/gl_loader.h"

namespace phasespace::render::detail {

namespace {

class OsmesaContext final : public GlContext {
  public:
    explicit OsmesaContext(const ContextParams& params)
        : width_(std::clamp(params.width, 1, 4096)), height_(std::clamp(params.height, 1, 4096)) {
        const int attribs[] = {OSMESA_FORMAT,
                               OSMESA_RGBA,
                               OSMESA_DEPTH_BITS,
                               0,
                               OSMESA_STENCIL_BITS,
                               0,
                               OSMESA_ACCUM_BITS,
                               0,
                               OSMESA_PROFILE,
                               OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION,
                               4,
                               OSMESA_CONTEXT_MINOR_VERSION,
                               5,
                               0};
        context_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (context_ == nullptr) {
            throw Error(
                "osmesa: OSMesaCreateContextAttribs failed to create an OpenGL 4.5 core "
                "context");
        }
        buffer_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4);
        try {
            make_current();
            gl_ = load_gl(&OSMesaGetProcAddress, "osmesa");
        } catch (...) {
            OSMesaDestroyContext(context_);
            throw;
        }
    }
    ~OsmesaContext() override {
        if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
        OSMesaDestroyContext(context_);
    }

    void make_current() override {
        if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
            throw Error("osmesa: OSMesaMakeCurrent failed");
        }
    }
    Backend backend() const override { return Backend::osmesa; }
    const GladGLContext& gl() const override { return *gl_; }

  private:
    int width_;
    int height_;
    OSMesaContext context_ = nullptr;
    std::vector<std::uint8_t> buffer_;
    GladTable gl_;
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context(const ContextParams& params) {
    return std::make_unique<OsmesaContext>(params);
}

}  // namespace phasespace::render::detail

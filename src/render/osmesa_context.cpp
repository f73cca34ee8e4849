// The OSMesa backend: a core 4.5 context from OSMesaCreateContextAttribs with a small RGBA
// buffer of its own (rendering goes into FBOs). libOSMesa is opened with dlopen on the first
// context (see open_backend_library): it pulls in libLLVM, whose relocations alone would cost
// every command ~0.1 s of start-up if it were linked.
#include <GL/osmesa.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "render/gl_context.h"
#include "render/gl_loader.h"

namespace phasespace::render::detail {

namespace {

/// The OSMesa entry points phasespace calls, resolved from the library once.
struct OsmesaApi {
    decltype(&OSMesaCreateContextAttribs) create_context_attribs;
    decltype(&OSMesaDestroyContext) destroy_context;
    decltype(&OSMesaMakeCurrent) make_current;
    decltype(&OSMesaGetCurrentContext) get_current_context;
    decltype(&OSMesaGetProcAddress) get_proc_address;
};

/// Loads libOSMesa on first use; throws Error "osmesa: cannot load ..." if it is not there (and
/// tries again on the next call).
const OsmesaApi& osmesa() {
    static const OsmesaApi api = [] {
        void* lib = open_backend_library("osmesa", {"libOSMesa.so.8", "libOSMesa.so"});
#define PHASESPACE_OSMESA_FN(name) backend_function<decltype(&name)>(lib, "osmesa", #name)
        return OsmesaApi{
            PHASESPACE_OSMESA_FN(OSMesaCreateContextAttribs),
            PHASESPACE_OSMESA_FN(OSMesaDestroyContext),
            PHASESPACE_OSMESA_FN(OSMesaMakeCurrent),
            PHASESPACE_OSMESA_FN(OSMesaGetCurrentContext),
            PHASESPACE_OSMESA_FN(OSMesaGetProcAddress),
        };
#undef PHASESPACE_OSMESA_FN
    }();
    return api;
}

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
        context_ = osmesa().create_context_attribs(attribs, nullptr);
        if (context_ == nullptr) {
            throw Error(
                "osmesa: OSMesaCreateContextAttribs failed to create an OpenGL 4.5 core "
                "context");
        }
        buffer_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4);
        try {
            make_current();
            gl_ = load_gl(osmesa().get_proc_address, "osmesa");
        } catch (...) {
            osmesa().destroy_context(context_);
            throw;
        }
    }
    ~OsmesaContext() override {
        const OsmesaApi& api = osmesa();
        if (api.get_current_context() == context_) api.make_current(nullptr, nullptr, 0, 0, 0);
        api.destroy_context(context_);
    }

    void make_current() override {
        if (!osmesa().make_current(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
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

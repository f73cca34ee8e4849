#include <gtest/gtest.h>

#include "core/error.h"
#include "render/backend.h"
#include "render/gl_context.h"

namespace phasespace::render {
namespace {

TEST(Backend, NamesRoundTripAndUnknownNamesAreRejected) {
    for (const auto& entry : backend_names) {
        EXPECT_EQ(parse_backend(entry.name), entry.backend);
        EXPECT_EQ(backend_name(entry.backend), entry.name);
    }
    EXPECT_THROW(parse_backend("vulkan"), InvalidInput);
    EXPECT_NE(resolve_backend(Backend::auto_), Backend::auto_);
    EXPECT_EQ(resolve_backend(Backend::auto_),
              backend_available(Backend::osmesa) ? Backend::osmesa : Backend::egl);
}

TEST(Backend, AnUnbuiltBackendIsAnErrorNamingIt) {
    for (const Backend b : {Backend::osmesa, Backend::egl}) {
        if (backend_available(b)) continue;
        try {
            create_context({b, 16, 16});
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(backend_name(b)), std::string::npos);
        }
    }
}

class ContextTest : public ::testing::TestWithParam<Backend> {};

TEST_P(ContextTest, GivesOpenGl45CoreWithGlsl450AndMultisampling) {
    if (!backend_available(GetParam())) GTEST_SKIP() << "backend not built";
    auto context = create_context({GetParam(), 16, 16});
    EXPECT_EQ(context->backend(), GetParam());
    const GlInfo info = context->info();
    EXPECT_EQ(info.version.rfind("4.5", 0), 0u) << info.version;
    EXPECT_EQ(info.glsl_version.rfind("4.50", 0), 0u) << info.glsl_version;
    EXPECT_NE(info.renderer.find("llvmpipe"), std::string::npos) << info.renderer;
    EXPECT_GE(info.max_samples, 4);
    EXPECT_GE(info.max_renderbuffer_size, 16384);
    EXPECT_GE(info.max_texture_size, 16384);
}

TEST_P(ContextTest, TwoContextsOfOneBackendCoexist) {
    if (!backend_available(GetParam())) GTEST_SKIP() << "backend not built";
    auto a = create_context({GetParam(), 16, 16});
    auto b = create_context({GetParam(), 16, 16});
    EXPECT_EQ(a->info().version, b->info().version);
}

INSTANTIATE_TEST_SUITE_P(Backends, ContextTest, ::testing::Values(Backend::osmesa, Backend::egl),
                         [](const auto& param) { return std::string(backend_name(param.param)); });

}  // namespace
}  // namespace phasespace::render

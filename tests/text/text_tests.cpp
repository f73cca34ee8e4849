#include <gtest/gtest.h>
#include "render/font.h"
TEST(Font, Smoke) {
    auto f = phasespace::render::Font::load_default();
    EXPECT_GT(f.atlas_height(), 0);
}

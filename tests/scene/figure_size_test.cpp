// figure.size, figure.dpi, figure.format and [[panel]] raster: the vector figure keys.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/scene.h"
#include "scene_test_util.h"

namespace phasespace {
namespace {

using test::error_of;

scene::Scene parse(const std::string& text, const std::vector<std::string>& sets = {}) {
    return scene::parse_scene(text, "x.toml", sets);
}

TEST(FigureSize, UnitsArePointsAndTheLogicalSizeIs96PxAnInch) {
    const scene::Scene s = parse("[figure]\nsize = \"16cm x 9cm\"\n");
    ASSERT_TRUE(s.figure.size_pt);
    EXPECT_NEAR((*s.figure.size_pt)[0], 16 / 2.54 * 72, 1e-9);  // 453.54 pt
    EXPECT_NEAR((*s.figure.size_pt)[1], 9 / 2.54 * 72, 1e-9);
    EXPECT_EQ(s.figure.width, 605);   // 16 / 2.54 x 96 = 604.7
    EXPECT_EQ(s.figure.height, 340);  // 9 / 2.54 x 96 = 340.2
    struct Case {
        const char* text;
        double w, h;
    };
    for (const Case& c :
         {Case{"85mm x 60mm", 85 / 25.4 * 72, 60 / 25.4 * 72}, Case{"3.5in x 2in", 252, 144},
          Case{"400pt x 300pt", 400, 300}, Case{" 4in  X 3in ", 288, 216},
          Case{"4in \xC3\x97 3in", 288, 216}, Case{"12.8cm x 7.2cm", 362.8346, 204.0945}}) {
        const scene::Scene t = parse(std::string("[figure]\nsize = \"") + c.text + "\"\n");
        ASSERT_TRUE(t.figure.size_pt) << c.text;
        EXPECT_NEAR((*t.figure.size_pt)[0], c.w, 1e-3) << c.text;
        EXPECT_NEAR((*t.figure.size_pt)[1], c.h, 1e-3) << c.text;
    }
}

TEST(FigureSize, SizeReplacesWidthAndHeightAndDpiSetsTheScale) {
    const scene::Scene s = parse(
        "[figure]\nwidth = 1920\nheight = 1080\nsize = \"3in x 2in\"\n"
        "dpi = 300\n");
    EXPECT_EQ(s.figure.width, 288);
    EXPECT_EQ(s.figure.height, 192);
    EXPECT_FLOAT_EQ(s.figure.scale, 300.0f / 96.0f);
    ASSERT_TRUE(s.figure.dpi);
    EXPECT_EQ(*s.figure.dpi, 300);
    // a --set of the size (what --preset does) replaces the file's width and height too
    const scene::Scene p =
        parse("[figure]\nwidth = 1920\nheight = 1080\n", {"figure.size=\"12.8cm x 7.2cm\""});
    EXPECT_EQ(p.figure.width, 484);  // 12.8 / 2.54 x 96 = 483.8
    EXPECT_EQ(p.figure.height, 272);
}

TEST(FigureSize, BadSizesNameTheKeyAndThePlace) {
    EXPECT_EQ(error_of("[figure]\nsize = \"16 x 9\"\n"),
              "x.toml:2:8: figure.size: expected \"WIDTH x HEIGHT\" with units cm, mm, in or pt "
              "(\"16cm x 9cm\"), got \"16 x 9\"");
    EXPECT_NE(error_of("[figure]\nsize = \"16cm x 9furlong\"\n").find("figure.size: expected"),
              std::string::npos);
    EXPECT_NE(error_of("[figure]\nsize = \"16cm x 9cm x 2cm\"\n").find("figure.size: expected"),
              std::string::npos);
    EXPECT_NE(error_of("[figure]\nsize = 16\n").find("figure.size"), std::string::npos);
    EXPECT_EQ(error_of("[figure]\nsize = \"1mm x 9cm\"\n"),
              "x.toml:2:8: figure.size: each side must be 12 pt to 12288 pt, got 2.835 pt");
    EXPECT_NE(error_of("[figure]\nsize = \"200in x 9cm\"\n").find("each side must be"),
              std::string::npos);
    EXPECT_EQ(error_of("[figure]\nscale = 2\ndpi = 300\n"),
              "x.toml:3:7: figure.dpi: give figure.dpi or figure.scale, not both");
    EXPECT_NE(error_of("[figure]\ndpi = 10\n").find("figure.dpi"), std::string::npos);
}

TEST(FigureFormat, FormatOutputNamesAndPanelRaster) {
    const scene::Scene s = parse(
        "[figure]\nformat = \"svg\"\noutput = \"a.pdf\"\n[[panel]]\nkind = \"phase\"\n"
        "raster = \"never\"\n[[panel]]\nkind = \"energy\"\nraster = \"always\"\n"
        "[[panel]]\nkind = \"energy\"\n");
    ASSERT_TRUE(s.figure.format);
    EXPECT_EQ(*s.figure.format, scene::Format::svg);
    EXPECT_EQ(s.figure.output, "a.pdf");
    ASSERT_EQ(s.panels.size(), 3u);
    EXPECT_EQ(s.panels[0].raster, scene::Raster::never);
    EXPECT_EQ(s.panels[1].raster, scene::Raster::always);
    EXPECT_EQ(s.panels[2].raster, scene::Raster::automatic);
    EXPECT_FALSE(parse("[figure]\ntitle = \"x\"\n").figure.format);
    EXPECT_NE(error_of("[figure]\nformat = \"eps\"\n").find("figure.format"), std::string::npos);
    EXPECT_NE(error_of("[figure]\noutput = \"a.eps\"\n")
                  .find("expected a file name ending in .png, .pdf or .svg"),
              std::string::npos);
    EXPECT_NE(error_of("[[panel]]\nraster = \"maybe\"\n").find("raster"), std::string::npos);
}

TEST(FigureFormat, TheNewKeysSurviveToToml) {
    const scene::Scene s = parse(
        "[figure]\nsize = \"16cm x 9cm\"\ndpi = 300\nformat = \"pdf\"\n[[panel]]\n"
        "kind = \"phase\"\nraster = \"always\"\n");
    const scene::Scene back = parse(scene::to_toml(s));
    EXPECT_EQ(back.figure.width, s.figure.width);
    EXPECT_EQ(back.figure.height, s.figure.height);
    EXPECT_EQ(back.figure.format, s.figure.format);
    EXPECT_EQ(back.figure.dpi, s.figure.dpi);
    EXPECT_EQ(back.figure.scale, s.figure.scale);
    ASSERT_TRUE(back.figure.size_pt);
    EXPECT_NEAR((*back.figure.size_pt)[0], (*s.figure.size_pt)[0], 1e-3);
    EXPECT_EQ(back.panels.at(0).raster, scene::Raster::always);
}

}  // namespace
}  // namespace phasespace

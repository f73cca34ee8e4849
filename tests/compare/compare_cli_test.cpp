// `phasespace compare` run as a user runs it: exit codes, messages, the JSON report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../app/cli_test.h"
#include "io/png.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run_phasespace;
using ::testing::HasSubstr;

struct Files {
    fs::path dir, a, b, same, small, mask;
};

/// 10x8 grey images: `a`, `b` with black pixels at (2, 2) and (7, 5), `same` = a, `small` 9x8.
Files make_files(const std::string& name) {
    Files f;
    f.dir = test::scratch_dir("compare-cli-" + name);
    io::Image a(10, 8, {100, 150, 200, 255}), b = a;
    b.set(2, 2, {0, 0, 0, 255});
    b.set(7, 5, {0, 0, 0, 255});
    f.a = f.dir / "a.png", f.b = f.dir / "b.png", f.same = f.dir / "same.png";
    f.small = f.dir / "small.png", f.mask = f.dir / "mask.png";
    io::write_png(f.a, a);
    io::write_png(f.b, b);
    io::write_png(f.same, a);
    io::write_png(f.small, io::Image(9, 8, {100, 150, 200, 255}));
    io::Image mask(10, 8, {0, 0, 0, 255});
    mask.set(7, 5, {255, 255, 255, 255});
    io::write_png(f.mask, mask);
    return f;
}

/// `p` quoted for the shell (the names here hold no single quote).
std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

TEST(CompareCli, IdenticalImagesMatch) {
    const Files f = make_files("identical");
    const auto r = run_phasespace("compare " + q(f.a) + " " + q(f.same));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("match"));
    EXPECT_THAT(r.out, HasSubstr("identical"));
}

TEST(CompareCli, DifferingImagesExitOneAndToleranceMakesThemPass) {
    const Files f = make_files("differs");
    auto r = run_phasespace("compare " + q(f.a) + " " + q(f.b));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.out, HasSubstr("differing  2 of 80 pixels"));
    r = run_phasespace("compare " + q(f.a) + " " + q(f.b) + " --max-diff-pixels 2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    r = run_phasespace("compare " + q(f.a) + " " + q(f.b) + " --ignore 0,0,4,4 --mask " +
                       q(f.mask));
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

/// The one line of JSON `out` holds.
json parse_report(const std::string& out) {
    EXPECT_EQ(test::line_count(out), 1) << out;
    EXPECT_EQ(out.back(), '\n');
    return json::parse(out);
}

TEST(CompareCli, JsonReportsEveryMetricAndTheVerdict) {
    const Files f = make_files("json");
    const fs::path diff = f.dir / "diff.png";
    const auto r = run_phasespace("compare " + q(f.a) + " " + q(f.b) + " --json --ignore 0,7,1,1 " +
                                  "--diff " + q(diff));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    const json j = parse_report(r.out);
    EXPECT_EQ(j["expected"], f.a.string());
    EXPECT_EQ(j["actual"], f.b.string());
    EXPECT_EQ(j["compared_pixels"], 79);
    EXPECT_EQ(j["ignored_pixels"], 1);
    EXPECT_EQ(j["diff_pixels"], 2);
    EXPECT_EQ(j["aa_pixels"], 0);
    EXPECT_EQ(j["identical"], false);
    EXPECT_EQ(j["clusters"], 2);
    EXPECT_EQ(j["pass"], false);
    EXPECT_EQ(j["verdict"], "differs");
    EXPECT_EQ(j["exit_code"], 1);
    EXPECT_EQ(j["compared_size"], (json{{"width", 10}, {"height", 8}}));
    EXPECT_EQ(j["largest_clusters"],
              (json{{{"x", 2}, {"y", 2}, {"width", 1}, {"height", 1}, {"pixels", 1}},
                    {{"x", 7}, {"y", 5}, {"width", 1}, {"height", 1}, {"pixels", 1}}}));
    EXPECT_EQ(j["threshold"], 0.1);
    EXPECT_DOUBLE_EQ(j["diff_ratio"].get<double>(), 2.0 / 79);
    EXPECT_GT(j["rms"].get<double>(), 0);
    EXPECT_GT(j["psnr_db"].get<double>(), 0);
    EXPECT_LT(j["ssim"].get<double>(), 1);
    EXPECT_EQ(j["notes"], json::array());
    EXPECT_EQ(j["diff_image"], diff.string());
    // the keys in the documented order (assets/docs/compare.md)
    const nlohmann::ordered_json in_order = nlohmann::ordered_json::parse(r.out);
    std::vector<std::string> keys;
    for (const auto& item : in_order.items()) keys.push_back(item.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"expected",
                                              "actual",
                                              "expected_size",
                                              "actual_size",
                                              "compared_size",
                                              "size_mismatch",
                                              "threshold",
                                              "include_aa",
                                              "alpha_background",
                                              "identical",
                                              "compared_pixels",
                                              "ignored_pixels",
                                              "diff_pixels",
                                              "diff_ratio",
                                              "aa_pixels",
                                              "mse",
                                              "rms",
                                              "psnr_db",
                                              "ssim",
                                              "box_ssim",
                                              "min_ssim",
                                              "delta_e_max",
                                              "delta_e_pixels",
                                              "max_delta_e",
                                              "clusters",
                                              "largest_clusters",
                                              "diff_image",
                                              "diff_mode",
                                              "notes",
                                              "failures",
                                              "pass",
                                              "verdict",
                                              "exit_code"}));
    const io::Image d = io::read_png(diff);
    EXPECT_EQ(d.width(), 10);
    EXPECT_EQ(d.get(2, 2), (io::Rgba8{255, 0, 0, 255}));
}

TEST(CompareCli, JsonOfIdenticalImagesHasNullPsnrAndIntegralMetricsAsIntegers) {
    const Files f = make_files("json-identical");
    const auto r = run_phasespace("compare " + q(f.a) + " " + q(f.same) + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const json j = parse_report(r.out);
    EXPECT_TRUE(j["psnr_db"].is_null());
    EXPECT_TRUE(j["identical"].get<bool>());
    EXPECT_TRUE(j["diff_image"].is_null());
    // written as 1 and 0, not 1.0 and 0.0
    EXPECT_THAT(r.out, HasSubstr("\"ssim\":1,"));
    EXPECT_THAT(r.out, HasSubstr("\"rms\":0,"));
}

TEST(CompareCli, JsonEscapesFileNames) {
    const Files f = make_files("json-escape");
    const fs::path odd = f.dir / "a \"quoted\" \\ name.png";
    fs::copy_file(f.a, odd);
    const auto r = run_phasespace("compare '" + odd.string() + "' " + q(f.same) + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("a \\\"quoted\\\" \\\\ name.png\""));
    EXPECT_EQ(parse_report(r.out)["expected"], odd.string());
}

TEST(CompareCli, JsonOfANameThatIsNotUtf8ReplacesTheBadBytes) {
    const Files f = make_files("json-latin1");
    const fs::path odd = f.dir / "caf\xe9.png";  // Latin-1, not UTF-8
    fs::copy_file(f.a, odd);
    const auto r = run_phasespace("compare '" + odd.string() + "' " + q(f.same) + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const json j = parse_report(r.out);
    EXPECT_EQ(j["expected"], (f.dir / "caf\xef\xbf\xbd.png").string());  // U+FFFD
    EXPECT_EQ(j["verdict"], "match");
}

TEST(CompareCli, SizeMismatchExitsSixNamingBothSizes) {
    const Files f = make_files("sizes");
    auto r = run_phasespace("compare " + q(f.a) + " " + q(f.small));
    EXPECT_EQ(r.exit_code, 6);
    EXPECT_THAT(r.err, HasSubstr("expected 10x8, actual 9x8"));
    r = run_phasespace("compare " + q(f.a) + " " + q(f.small) + " --size-mismatch crop --json");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.err, HasSubstr("note: image sizes differ"));
    EXPECT_THAT(parse_report(r.out)["notes"][0].get<std::string>(),
                ::testing::StartsWith("image sizes differ"));
    r = run_phasespace("compare " + q(f.a) + " " + q(f.small) + " --size-mismatch pad");
    EXPECT_EQ(r.exit_code, 1);  // column 9 is transparent in the padded actual image
    EXPECT_THAT(r.out, HasSubstr("differing  8 of 80 pixels"));
    r = run_phasespace("compare " + q(f.a) + " " + q(f.b) + " --mask " + q(f.small));
    EXPECT_EQ(r.exit_code, 6);
    EXPECT_THAT(r.err, HasSubstr("mask is 9x8"));
}

TEST(CompareCli, MissingCorruptAndTruncatedInputsExitThreeNamingTheFile) {
    const Files f = make_files("unreadable");
    const fs::path text = f.dir / "text.png", cut = f.dir / "cut.png";
    std::ofstream(text) << "not a png\n";
    const std::string png = test::read_text(f.a);
    std::ofstream(cut, std::ios::binary) << png.substr(0, png.size() / 2);
    for (const fs::path& bad : {f.dir / "missing.png", text, cut}) {
        auto r = run_phasespace("compare " + q(f.a) + " " + q(bad));
        EXPECT_EQ(r.exit_code, 3) << bad;
        EXPECT_THAT(r.err, HasSubstr(bad.string()));
        EXPECT_EQ(test::line_count(r.err), 1) << r.err;
        r = run_phasespace("compare " + q(bad) + " " + q(f.a));
        EXPECT_EQ(r.exit_code, 3) << bad;
    }
    const auto r = run_phasespace("compare " + q(f.a) + " " + q(f.b) + " --mask " + q(cut));
    EXPECT_EQ(r.exit_code, 3);
}

TEST(CompareCli, UsageErrorsExitTwo) {
    const Files f = make_files("usage");
    const std::string ab = q(f.a) + " " + q(f.b);
    for (const std::string& args :
         {std::string("compare ") + q(f.a), "compare " + ab + " --no-such-option",
          "compare " + ab + " --threshold 1.5", "compare " + ab + " --threshold abc",
          "compare " + ab + " --ignore 1,2,3", "compare " + ab + " --ignore 0,0,-1,4",
          "compare " + ab + " --size-mismatch stretch", "compare " + ab + " --diff-mode x",
          "compare " + ab + " --aa-color 256,0,0", "compare " + ab + " --max-diff-pixels -1",
          "compare " + ab + " --max-diff-ratio 2", "compare " + ab + " --alpha-background grey"}) {
        const auto r = run_phasespace(args);
        EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
        EXPECT_EQ(test::line_count(r.err), 1) << args << "\n" << r.err;
    }
    const auto help = run_phasespace("compare --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_THAT(help.out, HasSubstr("--max-diff-ratio"));
    EXPECT_THAT(help.out, HasSubstr("2 usage error"));
    EXPECT_THAT(help.out, HasSubstr("6 size mismatch"));
}

TEST(CompareCli, MinSsimAndMaxDeltaEAreBoundsOfTheirOwnAndCombine) {
    const std::string dir = std::string(PHASESPACE_SOURCE_DIR) + "/tests/compare/skimage/";
    const std::string pair = "compare '" + dir + "one-pixel.a.png' '" + dir + "one-pixel.b.png'";
    // one pixel black in a blue figure: SSIM 0.9978 (skimage), Delta E of blue -> black large
    auto r = run_phasespace(pair + " --json --min-ssim 0.99");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    json j = json::parse(r.out);
    EXPECT_NEAR(j["ssim"].get<double>(), 0.997806114158661, 1e-6);
    EXPECT_EQ(j["min_ssim"], 0.99);
    EXPECT_TRUE(j["delta_e_max"].is_null());
    r = run_phasespace(pair + " --json --min-ssim 0.999");
    EXPECT_EQ(r.exit_code, 1);
    j = json::parse(r.out);
    EXPECT_EQ(j["failures"].size(), 1u);
    EXPECT_THAT(j["failures"][0].get<std::string>(), HasSubstr("SSIM 0.99780"));
    r = run_phasespace(pair + " --json --max-delta-e 2.3");
    EXPECT_EQ(r.exit_code, 1);
    j = json::parse(r.out);
    EXPECT_EQ(j["delta_e_pixels"], 1);
    EXPECT_GT(j["delta_e_max"].get<double>(), 30);
    EXPECT_THAT(j["failures"][0].get<std::string>(),
                HasSubstr("1 pixels with CIEDE2000 > --max-delta-e 2.3"));
    // both given: both must hold
    r = run_phasespace(pair + " --min-ssim 0.99 --max-delta-e 100");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("delta E max"));
    r = run_phasespace(pair + " --min-ssim 0.99 --max-delta-e 100 --max-diff-pixels 0");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    // out of range: usage errors
    EXPECT_EQ(run_phasespace(pair + " --min-ssim 2").exit_code, 2);
    EXPECT_EQ(run_phasespace(pair + " --max-delta-e -1").exit_code, 2);
}

TEST(CompareCli, JpegAndWebpInputsAreComparedAsTheirDecodedPixels) {
    const std::string dir = std::string(PHASESPACE_SOURCE_DIR) + "/tests/io/jpeg_webp/";
    // Pillow's decode of each file, as PNG: the same pixels
    for (const char* name : {"rgb-420.jpg", "lossless-alpha.webp"}) {
        const auto r =
            run_phasespace("compare '" + dir + name + ".png' '" + dir + name + "' --json");
        EXPECT_EQ(r.exit_code, 0) << name << r.err;
        EXPECT_TRUE(json::parse(r.out)["identical"].get<bool>()) << name;
    }
    // two JPEGs of one noisy picture, 4:2:0 and 4:4:4: chroma subsampling costs SSIM 0.2
    const auto r = run_phasespace("compare '" + dir + "rgb-420.jpg' '" + dir +
                                  "rgb-444-progressive.jpg' --json --min-ssim 0.75");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_LT(json::parse(r.out)["ssim"].get<double>(), 0.85);
    const auto bad = run_phasespace("compare '" + dir + "rgb-420.jpg' '" + PHASESPACE_SOURCE_DIR +
                                    "/README.md'");
    EXPECT_EQ(bad.exit_code, 3);
    EXPECT_THAT(bad.err, HasSubstr("not a PNG file (no PNG signature); nor a JPEG or WebP image"));
}

}  // namespace
}  // namespace phasespace

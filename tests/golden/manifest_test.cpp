// Golden-image manifests, fingerprints and report helpers (src/golden/).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "../app/cli_test.h"
#include "golden/fingerprint.h"
#include "golden/manifest.h"
#include "golden/report.h"
#include "golden/run.h"

namespace phasespace::golden {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

/// The message of the ManifestError that parsing `text` (as dir/m.toml) throws.
std::string manifest_error(const std::string& text) {
    try {
        (void)parse_manifest(text, "dir/m.toml");
    } catch (const ManifestError& e) {
        EXPECT_EQ(e.exit_code(), 2);
        return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
}

const std::string kCase = "[[case]]\nname = \"a\"\nscene = \"a.toml\"\n";

TEST(GoldenManifest, ErrorsNameFileLineAndColumnOfTheOffendingKey) {
    EXPECT_THAT(manifest_error(kCase + "threshold = \n"), StartsWith("dir/m.toml:4:"));
    EXPECT_THAT(manifest_error(kCase + "colour = 1\n"),
                AllOf(StartsWith("dir/m.toml:4:1: case[0].colour: unknown key"),
                      HasSubstr("max_diff_pixels")));
    EXPECT_THAT(manifest_error("[[case]]\nscene = \"a.toml\"\n"),
                AllOf(StartsWith("dir/m.toml:1:1: case[0]"), HasSubstr("missing key 'name'")));
    EXPECT_THAT(manifest_error("[[case]]\nname = \"a/b\"\nscene = \"a.toml\"\n"),
                AllOf(StartsWith("dir/m.toml:2:8: case[0].name"), HasSubstr("names files")));
    EXPECT_THAT(manifest_error(kCase + kCase),
                AllOf(StartsWith("dir/m.toml:5:8: case[1].name"), HasSubstr("another case")));
    EXPECT_THAT(manifest_error(kCase + "command = [\"cp\", \"x\", \"{out}\"]\n"),
                AllOf(StartsWith("dir/m.toml:4:11: case[0].command"), HasSubstr("not both")));
    EXPECT_THAT(manifest_error("[[case]]\nname = \"a\"\ncommand = [\"cp\", \"x\", \"y\"]\n"),
                AllOf(StartsWith("dir/m.toml:3:11: case[0].command"), HasSubstr("{out}")));
    EXPECT_THAT(manifest_error("[[case]]\nname = \"a\"\ncommand = \"true {out}\"\nframe = 2\n"),
                AllOf(StartsWith("dir/m.toml:4:9: case[0].frame"), HasSubstr("scene cases")));
    EXPECT_THAT(manifest_error(kCase + "threshold = 2\n"),
                AllOf(StartsWith("dir/m.toml:4:13: case[0].threshold"), HasSubstr("0 and 1")));
    EXPECT_THAT(manifest_error(kCase + "max_diff_pixels = -1\n"),
                StartsWith("dir/m.toml:4:19: case[0].max_diff_pixels"));
    EXPECT_THAT(manifest_error(kCase + "ignore = [[1, 2, 3]]\n"),
                AllOf(StartsWith("dir/m.toml:4:11: case[0].ignore"), HasSubstr("4 integers")));
    EXPECT_THAT(manifest_error("[[case]]\nname = \"a\"\n"),
                AllOf(StartsWith("dir/m.toml:1:1"), HasSubstr("'scene' or 'command'")));
    EXPECT_THAT(manifest_error("[defaults]\nframe = 3\n" + kCase),
                StartsWith("dir/m.toml:2:1: defaults.frame: unknown key"));
    EXPECT_THAT(manifest_error("fingerprint = \"f.toml\"\n"), HasSubstr("no [[case]]"));
}

TEST(GoldenManifest, DefaultsApplyAndCaseKeysReplaceThem) {
    const Manifest m = parse_manifest(
        "[defaults]\nmax_diff_pixels = 5\nthreshold = 0.2\nignore = [[0, 0, 10, 10]]\n"
        "timeout = 30\n" +
            kCase +
            "[[case]]\nname = \"b\"\ncommand = [\"{phasespace}\", \"render\", \"-o\", "
            "\"{out}\"]\nmax_diff_pixels = 7\nignore = []\nmask = \"m/b.png\"\nbaseline = "
            "\"png/b.png\"\ninclude_aa = true\nmax_diff_ratio = 0.5\nmax_aa_pixels = 3\n",
        "dir/m.toml");
    ASSERT_EQ(m.cases.size(), 2u);
    const Case& a = m.cases[0];
    const Case& b = m.cases[1];
    EXPECT_EQ(a.kind, CaseKind::scene);
    EXPECT_EQ(a.scene, fs::path("dir/a.toml"));
    EXPECT_EQ(a.baseline, fs::path("dir/a.png"));  // NAME.png by default
    EXPECT_EQ(a.tolerance.max_diff_pixels, 5);
    EXPECT_DOUBLE_EQ(a.tolerance.threshold, 0.2);
    ASSERT_EQ(a.tolerance.ignore.size(), 1u);
    EXPECT_EQ(a.tolerance.ignore[0].width, 10);
    EXPECT_DOUBLE_EQ(a.timeout, 30);
    EXPECT_EQ(b.kind, CaseKind::command);
    EXPECT_THAT(b.argv, ::testing::ElementsAre("{phasespace}", "render", "-o", "{out}"));
    EXPECT_EQ(b.tolerance.max_diff_pixels, 7);
    EXPECT_DOUBLE_EQ(b.tolerance.threshold, 0.2);
    EXPECT_TRUE(b.tolerance.ignore.empty());
    EXPECT_TRUE(b.tolerance.include_aa);
    EXPECT_EQ(b.tolerance.max_diff_ratio, 0.5);
    EXPECT_EQ(b.tolerance.max_aa_pixels, 3);
    EXPECT_EQ(b.tolerance.mask, fs::path("dir/m/b.png"));
    EXPECT_EQ(b.baseline, fs::path("dir/png/b.png"));
    EXPECT_EQ(b.where, "dir/m.toml:9:1");
    EXPECT_EQ(m.fingerprint, fs::path("dir/fingerprint.toml"));
    const compare::CompareParams p = compare_params(b.tolerance);
    EXPECT_EQ(p.max_diff_pixels, 7);
    EXPECT_TRUE(p.pixel.include_aa);
    EXPECT_DOUBLE_EQ(p.pixel.threshold, 0.2);
}

TEST(GoldenManifest, AMissingManifestIsExitCode3) {
    try {
        (void)load_manifest(test::scratch_dir("golden-missing") / "none.toml");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.exit_code(), 3);
        EXPECT_THAT(e.what(), HasSubstr("none.toml"));
    }
}

TEST(GoldenManifest, FiltersAreGlobsOrSubstringsAndMustSelectSomething) {
    const Manifest m = parse_manifest(
        "[[case]]\nname = \"five-schemes\"\nscene = \"a.toml\"\n"
        "[[case]]\nname = \"energy\"\nscene = \"b.toml\"\n"
        "[[case]]\nname = \"phase-area-frame-3\"\nscene = \"c.toml\"\n",
        "m.toml");
    EXPECT_EQ(select_cases(m, {}).size(), 3u);
    const auto names = [&](std::vector<std::string> f) {
        std::vector<std::string> out;
        for (const Case* c : select_cases(m, f)) out.push_back(c->name);
        return out;
    };
    EXPECT_THAT(names({"five-*"}), ::testing::ElementsAre("five-schemes"));
    EXPECT_THAT(names({"e"}),
                ::testing::ElementsAre("five-schemes", "energy", "phase-area-frame-3"));
    EXPECT_THAT(names({"*-frame-?", "energy"}),
                ::testing::ElementsAre("energy", "phase-area-frame-3"));
    try {
        (void)select_cases(m, {"stability"});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.exit_code(), 2);
        EXPECT_THAT(e.what(), HasSubstr("matches none of the 3 cases"));
    }
}

TEST(GoldenReport, Base64IsRfc4648) {
    const auto b64 = [](const char* s) {
        std::vector<std::byte> bytes(std::strlen(s));
        if (!bytes.empty()) std::memcpy(bytes.data(), s, bytes.size());
        return base64(bytes);
    };
    // RFC 4648 section 10 test vectors
    EXPECT_EQ(b64(""), "");
    EXPECT_EQ(b64("f"), "Zg==");
    EXPECT_EQ(b64("fo"), "Zm8=");
    EXPECT_EQ(b64("foo"), "Zm9v");
    EXPECT_EQ(b64("foob"), "Zm9vYg==");
    EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
    EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
    const std::vector<std::byte> high = {std::byte{0xff}, std::byte{0xfe}, std::byte{0x00}};
    EXPECT_EQ(base64(high), "//4A");
}

TEST(GoldenReport, XmlEscapeCoversMarkupQuotesAndControlCharacters) {
    EXPECT_EQ(xml_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    EXPECT_EQ(xml_escape("tab\tnl\n"), "tab\tnl\n");
    EXPECT_EQ(xml_escape(std::string("x\x01y")), "x\xEF\xBF\xBDy");
}

TEST(GoldenFingerprint, RoundTripsAndNamesEachDifferingField) {
    const fs::path dir = test::scratch_dir("golden-fingerprint");
    Fingerprints fps;
    fps["b"] = {"0.1.0", "osmesa", "llvmpipe \"x\"", "4.5 Mesa", "4.50"};
    fps["a"] = {"0.1.0", "egl", "r", "v", "g"};
    write_fingerprints(dir / "fingerprint.toml", fps);
    EXPECT_EQ(read_fingerprints(dir / "fingerprint.toml"), fps);
    EXPECT_TRUE(read_fingerprints(dir / "none.toml").empty());
    // name order, so the bytes depend only on the content
    const std::string text = test::read_text(dir / "fingerprint.toml");
    EXPECT_LT(text.find("[case.\"a\"]"), text.find("[case.\"b\"]"));
    Fingerprint other = fps["b"];
    other.gl_renderer = "Mesa Intel(R) UHD";
    other.phasespace = "0.2.0";
    EXPECT_THAT(fingerprint_differences(fps["b"], other),
                ::testing::ElementsAre("phasespace '0.1.0' -> '0.2.0'",
                                       "gl_renderer 'llvmpipe \"x\"' -> 'Mesa Intel(R) UHD'"));
    EXPECT_TRUE(fingerprint_differences(other, other).empty());
}

TEST(GoldenManifest, MinSsimAndMaxDeltaEAreToleranceKeysThatReachTheComparison) {
    const Manifest m = parse_manifest(
        "[defaults]\nmin_ssim = 0.98\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\n"
        "max_delta_e = 2.3\n[[case]]\nname = \"b\"\nscene = \"b.toml\"\nmin_ssim = -0.5\n",
        "dir/m.toml");
    EXPECT_EQ(m.cases[0].tolerance.min_ssim, 0.98);
    EXPECT_EQ(m.cases[0].tolerance.max_delta_e, 2.3);
    EXPECT_EQ(m.cases[1].tolerance.min_ssim, -0.5);
    EXPECT_FALSE(m.cases[1].tolerance.max_delta_e);
    const compare::CompareParams p = compare_params(m.cases[0].tolerance);
    EXPECT_EQ(p.min_ssim, 0.98);
    EXPECT_EQ(p.max_delta_e, 2.3);
    EXPECT_THAT(manifest_error(kCase + "min_ssim = 1.5\n"),
                StartsWith("dir/m.toml:4:12: case[0].min_ssim: must be between -1 and 1"));
    EXPECT_THAT(manifest_error(kCase + "max_delta_e = -1\n"),
                StartsWith("dir/m.toml:4:15: case[0].max_delta_e: must be between 0 and 1000"));
}

TEST(GoldenManifest, VectorOutputsAreRasterisedAtTheirDpi) {
    const Manifest m = parse_manifest(kCase + "output = \"pdf\"\ndpi = 144\n" +
                                          "[[case]]\nname = \"b\"\ncommand = \"x {out}\"\n"
                                          "output = \"svg\"\n" +
                                          "[[case]]\nname = \"c\"\nscene = \"c.toml\"\n",
                                      "dir/m.toml");
    ASSERT_EQ(m.cases.size(), 3u);
    EXPECT_EQ(m.cases[0].output, Output::pdf);
    EXPECT_EQ(m.cases[0].dpi, 144);
    EXPECT_THAT(m.cases[0].source_text(), HasSubstr(", pdf rasterised at 144 dpi"));
    EXPECT_EQ(m.cases[1].output, Output::svg);
    EXPECT_EQ(m.cases[1].dpi, 96);  // the PNG's size: a page is 0.75 pt per logical px
    EXPECT_EQ(m.cases[2].output, Output::png);
    EXPECT_EQ(m.cases[2].source_text().find("rasterised"), std::string::npos);
    EXPECT_THAT(manifest_error(kCase + "output = \"eps\"\n"),
                AllOf(StartsWith("dir/m.toml:4:10: case[0].output:"), HasSubstr("png|pdf|svg")));
    EXPECT_THAT(
        manifest_error(kCase + "dpi = 72\n"),
        AllOf(StartsWith("dir/m.toml:4:7: case[0].dpi:"), HasSubstr("only pdf and svg outputs")));
    EXPECT_THAT(manifest_error(kCase + "output = \"svg\"\ndpi = 5\n"),
                AllOf(StartsWith("dir/m.toml:5:7: case[0].dpi:"), HasSubstr("10 and 1200")));
    EXPECT_THAT(manifest_error(kCase + "frame = 3\noutput = \"pdf\"\n"),
                AllOf(StartsWith("dir/m.toml:5:10: case[0].output:"),
                      HasSubstr("animation frame is a PNG")));
}

}  // namespace
}  // namespace phasespace::golden

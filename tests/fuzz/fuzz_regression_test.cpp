// What the fuzz targets found, kept as tests: every input under tests/data/fuzz-regressions/
// TARGET/ is replayed through its target's property check, and each finding has a test of its
// own asserting the behaviour it was fixed to.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "fuzz_checks.h"
#include "golden/manifest.h"
#include "io/png.h"
#include "scene/scene.h"
#include "session/session_commands.h"
#include "toml/guard.h"

namespace phasespace::fuzz {
namespace {

std::filesystem::path regressions() {
    return std::filesystem::path(PHASESPACE_SOURCE_DIR) / "tests/data/fuzz-regressions";
}

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string regression(const std::string& target, const std::string& name) {
    const std::filesystem::path p = regressions() / target / name;
    EXPECT_TRUE(std::filesystem::is_regular_file(p)) << p;
    return read_bytes(p);
}

std::span<const std::byte> as_bytes(const std::string& s) {
    return std::as_bytes(std::span(s.data(), s.size()));
}

/// The message and reason decode_png refuses `bytes` with.
std::pair<std::string, io::UnreadableImage::Reason> png_error(const std::string& bytes) {
    try {
        (void)io::decode_png(as_bytes(bytes), "f.png");
    } catch (const io::UnreadableImage& e) {
        return {e.what(), e.reason()};
    }
    return {"(decoded)", io::UnreadableImage::Reason::missing};
}

/// Every kept input of `target` still satisfies the target's properties.
void replay(const std::string& target, void (*check)(const std::string&)) {
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(regressions() / target)) {
        SCOPED_TRACE(entry.path().string());
        EXPECT_NO_THROW(check(read_bytes(entry.path())));
        ++n;
    }
    EXPECT_GT(n, 0) << "no inputs under " << (regressions() / target);
}

TEST(FuzzRegressions, EveryKeptSceneInputIsHandledAsDocumented) {
    replay("scene", [](const std::string& s) { check_scene_text(s); });
}

TEST(FuzzRegressions, EveryKeptOverrideInputIsHandledAsDocumented) {
    replay("set", [](const std::string& s) { check_overrides(s); });
}

TEST(FuzzRegressions, EveryKeptCommandInputIsHandledAsDocumented) {
    replay("command", [](const std::string& s) { check_commands(s); });
}

TEST(FuzzRegressions, EveryKeptExpressionInputStillPasses) {
    replay("expression", [](const std::string& s) { check_expression(s); });
}

TEST(FuzzRegressions, EveryKeptManifestInputIsHandledAsDocumented) {
    replay("manifest", [](const std::string& s) { check_manifest(s); });
}

// manifest (found in seconds): U+FEF5 outside a string reached toml++ 3.3's
// __builtin_unreachable (UBSan: "execution reached an unreachable program point"); the golden
// manifest and fingerprint parsers now run the scene parser's lexical guard first.
TEST(FuzzRegressions, AManifestWithANonAsciiCharacterOutsideStringsIsRefusedWhereItIs) {
    const std::string text = regression("manifest", "unicode-whitespace-u+fef5.toml");
    try {
        (void)golden::parse_manifest(text, "m.toml");
        ADD_FAILURE() << "parsed";
    } catch (const golden::ManifestError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("m.toml:2:1: ", 0), 0u) << e.what();
        EXPECT_EQ(e.exit_code(), exit_code::usage);
    }
}

// command (found in seconds): a JSON number past a double escaped parse_json_command as
// nlohmann's out_of_range instead of an InvalidInput naming it.
TEST(FuzzRegressions, AJsonNumberPastADoubleIsInvalidJson) {
    try {
        (void)session::parse_json_command(R"({"cmd":"set","key":"sim.dt","value":1e3080})");
        ADD_FAILURE() << "accepted";
    } catch (const InvalidInput& e) {
        EXPECT_EQ(std::string(e.what()), "invalid JSON: number overflow parsing '1e3080'");
    }
}

TEST(FuzzRegressions, EveryKeptPngInputIsHandledAsDocumented) {
    replay("png", [](const std::string& s) { check_png(as_bytes(s)); });
}

// png: a chunk type of control bytes went into the message as it was, breaking the one-line rule.
TEST(FuzzRegressions, PngChunkTypeOfControlBytesIsEscapedInTheMessage) {
    const auto [message, reason] = png_error(regression("png", "chunk-type-control-bytes.png"));
    EXPECT_EQ(message, "cannot read PNG 'f.png': corrupt (CRC mismatch in chunk '\\x0dI\\xddo')");
    EXPECT_EQ(reason, io::UnreadableImage::Reason::corrupt);
}

// png: a reason naming an unknown critical chunk by its raw type bytes ("I\rAT") went into the
// message as it was.
TEST(FuzzRegressions, PngUnknownChunkTypeIsEscapedInTheReason) {
    const auto [message, reason] =
        png_error(regression("png", "stb-reason-with-chunk-type-bytes.png"));
    EXPECT_EQ(message, "cannot read PNG 'f.png': corrupt (unknown critical chunk 'I\\x0dAT')");
    EXPECT_EQ(reason, io::UnreadableImage::Reason::corrupt);
}

// png: IHDR said 16514824 x 11 RGB (16 bit, Adam7) over 410 bytes of image data; stb_image
// allocated the whole raw image (1 GB) before finding too few pixels, 12 s under ASan. A
// header now has to fit what its image data can inflate to (at most 1032:1).
TEST(FuzzRegressions, PngHeaderLargerThanItsImageDataIsRefusedBeforeDecoding) {
    EXPECT_EQ(png_error(regression("png", "huge-ihdr-interlaced-16bit.png")).first,
              "cannot read PNG 'f.png': corrupt (IHDR says 16514824 x 11 pixels, more than its "
              "410 bytes of image data can hold)");
    EXPECT_EQ(png_error(regression("png", "huge-ihdr-tiny-idat.png")).first,
              "cannot read PNG 'f.png': corrupt (IHDR says 16384 x 16384 pixels, more than its "
              "12 bytes of image data can hold)");
    const auto [message, reason] = png_error(regression("png", "huge-ihdr-tiny-idat-16bit.png"));
    EXPECT_EQ(message,
              "cannot read PNG 'f.png': corrupt (IHDR says 16000 x 16000 pixels, more than its "
              "12 bytes of image data can hold)");
    EXPECT_EQ(reason, io::UnreadableImage::Reason::corrupt);
}

// The bound refuses no real PNG: the seed images and a 2000 x 1500 flat image (deflate's best
// case, ~1000:1) still decode.
TEST(FuzzRegressions, PngImageDataBoundKeepsHighlyCompressedImages) {
    const io::Image flat(2000, 1500, {10, 20, 30, 255});
    const std::vector<std::byte> png = io::encode_png(flat);
    EXPECT_LT(png.size(), 2000u * 1500u * 4u / 100u);  // over 100:1, so the bound is exercised
    EXPECT_EQ(io::decode_png(png), flat);
}

/// The message parse_scene refuses `text` (named f.toml) with, or "(parsed)".
std::string scene_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        (void)scene::parse_scene(text, "f.toml", overrides);
    } catch (const InvalidInput& e) {
        return e.what();
    }
    return "(parsed)";
}

// scene: toml++ 3.3 reached __builtin_unreachable (UBSan: "execution reached an unreachable
// program point") classifying U+00DF where a value was expected; now refused before parsing.
TEST(FuzzRegressions, NonAsciiOutsideStringsIsRefusedBeforeTheTomlParser) {
    EXPECT_EQ(scene_error(regression("scene", "toml-non-ascii-after-equals.toml")),
              "f.toml:3:8: unexpected character U+00DF outside a string or comment (TOML allows "
              "only ASCII there)");
    EXPECT_EQ(scene_error("[figure]\ntitle = \"x\" \xcf\x89\n"),
              "f.toml:2:13: unexpected character U+03C9 outside a string or comment (TOML allows "
              "only ASCII there)");
    // invalid UTF-8 is toml++'s to refuse (safely, in its decoder), hazards after it never reached
    EXPECT_EQ(scene_error("\xff = 1\n\xc3\x9f"), "f.toml:1:1: Encountered invalid utf-8 sequence");
}

// scene: the same undefined behaviour after a backslash in a multi-line basic string.
TEST(FuzzRegressions, NonAsciiAfterABackslashInAMultiLineStringIsRefused) {
    EXPECT_EQ(scene_error(regression("scene", "toml-non-ascii-after-line-ending-backslash.toml")),
              "f.toml:2:3: unexpected character U+00A7 after a line-ending backslash");
    EXPECT_EQ(scene_error(regression("scene", "toml-non-ascii-after-backslash.toml")),
              "f.toml:2:13: unexpected character U+00A7 after a backslash (not an escape "
              "sequence)");
}

// png: a zero-length IDAT chunk before any image data made the decoder of the time memcpy from
// a null pointer (UBSan); such chunks carry nothing, and the image is the one without them.
TEST(FuzzRegressions, ZeroLengthIdatChunksCarryNothing) {
    io::Image image(5, 3);
    for (std::size_t i = 0; i < image.bytes().size(); ++i)
        image.bytes()[i] = static_cast<std::uint8_t>(17 * i + 3);
    std::vector<std::byte> png = io::encode_png(image);
    // after the signature (8) and IHDR (25): length 0, "IDAT", the CRC of "IDAT"
    const unsigned char empty_idat[] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
    const auto* first = reinterpret_cast<const std::byte*>(empty_idat);
    png.insert(png.begin() + 33, first, first + sizeof empty_idat);
    const io::Image decoded = io::decode_png(png, "empty-idat.png");
    EXPECT_EQ(decoded.width(), 5);
    EXPECT_EQ(decoded.height(), 3);
    EXPECT_TRUE(std::equal(decoded.bytes().begin(), decoded.bytes().end(), image.bytes().begin(),
                           image.bytes().end()));
}

// scene: after a backslash and a blank in a multi-line basic string, toml++ skips the blanks
// and classifies the next character (U+00A7 here) as it looks for a line end.
TEST(FuzzRegressions, NonAsciiAfterABackslashAndBlanksIsRefused) {
    EXPECT_EQ(scene_error(regression("scene", "toml-non-ascii-after-a-backslash-and-a-blank.toml")),
              "f.toml:1:10: unexpected character U+00A7 after a backslash (not an escape "
              "sequence)");
}

// scene: the same undefined behaviour past a quote that cannot open a string: toml++ scans
// the bare value `0.TTTTTTT` on through the quote (and NUL bytes) to U+03E6.
TEST(FuzzRegressions, AQuoteAfterABareValueOpensNoString) {
    EXPECT_EQ(scene_error(regression("scene", "toml-non-ascii-in-a-quote-after-a-bare-value.toml")),
              "f.toml:2:30: unexpected character U+03E6 outside a string or comment (TOML "
              "allows only ASCII there)");
    EXPECT_EQ(scene_error("[sim]\ndt = 0.5\"\xcf\x89\"\n"),
              "f.toml:2:10: unexpected character U+03C9 outside a string or comment (TOML "
              "allows only ASCII there)");
    // strings after '=', '[', ',', '{', '.' and at a line's start still take any text
    EXPECT_FALSE(
        tomlio::find_toml_hazard("a = [\"x\",\"\xcf\x89\",\n  '\xcf\x89']\n"
                                 "b = {c = \"\xcf\x89\"}\n\"\xcf\x89\" = 1\n"
                                 "d.\"\xcf\x89\" = 2\n  \"\xcf\x89\" = 3\n"));
}

// scene and manifest (found in seconds once the manifest target existed): a quote after a
// second '=' inside a bare value (`4=1<~="...`) opened a string for the guard, not for toml++,
// which scans the bare value on through the quote and reached its unreachable on U+FEDF.
TEST(FuzzRegressions, AQuoteInsideABareValueOpensNoString) {
    EXPECT_EQ(scene_error(regression("scene", "quote-inside-a-bare-value.toml")),
              "f.toml:1:8: unexpected character U+FEDF outside a string or comment (TOML "
              "allows only ASCII there)");
    const auto hazard =
        tomlio::find_toml_hazard(regression("manifest", "quote-inside-a-bare-value.toml"));
    ASSERT_TRUE(hazard);
    EXPECT_EQ(hazard->line, 1u);
    EXPECT_EQ(hazard->column, 13u);
    // strings in table headers, multi-line arrays and inline tables still take any text
    EXPECT_FALSE(
        tomlio::find_toml_hazard("[a.\"\xcf\x89\"]\nx = [\n  1,\n  \"\xcf\x89\",\n]\n"
                                 "y = {k = \"\xcf\x89\", j = [1, \"\xcf\x89\"]}\n"
                                 "[[b]]\nz = 1.5 # \xcf\x89\n"));
}

// The guard refuses nothing TOML allows: non-ASCII text in every kind of string and comment.
TEST(FuzzRegressions, NonAsciiInStringsAndCommentsStillParses) {
    const scene::Scene s = scene::parse_scene(R"(# § comment
[figure]  # ω
title = "ω \" ß"
subtitle = '§'
output = """\
  aß.png"""
[[panel]]
title = '''ω''''
x_label = """ω"""""
)",
                                              "f.toml");
    EXPECT_EQ(s.figure.title, "ω \" ß");
    EXPECT_EQ(s.figure.subtitle, "§");
    EXPECT_EQ(s.figure.output, "aß.png");
    ASSERT_EQ(s.panels.size(), 1u);
    EXPECT_EQ(s.panels[0].title, "ω'");
    EXPECT_EQ(s.panels[0].x_label, "ω\"\"");
}

// set: the same undefined behaviour in an override value ("v = VALUE" goes through toml++); a
// value with non-ASCII outside quotes is not TOML, so it is the string it reads as.
TEST(FuzzRegressions, OverrideValueWithNonAsciiIsAString) {
    const std::string base = "[figure]\ntitle = \"x\"\n";
    EXPECT_EQ(scene::parse_scene(base, "f.toml", {"figure.title=\xd1\xa6%"}).figure.title,
              "\xd1\xa6%");
    EXPECT_EQ(scene::parse_scene(base, "f.toml", {"figure.title = 1 §"}).figure.title, "1 §");
    EXPECT_EQ(scene_error(base, {"figure.width=§"}),
              "--set figure.width=§: figure.width: expected an integer, got a string");
}

/// The lines of a kept --set input, as check_overrides splits them.
std::vector<std::string> override_lines(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        out.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return out;
}

// set: the fuzzer's input, two overrides with NUL bytes and U+0466 in their values. The second
// one's unknown key was reported as "--set _iigurle=" only: the NUL in the label ended what().
TEST(FuzzRegressions, OverrideWithNulBytesIsReportedWhole) {
    const std::vector<std::string> lines =
        override_lines(regression("set", "toml-non-ascii-in-value.txt"));
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(scene_error("", lines),
              "--set _iigurle=\\x00\xd1\xa6%\\x00@`n: _iigurle: unknown key (allowed at the "
              "top level: [figure], [model], [initial], [sim], [[panel]], [animation])");
    EXPECT_EQ(scene_error("", {std::string("figure.t\0x=1", 12)}),
              "--set figure.t\\x00x=1: figure.t\\x00x: unknown key (allowed in [figure]: title, "
              "subtitle, width, height, scale, theme, samples, rows, columns, share_x, share_y, "
              "output, size, dpi, format)");
    EXPECT_EQ(scene_error("[sim]\nschemes = [\"a\\u0000b\"]\n"),
              "f.toml:2:12: sim.schemes[0]: unknown scheme 'a\\x00b' (scheme names hold no "
              "control characters)");
}

}  // namespace
}  // namespace phasespace::fuzz

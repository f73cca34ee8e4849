// `phasespace golden run` as a user runs it: update modes, CI, tolerances, reports, fingerprints,
// command cases, exit codes and signals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>

#include "../app/fault_util.h"
#include "golden/fingerprint.h"
#include "io/gif.h"
#include "io/png.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using ::testing::HasSubstr;
using ::testing::Not;

/// `p` quoted for the shell (the names here hold no single quote). Appended piecewise: GCC 12
/// reports a false -Wrestrict for "'" + std::string.
std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

/// Runs `phasespace golden ARGS` with the environment variable CI set to `ci` (unset if empty).
test::CommandResult golden(const std::string& args, const std::string& ci = "") {
    if (ci.empty()) {
        ::unsetenv("CI");
    } else {
        ::setenv("CI", ci.c_str(), 1);
    }
    test::CommandResult r = test::run_phasespace("golden " + args);
    ::unsetenv("CI");
    return r;
}

/// A small scene: one scheme, `schemes` decides what is drawn.
void write_scene(const fs::path& path, const std::string& scheme) {
    std::ofstream(path) << "[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = [\"" << scheme
                        << "\"]\ndt = 0.01\nduration = 2\n";
}

struct Suite {
    fs::path dir, manifest, report;
};

/// A folder with scenes a, b, c and a manifest of cases a, b, c (scene cases) plus `extra`.
Suite make_suite(const std::string& name, const std::string& extra = "",
                 const std::string& defaults = "") {
    Suite s;
    s.dir = test::scratch_dir("golden-cli-" + name);
    s.manifest = s.dir / "manifest.toml";
    s.report = s.dir / "report";
    write_scene(s.dir / "a.toml", "forward-euler");
    write_scene(s.dir / "b.toml", "backward-euler");
    write_scene(s.dir / "c.toml", "symplectic-euler");
    std::ofstream(s.manifest) << defaults
                              << "[[case]]\nname = \"a\"\nscene = \"a.toml\"\n"
                                 "[[case]]\nname = \"b\"\nscene = \"b.toml\"\n"
                                 "[[case]]\nname = \"c\"\nscene = \"c.toml\"\n"
                              << extra;
    return s;
}

std::string run_args(const Suite& s, const std::string& more = "") {
    return "run " + q(s.manifest) + " --report " + q(s.report) + (more.empty() ? "" : " " + more);
}

/// The bytes `phasespace render SCENE -o OUT` writes (the independent reference for baselines).
std::string rendered(const fs::path& scene, const fs::path& out) {
    const auto r = test::run_phasespace("render " + q(scene) + " -o " + q(out));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_text(out);
}

/// Writes `path` with `n` isolated background pixels (top-left corner, 3 px apart) made black.
void change_pixels(const fs::path& path, int n) {
    io::Image image = io::read_png(path);
    for (int i = 0; i < n; ++i) image.set(2 + 3 * i, 2, {0, 0, 0, 255});
    io::write_png(path, image);
}

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
        ++n;
    }
    return n;
}

std::vector<std::byte> unbase64(const std::string& text) {
    const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::vector<std::byte> out;
    unsigned acc = 0;
    int bits = 0;
    for (const char c : text) {
        if (c == '=') break;
        acc = (acc << 6) | static_cast<unsigned>(digits.find(c));
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<std::byte>((acc >> bits) & 0xff));
        }
    }
    return out;
}

std::vector<std::byte> bytes_of(const fs::path& p) {
    const std::string s = read_text(p);
    std::vector<std::byte> out(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) out[i] = static_cast<std::byte>(s[i]);
    return out;
}

TEST(GoldenCli, AMissingBaselineFailsAndIsNotWrittenByDefault) {
    const Suite s = make_suite("missing-none");
    const auto r = golden(run_args(s));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.out, HasSubstr("FAIL    a: baseline"));
    EXPECT_THAT(r.out, HasSubstr("is missing"));
    EXPECT_THAT(r.out, HasSubstr("--update missing"));
    EXPECT_THAT(r.out, HasSubstr("0 passed, 3 failed"));
    EXPECT_FALSE(fs::exists(s.dir / "a.png"));
    EXPECT_FALSE(fs::exists(s.dir / "fingerprint.toml"));
    // the image it would have written is kept for review
    EXPECT_TRUE(fs::exists(s.report / "a.actual.png"));
}

TEST(GoldenCli, UpdateMissingWritesWhatRenderWritesAndTheFingerprint) {
    const Suite s = make_suite("missing-write");
    const auto r = golden(run_args(s, "--update missing"));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("0 passed, 0 failed, 3 written"));
    for (const char* n : {"a", "b", "c"}) {
        EXPECT_EQ(read_text(s.dir / (std::string(n) + ".png")),
                  rendered(s.dir / (std::string(n) + ".toml"), s.dir / "render.png"))
            << n;
    }
    // The fingerprint of each baseline is what `phasespace info` reports.
    const auto info = test::run_phasespace("info");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const golden::Fingerprints fps = golden::read_fingerprints(s.dir / "fingerprint.toml");
    ASSERT_EQ(fps.size(), 3u);
    const golden::Fingerprint& fp = fps.at("b");
    EXPECT_THAT(info.out, HasSubstr("phasespace     " + fp.phasespace + "\n"));
    EXPECT_THAT(info.out, HasSubstr("backend        " + fp.backend + "\n"));
    EXPECT_THAT(info.out, HasSubstr("GL_VERSION     " + fp.gl_version + "\n"));
    EXPECT_THAT(info.out, HasSubstr("GL_RENDERER    " + fp.gl_renderer + "\n"));
    // A second run passes on the exact-bytes fast path.
    const auto again = golden(run_args(s));
    EXPECT_EQ(again.exit_code, 0) << again.out;
    EXPECT_EQ(count(again.out, "identical bytes"), 3) << again.out;
}

TEST(GoldenCli, WithCiSetMissingBaselinesFailEvenWithUpdateMissing) {
    const Suite s = make_suite("ci");
    for (const char* mode : {"missing", "changed", "all"}) {
        const auto r = golden(run_args(s, std::string("--update ") + mode), "1");
        EXPECT_EQ(r.exit_code, 1) << mode << r.out;
        EXPECT_THAT(r.out, HasSubstr("CI is set")) << mode;
        EXPECT_FALSE(fs::exists(s.dir / "a.png")) << mode;
    }
    // CI set to the empty string counts as unset
    ::setenv("CI", "", 1);
    const auto r = test::run_phasespace("golden " + run_args(s, "--update missing"));
    ::unsetenv("CI");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_TRUE(fs::exists(s.dir / "a.png"));
}

TEST(GoldenCli, UpdateNoneNeverRewritesAFailingBaseline) {
    const Suite s = make_suite("none-keeps");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    change_pixels(s.dir / "b.png", 3);
    const std::string before = read_text(s.dir / "b.png");
    const auto r = golden(run_args(s));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.out, HasSubstr("FAIL    b: 3 differing pixels"));
    EXPECT_EQ(read_text(s.dir / "b.png"), before);
}

TEST(GoldenCli, UpdateChangedRewritesOnlyTheFailingBaselines) {
    // b allows 5 differing pixels; a is exact.
    const Suite s = make_suite("changed");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    {
        std::string m = read_text(s.manifest);
        m.replace(m.find("scene = \"b.toml\"\n"), 17, "scene = \"b.toml\"\nmax_diff_pixels = 5\n");
        std::ofstream(s.manifest) << m;
    }
    const std::string fresh_a = read_text(s.dir / "a.png");
    change_pixels(s.dir / "a.png", 2);  // a: fails (exact)
    change_pixels(s.dir / "b.png", 4);  // b: differs but within its tolerance
    const std::string changed_b = read_text(s.dir / "b.png");
    const std::string c_before = read_text(s.dir / "c.png");
    const auto c_time = fs::last_write_time(s.dir / "c.png");
    const auto r = golden(run_args(s, "--update changed"));
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("UPDATED a: baseline rewritten (was: 2 differing pixels"));
    EXPECT_THAT(r.out, HasSubstr("PASS    b: within tolerance: 4 differing pixels"));
    EXPECT_THAT(r.out, HasSubstr("PASS    c: identical bytes"));
    EXPECT_EQ(read_text(s.dir / "a.png"), fresh_a);    // rewritten with the current image
    EXPECT_EQ(read_text(s.dir / "b.png"), changed_b);  // untouched: within tolerance
    EXPECT_EQ(read_text(s.dir / "c.png"), c_before);
    EXPECT_EQ(fs::last_write_time(s.dir / "c.png"), c_time);
    // --update all also rewrites b, which passes within its tolerance
    const auto all = golden(run_args(s, "--update all"));
    EXPECT_EQ(all.exit_code, 0) << all.out;
    EXPECT_THAT(all.out, HasSubstr("UPDATED b"));
    EXPECT_EQ(read_text(s.dir / "b.png"), rendered(s.dir / "b.toml", s.dir / "render.png"));
    EXPECT_EQ(read_text(s.dir / "c.png"), c_before);
}

TEST(GoldenCli, ToleranceAndMasksDecidePassOrFail) {
    const Suite s = make_suite("tolerance");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    change_pixels(s.dir / "a.png", 4);  // pixels (2,2), (5,2), (8,2), (11,2)
    const auto with = [&](const std::string& keys) {
        std::ofstream(s.manifest) << "[[case]]\nname = \"a\"\nscene = \"a.toml\"\n" << keys;
        return golden(run_args(s));
    };
    auto r = with("max_diff_pixels = 3\n");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("4 differing pixels"));
    EXPECT_THAT(r.out, HasSubstr("fails: 4 differing pixels > --max-diff-pixels 3"));
    r = with("max_diff_pixels = 4\n");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("within tolerance: 4 differing pixels"));
    r = with("max_diff_ratio = 0.0002\n");  // 4 / 19200 = 0.000208
    EXPECT_EQ(r.exit_code, 1) << r.out;
    r = with("max_diff_ratio = 0.00021\n");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    r = with("ignore = [[0, 0, 12, 4]]\n");  // covers (2..11, 2) exactly
    EXPECT_EQ(r.exit_code, 0) << r.out;
    r = with("ignore = [[0, 0, 11, 4]]\n");  // leaves (11, 2) out
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("1 differing pixels"));
    io::Image mask(160, 120, {0, 0, 0, 255});
    for (int x = 0; x < 12; ++x) mask.set(x, 2, {255, 255, 255, 255});
    io::write_png(s.dir / "mask.png", mask);
    r = with("mask = \"mask.png\"\n");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    r = with("mask = \"no-such-mask.png\"\n");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("the mask cannot be read"));
}

TEST(GoldenCli, TheHtmlReportHoldsEveryFailingCaseAndNothingExternal) {
    const Suite s = make_suite("html");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    change_pixels(s.dir / "a.png", 2);
    change_pixels(s.dir / "c.png", 5);
    const auto r = golden(run_args(s));
    EXPECT_EQ(r.exit_code, 1);
    const std::string html = read_text(s.report / "report.html");
    EXPECT_THAT(html, HasSubstr("<!DOCTYPE html>"));
    EXPECT_THAT(html, HasSubstr("id=\"case-a\""));
    EXPECT_THAT(html, HasSubstr("id=\"case-c\""));
    EXPECT_THAT(html, Not(HasSubstr("id=\"case-b\"")));  // passing cases: one table row
    EXPECT_THAT(html, HasSubstr("<td>differing pixels</td><td class=\"n\">2 of 19200</td>"));
    EXPECT_THAT(html, HasSubstr("<td>differing pixels</td><td class=\"n\">5 of 19200</td>"));
    EXPECT_THAT(html, HasSubstr("<td>SSIM (Gaussian)</td>"));
    // expected, actual and diff of both failing cases, inlined
    EXPECT_EQ(count(html, "src=\"data:image/png;base64,"), 6);
    EXPECT_EQ(count(html, "src="), 6);
    EXPECT_THAT(html, Not(HasSubstr("http:")));
    EXPECT_THAT(html, Not(HasSubstr("https:")));
    EXPECT_THAT(html, Not(HasSubstr("<link")));
    // the review tool is one inline script (no src), its style sheet inline
    EXPECT_EQ(count(html, "<script"), 1);
    EXPECT_THAT(html, HasSubstr("<script>"));
    EXPECT_THAT(html, HasSubstr("window.phasespaceReview"));
    EXPECT_THAT(html, HasSubstr("data-kind=\"pixels\""));
    EXPECT_THAT(html, Not(HasSubstr("url(")));
    // The inlined images are the baseline, the kept actual image and the kept diff image.
    std::vector<std::pair<std::string, std::vector<std::byte>>> images;
    const std::string caption = "<figure><figcaption>", data = "src=\"data:image/png;base64,";
    for (std::size_t at = html.find(caption); at != std::string::npos;
         at = html.find(caption, at + 1)) {
        const std::size_t label = at + caption.size();
        const std::size_t label_end = html.find("</figcaption>", label);
        const std::size_t figure_end = html.find("</figure>", label);
        const std::size_t src = html.find(data, label);
        if (src == std::string::npos || src > figure_end) continue;  // no image in this figure
        const std::size_t b64 = src + data.size();
        images.emplace_back(html.substr(label, label_end - label),
                            unbase64(html.substr(b64, html.find('"', b64) - b64)));
    }
    ASSERT_EQ(images.size(), 6u);
    EXPECT_EQ(images[0].first, "expected");
    EXPECT_EQ(images[0].second, bytes_of(s.dir / "a.png"));
    EXPECT_EQ(images[1].first, "actual");
    EXPECT_EQ(images[1].second, bytes_of(s.report / "a.actual.png"));
    EXPECT_EQ(images[2].first, "diff");
    EXPECT_EQ(images[2].second, bytes_of(s.report / "a.diff.png"));
    EXPECT_EQ(images[4].second, bytes_of(s.report / "c.actual.png"));
    // the kept actual image is the current render; the diff marks the 5 changed pixels red
    EXPECT_EQ(read_text(s.report / "c.actual.png"), rendered(s.dir / "c.toml", s.dir / "r.png"));
    const io::Image diff = io::read_png(s.report / "c.diff.png");
    for (int i = 0; i < 5; ++i) EXPECT_EQ(diff.get(2 + 3 * i, 2), (io::Rgba8{255, 0, 0, 255}));
    // Once the case passes, its stale actual and diff images go.
    fs::copy_file(s.report / "c.actual.png", s.dir / "c.png", fs::copy_options::overwrite_existing);
    ASSERT_EQ(golden(run_args(s, "--filter c")).exit_code, 0);
    EXPECT_FALSE(fs::exists(s.report / "c.actual.png"));
    EXPECT_FALSE(fs::exists(s.report / "c.diff.png"));
}

/// Checks that `xml` is well formed as far as a report needs: one root, balanced and properly
/// nested elements, quoted attributes, entities only from the predefined five or numeric.
/// Every & in `text` starts one of XML's five predefined entities or a numeric reference.
bool entities_ok(const std::string& text) {
    for (std::size_t a = text.find('&'); a != std::string::npos; a = text.find('&', a + 1)) {
        const std::size_t semi = text.find(';', a);
        if (semi == std::string::npos) return false;
        const std::string name = text.substr(a + 1, semi - a - 1);
        const bool numeric = name.size() > 1 && name[0] == '#' &&
                             name.find_first_not_of("0123456789", 1) == std::string::npos;
        if (!numeric && name != "amp" && name != "lt" && name != "gt" && name != "quot" &&
            name != "apos") {
            return false;
        }
    }
    return true;
}

bool name_char(char c, bool first) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_' ||
           (!first && (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.'));
}

/// Parses `tag` (between < and >, not a closing tag): its element name, and whether it is
/// self-closing; false when it is not NAME (SPACE ATTR="VALUE")* [/].
bool parse_start_tag(const std::string& tag, std::string& name, bool& self_closing) {
    std::size_t i = 0;
    while (i < tag.size() && name_char(tag[i], i == 0)) ++i;
    if (i == 0) return false;
    name = tag.substr(0, i);
    self_closing = false;
    while (i < tag.size()) {
        const std::size_t before = i;
        while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
        if (i == tag.size()) break;
        if (tag[i] == '/' && i + 1 == tag.size()) {
            self_closing = true;
            break;
        }
        if (i == before) return false;  // attributes are separated by white space
        const std::size_t attr = i;
        while (i < tag.size() && name_char(tag[i], i == attr)) ++i;
        if (i == attr || i + 1 >= tag.size() || tag[i] != '=' || tag[i + 1] != '"') return false;
        const std::size_t close = tag.find('"', i + 2);
        if (close == std::string::npos) return false;
        if (!entities_ok(tag.substr(i + 2, close - i - 2))) return false;
        i = close + 1;
    }
    return true;
}

::testing::AssertionResult well_formed_xml(const std::string& xml) {
    std::vector<std::string> stack;
    std::size_t i = 0;
    int roots = 0;
    if (xml.rfind("<?xml ", 0) != 0) return ::testing::AssertionFailure() << "no XML declaration";
    i = xml.find("?>") + 2;
    while (i < xml.size()) {
        const std::size_t lt = xml.find('<', i);
        const std::string text =
            xml.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
        if (!entities_ok(text)) return ::testing::AssertionFailure() << "bad & in " << text;
        if (lt == std::string::npos) break;
        const std::size_t gt = xml.find('>', lt);
        if (gt == std::string::npos) return ::testing::AssertionFailure() << "unclosed tag";
        const std::string tag = xml.substr(lt + 1, gt - lt - 1);
        if (tag.find('<') != std::string::npos) return ::testing::AssertionFailure() << "< in tag";
        if (tag[0] == '/') {
            if (stack.empty() || stack.back() != tag.substr(1)) {
                return ::testing::AssertionFailure() << "mismatched </" << tag.substr(1) << ">";
            }
            stack.pop_back();
        } else {
            std::string name;
            bool self_closing = false;
            if (!parse_start_tag(tag, name, self_closing)) {
                return ::testing::AssertionFailure() << "bad tag <" << tag << ">";
            }
            if (stack.empty()) ++roots;
            if (!self_closing) stack.push_back(name);
        }
        i = gt + 1;
    }
    if (!stack.empty()) return ::testing::AssertionFailure() << "<" << stack.back() << "> open";
    if (roots != 1) return ::testing::AssertionFailure() << roots << " root elements";
    return ::testing::AssertionSuccess();
}

TEST(GoldenCli, JunitXmlIsWellFormedWithOneFailurePerFailedCase) {
    const Suite s =
        make_suite("junit", "[[case]]\nname = \"cmd<&>\"\ncommand = \"exit 1 {out}\"\n");
    std::string m = read_text(s.manifest);
    m.replace(m.find("cmd<&>"), 6, "broken");
    std::ofstream(s.manifest) << m;
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 1);
    change_pixels(s.dir / "b.png", 1);
    const auto r = golden(run_args(s));
    EXPECT_EQ(r.exit_code, 1);
    const std::string xml = read_text(s.report / "junit.xml");
    EXPECT_TRUE(well_formed_xml(xml)) << xml;
    // the checker checks
    EXPECT_FALSE(well_formed_xml(xml.substr(0, xml.size() - 14)));
    EXPECT_TRUE(well_formed_xml("<?xml version=\"1.0\"?>\n<a x=\"1 &amp; 2\"><b/>t&#39;</a>\n"));
    EXPECT_FALSE(well_formed_xml("<?xml version=\"1.0\"?>\n<a x=1></a>"));
    EXPECT_FALSE(well_formed_xml("<?xml version=\"1.0\"?>\n<a x=\"&\"></a>"));
    EXPECT_FALSE(well_formed_xml("<?xml version=\"1.0\"?>\n<a>&bogus;</a>"));
    EXPECT_FALSE(well_formed_xml("<?xml version=\"1.0\"?>\n<a><b></a></b>"));
    EXPECT_FALSE(well_formed_xml("<?xml version=\"1.0\"?>\n<a/><a/>"));
    EXPECT_THAT(xml, HasSubstr("<testsuite name=\"" + s.manifest.string() +
                               "\" tests=\"4\" failures=\"2\" errors=\"0\" skipped=\"0\""));
    EXPECT_EQ(count(xml, "<testcase "), 4);
    EXPECT_EQ(count(xml, "<failure "), 2);
    EXPECT_THAT(xml, HasSubstr("<failure type=\"mismatch\" message=\"1 differing pixels"));
    EXPECT_THAT(xml, HasSubstr("<failure type=\"no-image\" message=\"no image: the command "
                               "exited with status 1\""));
    EXPECT_THAT(xml, HasSubstr("name=\"gl_renderer\""));
}

TEST(GoldenCli, AMismatchUnderAnotherFingerprintSaysSo) {
    const Suite s = make_suite("fingerprint");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    auto fps = golden::read_fingerprints(s.dir / "fingerprint.toml");
    const std::string renderer = fps.at("a").gl_renderer;
    fps.at("a").gl_renderer = "NVIDIA GeForce RTX 4090/PCIe/SSE2";
    fps.at("b").gl_renderer = "NVIDIA GeForce RTX 4090/PCIe/SSE2";
    golden::write_fingerprints(s.dir / "fingerprint.toml", fps);
    change_pixels(s.dir / "a.png", 1);
    const auto r = golden(run_args(s));
    EXPECT_EQ(r.exit_code, 1);
    const std::string line =
        r.out.substr(r.out.find("FAIL    a"),
                     r.out.find('\n', r.out.find("FAIL    a")) - r.out.find("FAIL    a"));
    EXPECT_THAT(line, HasSubstr("rendering environment differs from the baseline's: "
                                "gl_renderer 'NVIDIA GeForce RTX 4090/PCIe/SSE2' -> '" +
                                renderer + "'"));
    // b passes (identical bytes): a different fingerprint alone is not worth a word
    EXPECT_THAT(r.out, HasSubstr("PASS    b: identical bytes ("));
    EXPECT_THAT(r.out, Not(HasSubstr("PASS    b: identical bytes [")));
    const std::string html = read_text(s.report / "report.html");
    EXPECT_THAT(html, HasSubstr("The rendering environment differs from the one the baseline was "
                                "written in"));
    EXPECT_THAT(html, HasSubstr("gl_renderer &#39;NVIDIA GeForce RTX 4090/PCIe/SSE2&#39;"));
    EXPECT_THAT(read_text(s.report / "junit.xml"), HasSubstr("(rendering environment differs)"));
}

TEST(GoldenCli, CommandCasesWriteTheirPngAtOut) {
    const Suite s = make_suite(
        "command",
        "[[case]]\nname = \"argv\"\ncommand = [\"{phasespace}\", \"render\", \"a.toml\", \"-o\", "
        "\"{out}\"]\nbaseline = \"a.png\"\n"
        "[[case]]\nname = \"shell\"\ncommand = \"cp 'b copy.png' {out} && echo copied\"\n"
        "baseline = \"b.png\"\n");
    ASSERT_EQ(golden(run_args(s, "--update missing --filter a --filter b")).exit_code, 0);
    fs::copy_file(s.dir / "b.png", s.dir / "b copy.png");
    const auto r = golden(run_args(s, "--filter argv --filter shell"));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("PASS    argv: identical bytes"));
    EXPECT_THAT(r.out, HasSubstr("PASS    shell: identical bytes"));
    // {out} is a private temporary file: nothing is left in the manifest's folder
    for (const auto& e : fs::directory_iterator(s.dir)) {
        EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp")));
    }
    change_pixels(s.dir / "b copy.png", 2);
    const auto fail = golden(run_args(s, "--filter shell"));
    EXPECT_EQ(fail.exit_code, 1);
    EXPECT_THAT(fail.out, HasSubstr("FAIL    shell: 2 differing pixels"));
}

/// `text` with every time a run measures replaced by "T": the console's "(0.02 s)", the HTML's
/// "0.013 s" cells, JUnit's time="..." (also inside the JSON's strings) and the JSON's
/// "seconds".
std::string without_times(std::string text) {
    static const std::regex times(
        R"re(\([0-9.e+-]+ s\)|>[0-9.e+-]+ s<|time=\\?"[0-9.e+-]+\\?"|"seconds": ?[0-9.e+-]+)re");
    return std::regex_replace(text, times, "T");
}

TEST(GoldenCli, JobsMakeCommandCasesAheadButTheOutputIsTheSameForEveryCount) {
    // command cases between scene cases: passing, failing, missing, one whose command fails
    // and one that is slow (the next ones are made while it runs): -j 1, 2 and 8 print, report
    // and keep the same, in manifest order
    const Suite s = make_suite(
        "jobs",
        "[[case]]\nname = \"same\"\ncommand = \"cp a.png {out}\"\nbaseline = \"a.png\"\n"
        "[[case]]\nname = \"slow\"\ncommand = \"sleep 0.3 && cp b.png {out}\"\n"
        "baseline = \"b.png\"\n"
        "[[case]]\nname = \"changed\"\ncommand = \"cp changed.png {out}\"\nbaseline = \"a.png\"\n"
        "[[case]]\nname = \"scene\"\nscene = \"b.toml\"\nbaseline = \"b.png\"\n"
        "[[case]]\nname = \"exits\"\ncommand = \"echo broken >&2; exit 3; touch {out}\"\n"
        "[[case]]\nname = \"missing\"\ncommand = \"cp b.png {out}\"\nbaseline = \"none.png\"\n"
        "[[case]]\nname = \"other\"\ncommand = \"cp c.png {out}\"\nbaseline = \"a.png\"\n");
    ASSERT_EQ(golden(run_args(s, "--update missing --filter '[abc]'")).exit_code, 0);
    fs::copy_file(s.dir / "a.png", s.dir / "changed.png");
    change_pixels(s.dir / "changed.png", 5);
    std::vector<std::string> outputs;
    for (const char* jobs : {"1", "2", "8"}) {
        const auto r = golden(run_args(s, std::string("-j ") + jobs));
        EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
        std::string all = without_times(r.out);
        for (const char* file : {"report.html", "junit.xml", "report.json", "changed.actual.png",
                                 "changed.diff.png", "other.actual.png", "missing.actual.png"}) {
            all += std::string("\n--- ") + file + "\n" + without_times(read_text(s.report / file));
        }
        outputs.push_back(all);
    }
    EXPECT_EQ(outputs[0], outputs[1]);
    EXPECT_EQ(outputs[0], outputs[2]);
    // the order and the verdicts, as the one-at-a-time run gives them
    const std::string& out = outputs[0];
    const std::vector<std::string> lines = {"PASS    a: identical bytes",
                                            "PASS    same: identical bytes",
                                            "PASS    slow: identical bytes",
                                            "FAIL    changed: 5 differing pixels",
                                            "PASS    scene: identical bytes",
                                            "FAIL    exits: no image: the command exited with "
                                            "status 3",
                                            "FAIL    missing: baseline",
                                            "FAIL    other: "};
    std::size_t at = 0;
    for (const std::string& line : lines) {
        const std::size_t found = out.find(line, at);
        EXPECT_NE(found, std::string::npos) << line << " after position " << at << " in\n" << out;
        if (found != std::string::npos) at = found;
    }
    EXPECT_THAT(out, HasSubstr("stderr: broken"));
    EXPECT_THAT(out, HasSubstr("golden: 6 passed, 4 failed, 0 written, 0 updated of 10 cases"));
    // --jobs takes 0 (the hardware threads) up to 256
    EXPECT_EQ(golden(run_args(s, "-j 0")).exit_code, 1);
    const auto bad = golden(run_args(s, "--jobs -1"));
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
    EXPECT_THAT(bad.err, HasSubstr("--jobs"));
}

TEST(GoldenCli, VectorCasesAreRasterisedAndComparedLikePngs) {
    // a scene's PDF and a command's SVG, rasterised at 96 dpi, against the PNG render of the
    // same scene: the same geometry (SSIM; at 160 x 120 measured 0.94 for the PDF), though not
    // the same pixels; at 192 dpi the size
    // doubles and the comparison says so; a file pdftocairo cannot read is a clear failure
    const Suite s = make_suite(
        "vector",
        "[[case]]\nname = \"a-pdf\"\nscene = \"a.toml\"\noutput = \"pdf\"\n"
        "baseline = \"a.png\"\nmin_ssim = 0.9\n"
        "[[case]]\nname = \"a-svg\"\ncommand = [\"{phasespace}\", \"render\", \"a.toml\", "
        "\"-o\", \"{out}\"]\noutput = \"svg\"\nbaseline = \"a.png\"\nmin_ssim = 0.9\n"
        "[[case]]\nname = \"a-big\"\nscene = \"a.toml\"\noutput = \"pdf\"\ndpi = 192\n"
        "baseline = \"a.png\"\nmin_ssim = 0.9\n"
        "[[case]]\nname = \"not-pdf\"\ncommand = \"echo hello > {out}\"\noutput = \"pdf\"\n");
    ASSERT_EQ(golden(run_args(s, "--update missing --filter '[a]'")).exit_code, 0);
    const auto r = golden(run_args(s, "--filter 'a*' --filter not-pdf"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.out, HasSubstr("PASS    a-pdf: within tolerance"));
    EXPECT_THAT(r.out, HasSubstr("PASS    a-svg: within tolerance"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    a-big:"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    a-big: size 320x240, baseline 160x120"));
    EXPECT_THAT(r.out,
                HasSubstr("FAIL    not-pdf: no image: pdftocairo could not rasterise the pdf"));
    EXPECT_FALSE(fs::exists(s.dir / "not-pdf.png"));
}

TEST(GoldenCli, ACommandThatFailsOrWritesNoPngIsAClearFailingCase) {
    const Suite s = make_suite(
        "command-fails",
        "[[case]]\nname = \"exits\"\ncommand = \"echo 'no scene here' >&2; exit 3; {out}\"\n"
        "[[case]]\nname = \"nofile\"\ncommand = [\"true\", \"{out}\"]\n"
        "[[case]]\nname = \"notpng\"\ncommand = \"echo hello > {out}\"\n"
        "[[case]]\nname = \"noprogram\"\ncommand = [\"./no-such-program\", \"{out}\"]\n"
        "[[case]]\nname = \"slow\"\ncommand = \"sleep 30; {out}\"\ntimeout = 0.5\n"
        "[[case]]\nname = \"chatty\"\ncommand = \"for i in $(seq 12); do echo line$i >&2; done; "
        "exit 2; {out}\"\n");
    const auto r = golden(run_args(s, "--update missing"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.out, HasSubstr("WROTE   a"));  // the other cases still run
    EXPECT_THAT(r.out, HasSubstr("FAIL    exits: no image: the command exited with status 3"));
    EXPECT_THAT(r.out, HasSubstr("stderr: no scene here"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    nofile: no image: the command exited with status 0 but "
                                 "wrote no file at {out}"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    notpng: no image: the command's output is not a PNG"));
    // a program that cannot be started is named by posix_spawn's error, not a 127 exit status
    EXPECT_THAT(r.out, HasSubstr("FAIL    noprogram: no image: cannot start ./no-such-program: "
                                 "No such file or directory"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    slow: no image: the command timed out after 0.5 s"));
    // the last 8 lines of a command's stderr
    EXPECT_THAT(r.out, HasSubstr("the command exited with status 2\n          stderr: line5\n"));
    EXPECT_THAT(r.out, HasSubstr("stderr: line12\n"));
    EXPECT_THAT(r.out, Not(HasSubstr("stderr: line4\n")));
    EXPECT_THAT(r.out, HasSubstr("0 passed, 6 failed, 3 written"));
    for (const char* n : {"exits", "nofile", "notpng", "noprogram", "slow", "chatty"}) {
        EXPECT_FALSE(fs::exists(s.dir / (std::string(n) + ".png"))) << n;
    }
}

TEST(GoldenCli, FontAndShaderDirReachSceneCasesAndTheShaderDirCommandCases) {
    const Suite s = make_suite("assets",
                               "[[case]]\nname = \"env\"\ncommand = \"echo "
                               "shaders=$PHASESPACE_SHADER_DIR >&2; exit 1; {out}\"\n");
    const fs::path source = PHASESPACE_SOURCE_DIR;
    fs::copy(source / "shaders", s.dir / "shaders");
    auto r = golden(run_args(s, "--update missing --shader-dir " + q(s.dir / "shaders")));
    EXPECT_EQ(r.exit_code, 1) << r.err;  // the env case fails, printing what it was given
    EXPECT_THAT(r.out, HasSubstr("WROTE   a"));
    EXPECT_THAT(r.out, HasSubstr("stderr: shaders=" + (s.dir / "shaders").string() + "\n"));
    // the scene cases compile the folder's shaders
    fs::copy(source / "shaders", s.dir / "broken");
    std::ofstream(s.dir / "broken" / "polyline.frag", std::ios::app) << "\nthis is not GLSL\n";
    r = golden(run_args(s, "--filter a --shader-dir " + q(s.dir / "broken")));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.out, HasSubstr("broken/polyline.frag: GLSL compile error"));
    // the embedded font is assets/fonts/DejaVuSans.ttf: the same pixels; a bold one: others
    r = golden(run_args(s, "--filter a --font " + q(source / "assets/fonts/DejaVuSans.ttf")));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    const fs::path bold = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
    if (!fs::exists(bold)) GTEST_SKIP() << bold << " missing (fonts-dejavu-core)";
    r = golden(run_args(s, "--filter a --font " + q(bold)));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("FAIL    a: "));
}

TEST(GoldenCli, UsageAndManifestErrorsHaveTheirExitCodes) {
    const Suite s = make_suite("usage");
    auto r = golden(run_args(s, "--update sometimes"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("--update 'sometimes' is not one of none|missing|changed|all"));
    r = golden(run_args(s, "--colour"));
    EXPECT_EQ(r.exit_code, 2);
    r = golden("");
    EXPECT_EQ(r.exit_code, 2);
    r = golden(run_args(s, "--filter nothing-like-this"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("matches none of the 3 cases"));
    r = golden("run " + q(s.dir / "none.toml"));
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_THAT(r.err, HasSubstr("none.toml: cannot read the manifest"));
    std::ofstream(s.manifest, std::ios::app) << "[[case]]\nname = \"d\"\nscene = 7\n";
    r = golden(run_args(s));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr(s.manifest.string() + ":12:9: case[3].scene: expected a string"));
    EXPECT_EQ(test::line_count(r.err), 1);
    EXPECT_FALSE(fs::exists(s.report));
    r = golden("run --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_THAT(r.out, HasSubstr("--update"));
    EXPECT_THAT(r.out, HasSubstr("--font"));
    EXPECT_THAT(r.out, HasSubstr("--shader-dir"));
    r = golden("--help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_THAT(r.out, HasSubstr("2 usage error or invalid manifest"));
}

TEST(GoldenCli, AnUnwritableReportIsExitCode4) {
    const Suite s = make_suite("unwritable");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    std::ofstream(s.dir / "afile") << "x";
    const auto r = golden("run " + q(s.manifest) + " --report " + q(s.dir / "afile" / "report"));
    EXPECT_EQ(r.exit_code, 4) << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr("afile"));
}

TEST(GoldenCli, SigtermStopsTheRunLeavingNoPartialFile) {
    const Suite s =
        make_suite("sigterm", "[[case]]\nname = \"slow\"\ncommand = \"sleep 30; {out}\"\n");
    // Start the run, wait until the first baseline is complete, then SIGTERM it.
    const fs::path status = s.dir / "status";
    const std::string script = std::string("CI= '") + PHASESPACE_EXE + "' golden " +
                               run_args(s, "--update missing") + " >" + q(s.dir / "out") + " 2>" +
                               q(s.dir / "err") + " & pid=$!; for i in $(seq 600); do [ -f " +
                               q(s.dir / "c.png") + " ] && break; sleep 0.05; done; sleep 0.3; " +
                               "kill -TERM $pid; wait $pid; echo $? >" + q(status);
    ASSERT_EQ(std::system(("bash -c " + q(script)).c_str()), 0);
    EXPECT_EQ(read_text(status), "143\n") << read_text(s.dir / "err");
    EXPECT_THAT(read_text(s.dir / "err"), HasSubstr("interrupted by SIGTERM"));
    EXPECT_FALSE(fs::exists(s.report / "report.html"));
    EXPECT_FALSE(fs::exists(s.report / "junit.xml"));
    EXPECT_FALSE(fs::exists(s.dir / "slow.png"));
    // the baselines written before the signal are complete, and so is their fingerprint file
    EXPECT_EQ(read_text(s.dir / "c.png"), rendered(s.dir / "c.toml", s.dir / "r.png"));
    EXPECT_EQ(golden::read_fingerprints(s.dir / "fingerprint.toml").size(), 3u);
    for (const fs::path& d : {s.dir, s.report}) {
        if (!fs::exists(d)) continue;
        for (const auto& e : fs::directory_iterator(d)) {
            EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp")));
        }
    }
}

// `golden approve`: the kept actual images become the baselines, nothing else changes.

TEST(GoldenApprove, WritesTheKeptActualImageAsTheBaselineWithItsFingerprint) {
    const Suite s = make_suite("approve");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    change_pixels(s.dir / "a.png", 2);
    change_pixels(s.dir / "c.png", 5);
    const std::string manifest_before = read_text(s.manifest);
    const std::string c_before = read_text(s.dir / "c.png");
    ASSERT_EQ(golden(run_args(s)).exit_code, 1);
    const auto r = golden("approve " + q(s.report) + " a");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("APPROVED a: " + (s.dir / "a.png").string()));
    EXPECT_THAT(r.out, HasSubstr("golden approve: 1 baseline(s) written"));
    // the baseline is the kept actual image, which is what render writes for the scene
    EXPECT_EQ(read_text(s.dir / "a.png"), read_text(s.report / "a.actual.png"));
    EXPECT_EQ(read_text(s.dir / "a.png"), rendered(s.dir / "a.toml", s.dir / "r.png"));
    EXPECT_EQ(read_text(s.dir / "c.png"), c_before);  // not named: untouched
    EXPECT_EQ(read_text(s.manifest), manifest_before);
    const golden::Fingerprints f = golden::read_fingerprints(s.dir / "fingerprint.toml");
    ASSERT_EQ(f.count("a"), 1u);
    // the next run passes a and still fails c
    const auto again = golden(run_args(s));
    EXPECT_EQ(again.exit_code, 1);
    EXPECT_THAT(again.out, HasSubstr("PASS    a: identical bytes"));
    EXPECT_THAT(again.out, HasSubstr("FAIL    c:"));
}

TEST(GoldenApprove, AllFailedApprovesEveryFailedCaseAndTheManifestFormNeedsTheReport) {
    const Suite s = make_suite("approve-all");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    change_pixels(s.dir / "a.png", 2);
    change_pixels(s.dir / "c.png", 5);
    ASSERT_EQ(golden(run_args(s)).exit_code, 1);
    const auto r =
        golden("approve " + q(s.manifest) + " --report " + q(s.report) + " --all-failed");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("golden approve: 2 baseline(s) written"));
    EXPECT_EQ(golden(run_args(s)).exit_code, 0);
}

TEST(GoldenApprove, RefusesUnknownPassingAndStaleCasesWritingNothing) {
    const Suite s = make_suite("approve-refuse");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    change_pixels(s.dir / "a.png", 2);
    ASSERT_EQ(golden(run_args(s)).exit_code, 1);
    const std::string a_before = read_text(s.dir / "a.png");
    const std::string fp_before = read_text(s.dir / "fingerprint.toml");
    auto r = golden("approve " + q(s.report) + " a no-such-case");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("'no-such-case' is not a case of"));
    r = golden("approve " + q(s.report) + " b");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("'b' passed in"));
    r = golden("approve " + q(s.report));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("name the cases to approve, or --all-failed"));
    r = golden("approve " + q(s.dir / "no-such-report") + " a");
    EXPECT_EQ(r.exit_code, 3);
    // a baseline changed after the report: the report is stale
    fs::last_write_time(s.dir / "a.png",
                        fs::last_write_time(s.report / "report.json") + std::chrono::seconds(5));
    r = golden("approve " + q(s.report) + " a");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("changed after the report was written"));
    EXPECT_EQ(read_text(s.dir / "a.png"), a_before);
    EXPECT_EQ(read_text(s.dir / "fingerprint.toml"), fp_before);
}

TEST(GoldenApprove, NeverWritesOverTheSceneOrTheManifest) {
    const Suite s = make_suite(
        "approve-scene", "[[case]]\nname = \"m\"\nscene = \"a.toml\"\nbaseline = \"a.toml\"\n");
    ASSERT_EQ(golden(run_args(s, "--filter m")).exit_code, 1);  // a.toml is not a PNG: failed
    ASSERT_TRUE(fs::exists(s.report / "m.actual.png"));
    const std::string scene = read_text(s.dir / "a.toml");
    const auto r = golden("approve " + q(s.report) + " m");
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_THAT(r.err, HasSubstr("an input of the manifest (refused)"));
    EXPECT_EQ(read_text(s.dir / "a.toml"), scene);
}

TEST(GoldenApprove, WritesIntoTheSetTheRunWroteTo) {
    const Suite s = make_suite("approve-sets", "", "baselines = \"baselines\"\n");
    ASSERT_EQ(golden(run_args(s, "--update missing --baseline-set mine")).exit_code, 0);
    ASSERT_TRUE(fs::exists(s.dir / "baselines" / "mine" / "a.png"));
    change_pixels(s.dir / "baselines" / "mine" / "a.png", 3);
    ASSERT_EQ(golden(run_args(s, "--baseline-set mine")).exit_code, 1);
    const auto r = golden("approve " + q(s.report) + " a");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_EQ(read_text(s.dir / "baselines" / "mine" / "a.png"),
              read_text(s.report / "a.actual.png"));
    EXPECT_EQ(
        golden::read_fingerprints(s.dir / "baselines" / "mine" / "fingerprint.toml").count("a"),
        1u);
    EXPECT_EQ(golden(run_args(s, "--baseline-set mine")).exit_code, 0);
}

// Animation cases: a command writes a GIF, compared with a GIF baseline frame by frame.

/// A 5-frame 12x9 GIF at `fps`: a dot moving right; `changed` pixels of frame 3 made black.
void write_animation(const fs::path& path, int changed = 0, double fps = 30) {
    io::GifOptions o;
    o.fps = fps;
    io::GifWriter w(path, 12, 9, o);
    for (int k = 0; k < 5; ++k) {
        io::Image f(12, 9, {90, 120, 160, 255});
        f.set(1 + k, 4, {250, 30, 30, 255});
        if (k == 2) {
            for (int i = 0; i < changed; ++i) f.set(2 * i, 0, {0, 0, 0, 255});
        }
        w.add_frame(f);
    }
    w.finish();
}

TEST(GoldenAnimation, ACommandsGifIsComparedFrameByFrameKeptAndApproved) {
    const fs::path dir = test::scratch_dir("golden-gif");
    const fs::path manifest = dir / "manifest.toml", report = dir / "report";
    std::ofstream(manifest) << "[[case]]\nname = \"anim\"\ncommand = \"cp made.gif {out}\"\n"
                               "baseline = \"anim.gif\"\n";
    write_animation(dir / "made.gif");
    const std::string run = "run " + q(manifest) + " --report " + q(report);
    auto r = golden(run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_EQ(read_text(dir / "anim.gif"), read_text(dir / "made.gif"));
    r = golden(run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    anim: identical bytes"));
    // frame 3 changed: the case fails naming it, keeps the GIF and the worst frame's diff
    write_animation(dir / "made.gif", 2);
    r = golden(run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("FAIL    anim: 1 of 5 frames differ; worst frame 3: 2 differing "
                                 "pixels"));
    EXPECT_THAT(r.out, HasSubstr("fails: frame 3: 2 differing pixels"));
    EXPECT_EQ(read_text(report / "anim.actual.gif"), read_text(dir / "made.gif"));
    const io::Image diff = io::read_png(report / "anim.diff.png");
    EXPECT_EQ(diff.get(0, 0), (io::Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(diff.get(2, 0), (io::Rgba8{255, 0, 0, 255}));
    EXPECT_THAT(read_text(report / "report.html"), HasSubstr("data-case=\"anim\""));
    // merge-reports carries the kept GIF along
    r = golden("merge-reports " + q(report) + " --report " + q(dir / "merged"));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_EQ(read_text(dir / "merged" / "anim.actual.gif"), read_text(dir / "made.gif"));
    // within 2 pixels per frame it passes
    std::ofstream(manifest, std::ios::app) << "max_diff_pixels = 2\n";
    r = golden(run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("within tolerance: 5 frames, worst frame 3: 2 differing pixels"));
    // other delays fail even with equal pixels
    write_animation(dir / "made.gif", 0, 20);
    r = golden(run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("fails: frame 1: delay 5 cs, expected 3"));
    // approving the kept GIF makes it the baseline
    r = golden("approve " + q(report) + " anim");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_EQ(read_text(dir / "anim.gif"), read_text(dir / "made.gif"));
    EXPECT_EQ(golden(run).exit_code, 0);
}

TEST(GoldenAnimation, AScenesCaseWithAGifBaselineFailsSayingWhy) {
    const Suite s = make_suite(
        "golden-gif-scene", "[[case]]\nname = \"g\"\nscene = \"a.toml\"\nbaseline = \"g.gif\"\n");
    const auto r = golden(run_args(s, "--filter g"));
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("a GIF baseline needs a command case"));
}

}  // namespace
}  // namespace phasespace

namespace phasespace {
namespace {

TEST(GoldenCli, BudgetReachesTheSceneCasesBeforeAnyWork) {
    const Suite s = make_suite("budget");
    ASSERT_EQ(golden(run_args(s, "--update missing")).exit_code, 0);
    // a.toml: 2 s at dt 0.01 = 200 spring-steps, over a work budget of 100
    const auto r = golden(run_args(s, "--budget work=100 --filter a"));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("the scene takes 200 spring-steps (runs 200), over the work "
                                 "budget of 100"));
    EXPECT_THAT(golden(run_args(s, "--budget work=200 --filter a")).out,
                HasSubstr("PASS    a: identical bytes"));
    const auto bad = golden(run_args(s, "--budget speed=3"));
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_THAT(bad.err, HasSubstr("--budget speed=3"));
}

TEST(GoldenCli, ACommandsGigabyteOfStderrLeavesItsLastLinesAndNoGrowth) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not the program's RSS";
#endif
    // 300 MB of stderr, then the line that says what went wrong: the report keeps a tail of the
    // log (read from its file), never the whole log in memory
    const Suite s = make_suite(
        "stderr-tail",
        "[[case]]\nname = \"loud\"\ncommand = \"head -c 300000000 /dev/zero | tr '\\\\0' x >&2; "
        "echo; echo the last words >&2; exit 3; {out}\"\n");
    const test::Child child = test::spawn_phasespace(
        {"golden", "run", s.manifest.string(), "--report", s.report.string(), "--filter", "loud"},
        s.dir, s.dir / "logs");
    ASSERT_GT(child.pid, 0);
    int status = 0;
    rusage usage{};
    ASSERT_EQ(::wait4(child.pid, &status, 0, &usage), child.pid);
    const std::string out = read_text(child.out);
    EXPECT_EQ(WEXITSTATUS(status), 1) << out << read_text(child.err);
    EXPECT_THAT(out, HasSubstr("FAIL    loud: no image: the command exited with status 3"));
    EXPECT_THAT(out, HasSubstr("stderr: the last words\n"));
    EXPECT_LT(out.size(), 200000u);  // 8 lines, each bounded
    EXPECT_LT(usage.ru_maxrss, 200 * 1024) << "peak RSS " << usage.ru_maxrss << " kB";
}

TEST(GoldenCli, ASecondSignalEndsTheRunAtOnceAndKillsTheCasesCommand) {
    // the command ignores nothing but outlives SIGTERM: its shell traps it (and notes it), so
    // the first SIGINT leaves golden waiting out the grace period before SIGKILL
    const Suite s = make_suite(
        "second-signal",
        "[[case]]\nname = \"stubborn\"\ncommand = \"trap 'echo >> term' TERM; echo $$ > pid; "
        "while :; do sleep 0.05; done; {out}\"\n");
    const test::Child child =
        test::spawn_phasespace({"golden", "run", s.manifest.string(), "--report", s.report.string(),
                                "--filter", "stubborn"},
                               s.dir, s.dir / "logs");
    ASSERT_GT(child.pid, 0);
    ASSERT_TRUE(test::eventually([&] { return read_text(s.dir / "pid").ends_with("\n"); }));
    const pid_t shell = std::stoi(read_text(s.dir / "pid"));
    ::kill(child.pid, SIGINT);
    // golden has seen the first signal: it sent the command's group SIGTERM
    ASSERT_TRUE(test::eventually([&] { return fs::exists(s.dir / "term"); }));
    ::kill(child.pid, SIGINT);
    const test::Outcome o = test::wait_for(child);
    EXPECT_TRUE(o.signalled) << "exit " << o.exit_code << ": " << o.err;
    EXPECT_EQ(o.signal, SIGINT);
    // the command was killed before golden ended (its zombie is reaped by init)
    EXPECT_TRUE(test::eventually([&] {
        const std::string stat = read_text("/proc/" + std::to_string(shell) + "/stat");
        return stat.empty() || stat.find(") Z ") != std::string::npos;
    }));
    EXPECT_FALSE(fs::exists(s.report / "report.html"));
    EXPECT_FALSE(fs::exists(s.dir / "stubborn.png"));
}

}  // namespace
}  // namespace phasespace

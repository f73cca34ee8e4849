// `golden run` in CI: shards, retries and flaky cases, the JSON summary, GitHub annotations and
// merged shard reports.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "../app/cli_test.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

/// prefix + i, appended piecewise (GCC 12's false -Wrestrict on "x" + std::string).
std::string numbered(const char* prefix, int i, const char* suffix = "") {
    std::string s(prefix);
    s.append(std::to_string(i)).append(suffix);
    return s;
}

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

test::CommandResult golden(const std::string& args) {
    ::unsetenv("CI");
    return test::run_phasespace("golden " + args);
}

/// A suite of `n` command cases c0..c(n-1) copying one committed PNG, baselines written.
fs::path command_suite(const std::string& name, int n, const std::string& extra = "") {
    const fs::path dir = test::scratch_dir("golden-ci-" + name);
    fs::copy_file(std::string(PHASESPACE_SOURCE_DIR) + "/tests/compare/skimage/one-pixel.a.png",
                  dir / "image.png", fs::copy_options::overwrite_existing);
    std::ofstream m(dir / "manifest.toml");
    for (int i = 0; i < n; ++i) {
        m << "[[case]]\nname = \"c" << i << "\"\ncommand = \"cp image.png {out}\"\n";
        fs::copy_file(dir / "image.png", dir / numbered("c", i, ".png"),
                      fs::copy_options::overwrite_existing);
    }
    m << extra;
    return dir;
}

int count_of(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
        ++n;
    }
    return n;
}

nlohmann::json json_of(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

TEST(GoldenCi, ShardsTakeEveryNthCaseAndTogetherAllOnce) {
    const fs::path dir = command_suite("shards", 7);
    std::multiset<std::string> seen;
    for (int i = 1; i <= 3; ++i) {
        const auto r =
            golden("run " + q(dir / "manifest.toml") + " --report " + q(dir / numbered("r", i)) +
                   " --json --shard " + numbered("", i, "/3"));
        ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
        const nlohmann::json j = nlohmann::json::parse(r.out);
        EXPECT_EQ(j["shard"], numbered("", i, "/3"));
        std::vector<std::string> names;
        for (const auto& c : j["cases"]) names.push_back(c["name"]), seen.insert(c["name"]);
        // positions i-1, i-1+3, ...: shard 1 of 3 is c0, c3, c6
        const std::vector<std::vector<std::string>> expected{
            {"c0", "c3", "c6"}, {"c1", "c4"}, {"c2", "c5"}};
        EXPECT_EQ(names, expected[std::size_t(i - 1)]);
    }
    EXPECT_EQ(seen.size(), 7u);
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 7u);
    // a shard past the count is a usage error; an empty shard passes
    EXPECT_EQ(golden("run " + q(dir / "manifest.toml") + " --shard 4/3").exit_code, 2);
    EXPECT_EQ(golden("run " + q(dir / "manifest.toml") + " --shard 0/3").exit_code, 2);
    EXPECT_EQ(golden("run " + q(dir / "manifest.toml") + " --shard 1/x").exit_code, 2);
    const auto empty =
        golden("run " + q(dir / "manifest.toml") + " --report " + q(dir / "e") + " --shard 9/9");
    EXPECT_EQ(empty.exit_code, 0) << empty.out;
    EXPECT_THAT(empty.out, HasSubstr("of 0 cases in shard 9/9"));
}

TEST(GoldenCi, ACommandCaseThatPassesOnARetryIsFlaky) {
    // fails on its first run (no state file yet), then writes the image
    const fs::path dir =
        command_suite("flaky", 1,
                      "[[case]]\nname = \"f\"\ncommand = \"test -f state && cp image.png {out} || "
                      "{ touch state; exit 3; }\"\nretries = 2\nbaseline = \"c0.png\"\n"
                      "[[case]]\nname = \"never\"\ncommand = \"exit 4; echo {out}\"\nretries = 1\n"
                      "baseline = \"c0.png\"\n");
    const auto r = golden("run " + q(dir / "manifest.toml") + " --report " + q(dir / "report") +
                          " --annotations github");
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("PASS    f: identical bytes"));
    EXPECT_THAT(r.out, HasSubstr("[flaky: passed on attempt 2 of 3]"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    never: no image: the command exited with status 4"));
    EXPECT_THAT(r.out, HasSubstr("[failed all 2 attempts]"));
    EXPECT_THAT(r.out, HasSubstr("2 passed, 1 failed, 0 written, 0 updated of 3 cases (1 flaky)"));
    // GitHub workflow commands: an error for the failed case, a warning for the flaky one
    EXPECT_THAT(r.out, HasSubstr("::warning file=" + (dir / "manifest.toml").string() +
                                 ",line=4,col=1,title=golden f is flaky::identical bytes%0A"
                                 "attempt 1: no image: the command exited with status 3"));
    EXPECT_THAT(r.out, HasSubstr("::error file=" + (dir / "manifest.toml").string() +
                                 ",line=9,col=1,title=golden never failed::no image"));
    const std::string junit = test::read_text(dir / "report" / "junit.xml");
    EXPECT_THAT(junit, HasSubstr("<flakyFailure message=\"attempt 1: no image: the command "
                                 "exited with status 3\"/>"));
    EXPECT_THAT(junit, HasSubstr("<rerunFailure message=\"attempt 1: no image: the command "
                                 "exited with status 4\"/>"));
    EXPECT_THAT(junit, HasSubstr("failures=\"1\""));
    const nlohmann::json j = json_of(dir / "report" / "report.json");
    EXPECT_EQ(j["flaky"], 1);
    EXPECT_EQ(j["cases"][1]["attempts"], 2);
    EXPECT_EQ(j["cases"][1]["flaky"], true);
    EXPECT_EQ(j["cases"][2]["attempts"], 2);
    EXPECT_EQ(j["cases"][2]["flaky"], false);
    EXPECT_THAT(test::read_text(dir / "report" / "report.html"), HasSubstr("(flaky)"));
}

TEST(GoldenCi, RetriesAreForCommandCasesOnly) {
    const fs::path dir = test::scratch_dir("golden-ci-retries-scene");
    std::ofstream(dir / "manifest.toml")
        << "[[case]]\nname = \"a\"\nscene = \"a.toml\"\nretries = 2\n";
    const auto r = golden("run " + q(dir / "manifest.toml"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("manifest.toml:4:11: case[0].retries: only command cases retry"));
}

TEST(GoldenCi, JsonSummaryReplacesTheLinesAndCountsAgree) {
    const fs::path dir = command_suite("json", 3);
    // c2 differs: one pixel changed in its baseline
    fs::copy_file(std::string(PHASESPACE_SOURCE_DIR) + "/tests/compare/skimage/one-pixel.b.png",
                  dir / "c2.png", fs::copy_options::overwrite_existing);
    const auto r =
        golden("run " + q(dir / "manifest.toml") + " --report " + q(dir / "report") + " --json");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_THAT(r.out, Not(HasSubstr("PASS ")));
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["passed"], 2);
    EXPECT_EQ(j["failed"], 1);
    EXPECT_EQ(j["exit_code"], 1);
    EXPECT_EQ(j["cases"].size(), 3u);
    EXPECT_EQ(j["cases"][2]["status"], "failed");
    EXPECT_EQ(j["cases"][2]["failure"], "mismatch");
    EXPECT_EQ(j["cases"][2]["metrics"]["diff_pixels"], 1);
    EXPECT_TRUE(j["cases"][0]["metrics"]["psnr_db"].is_null());
    // the report folder's report.json is the same summary
    EXPECT_EQ(json_of(dir / "report" / "report.json")["cases"][2]["summary"],
              j["cases"][2]["summary"]);
}

TEST(GoldenCi, MergedShardReportsHoldEveryCaseOnce) {
    const fs::path dir = command_suite("merge", 5);
    fs::copy_file(std::string(PHASESPACE_SOURCE_DIR) + "/tests/compare/skimage/one-pixel.b.png",
                  dir / "c3.png", fs::copy_options::overwrite_existing);
    for (int i = 1; i <= 2; ++i) {
        golden("run " + q(dir / "manifest.toml") + " --report " + q(dir / numbered("shard", i)) +
               " --shard " + numbered("", i, "/2"));
    }
    const auto r = golden("merge-reports " + q(dir / "shard1") + " " + q(dir / "shard2") +
                          " --report " + q(dir / "merged"));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;  // c3 failed in shard 2
    EXPECT_THAT(r.out, HasSubstr("2 reports merged: 4 passed, 1 failed, 0 written, 0 updated of "
                                 "5 cases"));
    const std::string junit = test::read_text(dir / "merged" / "junit.xml");
    EXPECT_THAT(junit, HasSubstr("<testsuites name=\"phasespace golden\" tests=\"5\" "
                                 "failures=\"1\""));
    for (const char* n : {"c0", "c1", "c2", "c3", "c4"}) {
        std::string key = "name=\"";
        key.append(n).push_back('"');
        EXPECT_EQ(count_of(junit, key), 1) << n;
    }
    const std::string html = test::read_text(dir / "merged" / "report.html");
    EXPECT_EQ(count_of(html, "<section"), 1);
    EXPECT_THAT(html, HasSubstr("id=\"case-c3\""));
    EXPECT_THAT(html, Not(HasSubstr("src=\"http")));
    EXPECT_TRUE(fs::is_regular_file(dir / "merged" / "c3.actual.png"));
    EXPECT_TRUE(fs::is_regular_file(dir / "merged" / "c3.diff.png"));
    EXPECT_EQ(json_of(dir / "merged" / "report.json")["cases"].size(), 5u);
    // a folder without a report is exit code 3, naming it
    const auto bad = golden("merge-reports " + q(dir / "shard1") + " " + q(dir / "nothing"));
    EXPECT_EQ(bad.exit_code, 3);
    EXPECT_THAT(bad.err, HasSubstr("nothing/report.json: no report.json"));
}

}  // namespace
}  // namespace phasespace

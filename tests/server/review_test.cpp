// `phasespace golden review`'s server over loopback (httplib's client): the report served with
// the token, approve writing the kept actual image as the baseline, and the request checks
// (token, Host, Origin) refusing what `phasespace serve` refuses.
#include <gtest/gtest.h>

#include <httplib.h>
#include <chrono>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "golden/manifest.h"
#include "golden/report.h"
#include "golden/run.h"
#include "io/png.h"
#include "server/review.h"

namespace phasespace::server {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kToken = "00112233445566778899aabbccddeeff";

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// A manifest of two scene cases whose images the test makes itself (no GL): a 6x4 blue image
/// for "a" against a red baseline (fails) and a green one for "b" against a green baseline.
class ReviewTest : public ::testing::Test {
  protected:
    void SetUp() override {
        // one folder per test: ctest runs them in parallel processes
        dir_ = fs::path(PHASESPACE_BINARY_DIR) / "test-scratch" /
               (std::string("review-server-") +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        for (const char* scene : {"a.toml", "b.toml"}) std::ofstream(dir_ / scene) << "\n";
        std::ofstream(dir_ / "manifest.toml") << "[[case]]\nname = \"a\"\nscene = \"a.toml\"\n"
                                                 "[[case]]\nname = \"b\"\nscene = \"b.toml\"\n";
        io::write_png(dir_ / "a.png", io::Image(6, 4, {255, 0, 0, 255}));
        io::write_png(dir_ / "b.png", io::Image(6, 4, {0, 255, 0, 255}));
        // baselines are older than the run that compares them (the file system's clock moves in
        // ticks of milliseconds: one written in the run's tick counts as newer than its report)
        for (const char* png : {"a.png", "b.png"})
            fs::last_write_time(dir_ / png,
                                fs::last_write_time(dir_ / png) - std::chrono::seconds(2));
        manifest_ = golden::load_manifest(dir_ / "manifest.toml");
        golden::RunParams params;
        params.report_dir = dir_ / "report";
        std::ostringstream console;
        const golden::RunSummary s = golden::run_golden(
            manifest_, params,
            [](const golden::Case& c) {
                return golden::MadeImage{
                    io::encode_png(io::Image(
                        6, 4,
                        c.name == "a" ? io::Rgba8{0, 0, 255, 255} : io::Rgba8{0, 255, 0, 255})),
                    std::nullopt};
            },
            console);
        ASSERT_EQ(s.failed, 1) << console.str();
        ReviewOptions o;
        o.token = kToken;
        o.manifest = manifest_;
        o.report_dir = dir_ / "report";
        server_ = std::make_unique<ReviewServer>(std::move(o));
    }

    httplib::Client client() const {
        httplib::Client c("127.0.0.1", server_->port());
        c.set_read_timeout(30, 0);
        return c;
    }
    httplib::Result approve(const std::string& name, httplib::Headers headers) const {
        return client().Post("/api/approve", headers, json{{"case", name}}.dump(),
                             "application/json");
    }

    fs::path dir_;
    golden::Manifest manifest_;
    std::unique_ptr<ReviewServer> server_;
};

TEST_F(ReviewTest, ServesTheReportWithItsTokenAndTheReviewTool) {
    EXPECT_EQ(server_->url(),
              "http://127.0.0.1:" + std::to_string(server_->port()) + "/?token=" + kToken);
    const auto page = client().Get(std::string("/?token=") + kToken);
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->body.find(std::string("window.PHASESPACE_REVIEW={\"token\":\"") + kToken),
              std::string::npos);
    EXPECT_NE(page->body.find("window.phasespaceReview"), std::string::npos);
    EXPECT_NE(page->body.find("data-case=\"a\""), std::string::npos);
    EXPECT_NE(page->get_header_value("Set-Cookie").find(kToken), std::string::npos);
    // the rest of the page as it is on disk, the marker replaced
    std::string on_disk = read_file(dir_ / "report" / "report.html");
    EXPECT_EQ(page->body.size(),
              on_disk.size() - golden::kReviewMarker.size() +
                  std::string("<script>window.PHASESPACE_REVIEW={\"token\":\"").size() + 32 +
                  std::string("\"};</script>").size());
}

TEST_F(ReviewTest, RefusesRequestsWithoutTheTokenOrFromAnotherSite) {
    const auto no_token = client().Get("/");
    ASSERT_TRUE(no_token);
    EXPECT_EQ(no_token->status, 403);
    EXPECT_EQ(json::parse(no_token->body)["ok"], false);
    const auto wrong = approve("a", {{"X-Phasespace-Token", "0123"}});
    ASSERT_TRUE(wrong);
    EXPECT_EQ(wrong->status, 403);
    const auto host = approve("a", {{"X-Phasespace-Token", kToken}, {"Host", "evil.example:80"}});
    ASSERT_TRUE(host);
    EXPECT_EQ(host->status, 403);
    EXPECT_EQ(json::parse(host->body)["error"], "the Host header does not name this server");
    const auto origin =
        approve("a", {{"X-Phasespace-Token", kToken}, {"Origin", "http://evil.example"}});
    ASSERT_TRUE(origin);
    EXPECT_EQ(origin->status, 403);
    EXPECT_EQ(json::parse(origin->body)["error"], "cross-origin request refused");
    // none of them wrote the baseline
    EXPECT_EQ(io::read_png(dir_ / "a.png").get(0, 0), (io::Rgba8{255, 0, 0, 255}));
    EXPECT_EQ(server_->approved(), 0);
}

TEST_F(ReviewTest, ApproveWritesTheKeptActualImageAndRefusesUnknownAndPassingCases) {
    const httplib::Headers auth = {{"X-Phasespace-Token", kToken}};
    const auto unknown = approve("zz", auth);
    ASSERT_TRUE(unknown);
    EXPECT_EQ(unknown->status, 400);
    EXPECT_NE(json::parse(unknown->body)["error"].get<std::string>().find("'zz' is not a case"),
              std::string::npos);
    const auto passed = approve("b", auth);
    ASSERT_TRUE(passed);
    EXPECT_EQ(passed->status, 400);
    const auto bad = client().Post("/api/approve", auth, "not json", "application/json");
    ASSERT_TRUE(bad);
    EXPECT_EQ(bad->status, 400);
    const auto ok = approve("a", auth);
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 200) << ok->body;
    const json body = json::parse(ok->body);
    EXPECT_EQ(body["ok"], true);
    EXPECT_EQ(body["written"][0], (dir_ / "a.png").string());
    EXPECT_EQ(read_file(dir_ / "a.png"), read_file(dir_ / "report" / "a.actual.png"));
    EXPECT_EQ(io::read_png(dir_ / "a.png").get(0, 0), (io::Rgba8{0, 0, 255, 255}));
    EXPECT_EQ(server_->approved(), 1);
    // a second approval of the same report would replace a baseline newer than it: refused
    const auto again = approve("a", auth);
    ASSERT_TRUE(again);
    EXPECT_EQ(again->status, 400);
}

}  // namespace
}  // namespace phasespace::server

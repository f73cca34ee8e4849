// The request handling of `phasespace serve` over loopback, with httplib's client: the token
// and its cookie, Host and Origin, the body limit, file keys refused, JSON errors, limits,
// stale renders, separate clients, and PNGs identical to a render of the downloaded scene.
#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "figure/render.h"
#include "io/png.h"
#include "scene/scene.h"
#include "server/requests.h"
#include "server/server.h"

namespace phasespace::server {
namespace {

using json = nlohmann::json;

constexpr const char* kScene = R"(# a small figure
[figure]
width = 160
height = 120
output = "tiny.png"

[model]
k = 100

[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = 0.05
duration = 2
)";

class ServeTest : public ::testing::Test {
  protected:
    static ServeOptions options() {
        ServeOptions o;
        o.port = 0;
        o.token = "0123456789abcdef0123456789abcdef";
        o.scenes = {{"tiny", kScene, "tiny.toml"}};
        o.contexts = 1;
        return o;
    }
    void SetUp() override { server_ = std::make_unique<Server>(options()); }

    httplib::Client client() const {
        httplib::Client c("127.0.0.1", server_->port());
        c.set_read_timeout(60, 0);
        return c;
    }
    httplib::Headers auth() const { return {{"X-Phasespace-Token", server_->token()}}; }
    httplib::Result post(const std::string& path, const json& body) const {
        return client().Post(path.c_str(), auth(), body.dump(), "application/json");
    }
    std::uint64_t new_client() const {
        const auto r = post("/api/clients", json::object());
        EXPECT_EQ(r->status, 200) << r->body;
        return json::parse(r->body).at("client").get<std::uint64_t>();
    }
    static json error_of(const httplib::Result& r) {
        const json j = json::parse(r->body);
        EXPECT_FALSE(j.at("ok").get<bool>());
        return j;
    }

    std::unique_ptr<Server> server_;
};

TEST_F(ServeTest, EveryRequestWithoutTheTokenIsRefusedWith403AndAJsonError) {
    for (const char* path : {"/", "/app.js", "/api/scenes", "/api/png?client=1", "/nothing"}) {
        const auto r = client().Get(path);
        ASSERT_TRUE(r) << path;
        EXPECT_EQ(r->status, 403) << path;
        EXPECT_NE(error_of(r).at("error").get<std::string>().find("token"), std::string::npos);
    }
    const auto wrong = client().Get("/?token=0123456789abcdef0123456789abcdee");
    EXPECT_EQ(wrong->status, 403);
    const auto post_without = client().Post("/api/clients", "{}", "application/json");
    EXPECT_EQ(post_without->status, 403);
}

TEST_F(ServeTest, TheTokenInTheUrlSetsACookieThatAuthorisesLaterRequests) {
    const auto page = client().Get(("/?token=" + server_->token()).c_str());
    ASSERT_EQ(page->status, 200);
    EXPECT_NE(page->body.find("<script type=\"module\" src=\"app.js\">"), std::string::npos);
    const std::string cookie = page->get_header_value("Set-Cookie");
    EXPECT_EQ(cookie,
              "phasespace_token=" + server_->token() + "; Path=/; HttpOnly; SameSite=Strict");
    const auto later =
        client().Get("/api/scenes", {{"Cookie", "a=b; phasespace_token=" + server_->token()}});
    ASSERT_EQ(later->status, 200);
    EXPECT_EQ(json::parse(later->body).at("scenes"), json::array({"tiny"}));
    const auto bad_cookie = client().Get("/api/scenes", {{"Cookie", "phasespace_token=nope"}});
    EXPECT_EQ(bad_cookie->status, 403);
}

TEST_F(ServeTest, HostAndOriginMustNameThisServer) {
    const std::string port = std::to_string(server_->port());
    auto with = [&](httplib::Headers h) {
        h.emplace("X-Phasespace-Token", server_->token());
        return client().Get("/api/scenes", h)->status;
    };
    EXPECT_EQ(with({{"Host", "evil.example:" + port}}), 403);  // DNS rebinding
    EXPECT_EQ(with({{"Host", "127.0.0.1:1"}}), 403);           // another port
    EXPECT_EQ(with({{"Host", "localhost:" + port}}), 200);
    EXPECT_EQ(with({{"Origin", "http://evil.example"}}), 403);  // cross-site
    EXPECT_EQ(with({{"Origin", "https://127.0.0.1:" + port}}), 403);
    EXPECT_EQ(with({{"Origin", "http://127.0.0.1:" + port}}), 200);
    EXPECT_EQ(with({{"Origin", "null"}}), 403);
}

TEST_F(ServeTest, ABodyOverOneMebibyteIs413WithAJsonError) {
    const std::string big(kMaxBody + 1, ' ');
    const auto r = client().Post("/api/render", auth(), big, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 413);
    EXPECT_EQ(error_of(r).at("error"), "the request body is over 1 MiB");
}

TEST_F(ServeTest, BadRequestsAreJsonErrorsAndTheServerGoesOn) {
    EXPECT_EQ(error_of(client().Post("/api/render", auth(), "{", "application/json")).at("error"),
              "the request body is not a JSON object");
    const auto unknown = post("/api/render", {{"client", 999}, {"seq", 1}});
    EXPECT_EQ(unknown->status, 404);
    EXPECT_EQ(error_of(unknown).at("error"), "unknown client 999 (reload the page)");
    const auto no_seq = post("/api/render", {{"client", new_client()}});
    EXPECT_EQ(no_seq->status, 400);
    EXPECT_EQ(error_of(no_seq).at("error"), "missing field \"seq\"");
    const auto nowhere = client().Get("/nowhere", auth());
    EXPECT_EQ(nowhere->status, 404);
    EXPECT_EQ(error_of(nowhere).at("error"), "no such page");
    EXPECT_EQ(client().Get("/api/scenes", auth())->status, 200);
}

TEST_F(ServeTest, ThePageCannotNameFiles) {
    const std::uint64_t id = new_client();
    const auto output =
        post("/api/render", {{"client", id}, {"seq", 1}, {"set", {{"figure.output", "x.png"}}}});
    EXPECT_EQ(output->status, 400);
    EXPECT_EQ(error_of(output).at("error"),
              "set figure.output: the page cannot name files (figure.output)");
    for (const char* field : {"font", "shader_dir", "output"}) {
        const auto r = post("/api/render", {{"client", id}, {"seq", 2}, {field, "/etc/passwd"}});
        EXPECT_EQ(r->status, 400) << field;
        EXPECT_EQ(error_of(r).at("error"),
                  std::string("field \"") + field + "\": the page cannot name files");
    }
    // another output name than the file's, in the edited text: refused at the key
    std::string text = kScene;
    text.replace(text.find("tiny.png"), 8, "other.png");
    const auto edited = post("/api/render", {{"client", id}, {"seq", 3}, {"text", text}});
    EXPECT_EQ(edited->status, 400);
    const json e = error_of(edited);
    EXPECT_EQ(e.at("error"), "tiny.toml:5:1: figure.output: the page cannot name files");
    EXPECT_EQ(e.at("line"), 5);  // output = ... is the file's fifth line
    EXPECT_EQ(e.at("column"), 1);
    // a path out of the output folder is the scene parser's error, at the value
    text = kScene;
    text.replace(text.find("tiny.png"), 8, "../../etc/x.png");
    const json up = error_of(post("/api/render", {{"client", id}, {"seq", 4}, {"text", text}}));
    EXPECT_EQ(up.at("line"), 5);
    EXPECT_EQ(up.at("column"), 10);
    // the file's own name is kept: the unedited text renders
    EXPECT_EQ(post("/api/render", {{"client", id}, {"seq", 5}, {"text", kScene}})->status, 200);
}

TEST_F(ServeTest, ABrokenSceneIsAnErrorAtItsLineAndColumnAndTheStateStays) {
    const std::uint64_t id = new_client();
    std::string text = kScene;
    text.replace(text.find("k = 100"), 7, "k = -3");
    std::string expected;
    try {
        scene::parse_scene(text, "tiny.toml");
    } catch (const InvalidInput& e) {
        expected = e.what();
    }
    ASSERT_FALSE(expected.empty());
    const auto r = post("/api/render", {{"client", id}, {"seq", 1}, {"text", text}});
    EXPECT_EQ(r->status, 400);
    const json e = error_of(r);
    EXPECT_EQ(e.at("error"), expected);
    EXPECT_EQ(e.at("line"), 8);
    EXPECT_EQ(expected.substr(0, 14), "tiny.toml:8:5:");
    EXPECT_EQ(e.at("column"), 5);
    // the session kept the last good scene: it still renders
    EXPECT_EQ(post("/api/render", {{"client", id}, {"seq", 2}})->status, 200);
}

TEST_F(ServeTest, TheCliLimitsHold) {
    const std::uint64_t id = new_client();
    const auto wide =
        post("/api/render", {{"client", id}, {"seq", 1}, {"width", 100000}, {"height", 100}});
    EXPECT_EQ(wide->status, 400);
    EXPECT_NE(error_of(wide).at("error").get<std::string>().find("figure.width"),
              std::string::npos);
    const auto steps =
        post("/api/render", {{"client", id}, {"seq", 2}, {"set", {{"sim.duration", 1e9}}}});
    EXPECT_EQ(steps->status, 400);
    EXPECT_NE(error_of(steps).at("error").get<std::string>().find("budget"), std::string::npos)
        << steps->body;
}

TEST_F(ServeTest, ARenderIsThePngThatPhasespaceRenderMakesOfTheDownloadedScene) {
    const std::uint64_t id = new_client();
    const auto r = post("/api/render", {{"client", id},
                                        {"seq", 1},
                                        {"width", 170},
                                        {"height", 130},
                                        {"scale", 1},
                                        {"set", {{"sim.dt", 0.08}}}});
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
    EXPECT_EQ(r->get_header_value("X-Phasespace-Seq"), "1");
    EXPECT_TRUE(std::regex_match(
        r->get_header_value("Server-Timing"),
        std::regex(
            R"(parse;dur=[0-9]+\.[0-9], queue;dur=[0-9]+\.[0-9], render;dur=[0-9]+\.[0-9], encode;dur=[0-9]+\.[0-9])")))
        << r->get_header_value("Server-Timing");
    const auto png = client().Get(("/api/png?client=" + std::to_string(id)).c_str(), auth());
    EXPECT_EQ(png->body, r->body);
    const auto toml = client().Get(("/api/scene?client=" + std::to_string(id)).c_str(), auth());
    ASSERT_EQ(toml->status, 200);
    const scene::Scene s = scene::parse_scene(toml->body, "downloaded.toml");
    EXPECT_EQ(s.figure.width, 170);
    EXPECT_EQ(s.figure.height, 130);
    EXPECT_EQ(s.sim.dt, std::vector<double>{0.08});
    figure::SceneRenderer renderer(render::Backend::auto_);
    const std::vector<std::byte> bytes = io::encode_png(renderer.render(s));
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), r->body);
    const io::Image image = io::decode_png(bytes);
    EXPECT_EQ(image.width(), 170);
    EXPECT_EQ(image.height(), 130);
}

TEST_F(ServeTest, AnOlderSequenceNumberIsStale) {
    const std::uint64_t id = new_client();
    EXPECT_EQ(post("/api/render", {{"client", id}, {"seq", 5}})->status, 200);
    const auto old = post("/api/render", {{"client", id}, {"seq", 4}});
    EXPECT_EQ(old->status, 409);
    EXPECT_TRUE(json::parse(old->body).at("stale").get<bool>());
}

TEST_F(ServeTest, EachClientHasItsOwnState) {
    const std::uint64_t a = new_client(), b = new_client();
    EXPECT_NE(a, b);
    ASSERT_EQ(post("/api/render", {{"client", a}, {"seq", 1}, {"set", {{"model.k", 400}}}})->status,
              200);
    const auto ca = client().Get(("/api/controls?client=" + std::to_string(a)).c_str(), auth());
    const auto cb = client().Get(("/api/controls?client=" + std::to_string(b)).c_str(), auth());
    EXPECT_EQ(json::parse(ca->body).at("controls").at("k"), 400.0);
    EXPECT_EQ(json::parse(cb->body).at("controls").at("k"), 100.0);
}

TEST_F(ServeTest, NothingIsSavedWithoutAllowSave) {
    const std::uint64_t id = new_client();
    const auto r = post("/api/save", {{"client", id}, {"name", "x"}});
    EXPECT_EQ(r->status, 403);
    EXPECT_EQ(error_of(r).at("error"), "saving is off: start the server with --allow-save DIR");
}

TEST(ServeSave, AllowSaveWritesOnlyInsideItsFolder) {
    const std::filesystem::path dir =
        std::filesystem::path(PHASESPACE_BINARY_DIR) / "tests/server/save-test";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    ServeOptions o;
    o.port = 0;
    o.scenes = {{"tiny", kScene, "tiny.toml"}};
    o.allow_save = dir;
    o.contexts = 1;
    Server server(o);
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(60, 0);
    const httplib::Headers h = {{"X-Phasespace-Token", server.token()}};
    const auto made = c.Post("/api/clients", h, "{}", "application/json");
    const std::uint64_t id = json::parse(made->body).at("client");
    const json render = {{"client", id}, {"seq", 1}};
    const auto png = c.Post("/api/render", h, render.dump(), "application/json");
    ASSERT_EQ(png->status, 200);
    for (const char* bad : {"../x", "a/b", "", ".hidden"}) {
        const json body = {{"client", id}, {"name", bad}};
        EXPECT_EQ(c.Post("/api/save", h, body.dump(), "application/json")->status, 400) << bad;
    }
    const json body = {{"client", id}, {"name", "lecture-1"}};
    const auto saved = c.Post("/api/save", h, body.dump(), "application/json");
    ASSERT_EQ(saved->status, 200) << saved->body;
    std::ifstream in(dir / "lecture-1.png", std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    EXPECT_EQ(bytes.str(), png->body);
    EXPECT_TRUE(std::filesystem::exists(dir / "lecture-1.toml"));
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 2);
}

TEST(ServeRequests, HostOriginCookieAndLocationParsers) {
    const Authority a = authority_for("127.0.0.1", 8717);
    EXPECT_TRUE(host_allowed(a, "127.0.0.1:8717"));
    EXPECT_TRUE(host_allowed(a, "LOCALHOST:8717"));
    EXPECT_TRUE(host_allowed(a, "[::1]:8717"));
    EXPECT_FALSE(host_allowed(a, "127.0.0.1"));
    EXPECT_FALSE(host_allowed(a, "127.0.0.1:8717x"));
    EXPECT_FALSE(host_allowed(a, "127.0.0.1:08717"));
    EXPECT_FALSE(host_allowed(a, "127.0.0.1:+8717"));
    EXPECT_FALSE(host_allowed(a, "attacker.example:8717"));
    EXPECT_TRUE(origin_allowed(a, "", "127.0.0.1:8717"));
    EXPECT_FALSE(origin_allowed(a, "http://127.0.0.1:8717/path", "127.0.0.1:8717"));
    const Authority any = authority_for("0.0.0.0", 80);
    EXPECT_TRUE(host_allowed(any, "lab-laptop:80"));
    EXPECT_TRUE(origin_allowed(any, "http://lab-laptop:80", "lab-laptop:80"));
    EXPECT_FALSE(origin_allowed(any, "http://evil:80", "lab-laptop:80"));
    EXPECT_EQ(cookie_value("a=1; phasespace_token=xyz ; b=2", kTokenCookie), "xyz");
    EXPECT_EQ(cookie_value("phasespace_tokenx=1", kTokenCookie), std::nullopt);
    EXPECT_TRUE(token_matches("abc", "abc"));
    EXPECT_FALSE(token_matches("abd", "abc"));
    EXPECT_FALSE(token_matches("", ""));
    const std::string t = make_token();
    EXPECT_EQ(t.size(), 32u);
    EXPECT_NE(t, make_token());
    const Located l = locate("x.toml:12:3: model.k: expected > 0", "x.toml");
    EXPECT_EQ(l.line, 12);
    EXPECT_EQ(l.column, 3);
    EXPECT_EQ(locate("--set a=1: bad", "x.toml").line, 0);
    // The fuzzer's find: a signed number is text, not a location.
    const Located negative = locate("x.toml:-2:5: model.k: bad", "x.toml");
    EXPECT_EQ(negative.line, 0);
    EXPECT_EQ(negative.column, 0);
    EXPECT_EQ(locate("x.toml:2:-5: model.k: bad", "x.toml").column, 0);
    EXPECT_EQ(locate("x.toml:99999999999:1: bad", "x.toml").line, 0);
    EXPECT_EQ(key_location("[figure]\n  output = \"a\"\n", "output"), std::make_pair(2, 3));
    EXPECT_EQ(key_location("outputs = 1\n", "output"), std::make_pair(0, 0));
}

}  // namespace
}  // namespace phasespace::server

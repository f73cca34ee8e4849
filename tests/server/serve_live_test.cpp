// `phasespace serve`'s second round over loopback: the scrubber's frames and the play stream
// (Server-Sent Events) are animate's frames, a reader that stops reading drops frames and stalls
// no other client, stopping the server ends a stream, the GIF/MP4/PDF/SVG downloads are the
// bytes `phasespace animate` / `render` write for the downloaded scene, and the force law's
// controls.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "animation/animate.h"
#include "animation/frame_plan.h"
#include "scene/cost.h"
#include "scene/scene.h"
#include "server/server.h"

namespace phasespace::server {
namespace {

using json = nlohmann::json;

// 61 frames of 160 x 120 at 240 fps: a quarter of a second of playback
constexpr const char* kScene = R"(# a small animation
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

[animation]
fps = 240
time_scale = 8
)";

// 2000 springs as two density panels (their runs stream: figure::density_streams), 31 frames
constexpr const char* kDensityScene = R"(# a small density animation
[figure]
width = 720
height = 260

[initial]
kind = "disk"
n = 2000
q0 = 1
v0 = 0
radius = 0.3

[model]
k = 4

[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = 0.05
duration = 1.5

[[panel]]
kind = "phase"
repeat = "scheme"
draw = "density"
density = "time"
x_limits = [-1.6, 1.6]
y_limits = [-3.2, 3.2]
equal_aspect = false

[animation]
fps = 20
)";

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    return bytes.str();
}

std::filesystem::path scratch(const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(PHASESPACE_BINARY_DIR) / "tests/server/live" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// The bytes `phasespace ARGS` writes to `out` (the CLI itself, as a user runs it).
std::string cli(const std::string& args, const std::filesystem::path& out) {
    const std::string command =
        std::string("'") + PHASESPACE_CLI + "' " + args + " >/dev/null 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    return read_file(out);
}

/// The events of a Server-Sent Events text: (event, data) pairs.
std::vector<std::pair<std::string, json>> events_of(const std::string& text) {
    std::vector<std::pair<std::string, json>> out;
    std::size_t at = 0;
    while (true) {
        const std::size_t end = text.find("\n\n", at);
        if (end == std::string::npos) break;
        const std::string block = text.substr(at, end - at);
        at = end + 2;
        const std::size_t nl = block.find('\n');
        EXPECT_EQ(block.rfind("event: ", 0), 0u) << block;
        EXPECT_EQ(block.compare(nl + 1, 6, "data: "), 0) << block;
        out.emplace_back(block.substr(7, nl - 7), json::parse(block.substr(nl + 7)));
    }
    return out;
}

std::string unbase64(const std::string& s) {
    std::string out;
    int bits = 0, value = 0;
    for (const char ch : s) {
        const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char* p = std::strchr(alphabet, ch);
        if (ch == '=' || p == nullptr) break;
        value = (value << 6) | static_cast<int>(p - alphabet);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<char>((value >> bits) & 0xff));
        }
    }
    return out;
}

class ServeLiveTest : public ::testing::Test {
  protected:
    void SetUp() override {
        ServeOptions o;
        o.port = 0;
        o.token = "0123456789abcdef0123456789abcdef";
        o.scenes = {{"tiny", kScene, "tiny.toml"}, {"density", kDensityScene, "density.toml"}};
        o.contexts = 2;
        server_ = std::make_unique<Server>(o);
    }

    httplib::Client client() const {
        httplib::Client c("127.0.0.1", server_->port());
        c.set_read_timeout(120, 0);
        return c;
    }
    httplib::Headers auth() const { return {{"X-Phasespace-Token", server_->token()}}; }
    httplib::Result get(const std::string& path) const {
        return client().Get(path.c_str(), auth());
    }
    httplib::Result post(const std::string& path, const json& body) const {
        return client().Post(path.c_str(), auth(), body.dump(), "application/json");
    }
    /// A new client with one render (seq 1) on screen.
    std::uint64_t rendered_client(std::size_t scene = 0) {
        const auto made =
            post("/api/clients", scene == 0 ? json::object() : json{{"scene", scene}});
        EXPECT_EQ(made->status, 200) << made->body;
        const std::uint64_t id = json::parse(made->body).at("client");
        const auto r = post("/api/render", {{"client", id}, {"seq", 1}});
        EXPECT_EQ(r->status, 200) << r->body;
        return id;
    }
    std::string q(std::uint64_t id) const { return "?client=" + std::to_string(id); }
    /// The downloaded scene of `id`, written into `dir`.
    std::filesystem::path downloaded_scene(std::uint64_t id, const std::filesystem::path& dir) {
        const auto toml = get("/api/scene" + q(id));
        EXPECT_EQ(toml->status, 200);
        const std::filesystem::path file = dir / "downloaded.toml";
        std::ofstream(file, std::ios::binary) << toml->body;
        return file;
    }

    std::unique_ptr<Server> server_;
};

TEST_F(ServeLiveTest, AScrubbedFrameIsTheFrameAnimateWritesOfTheDownloadedScene) {
    const std::uint64_t id = rendered_client();
    const std::filesystem::path dir = scratch("scrub");
    const std::filesystem::path scene = downloaded_scene(id, dir);
    const std::filesystem::path frames = dir / "frames";
    (void)cli("animate '" + scene.string() + "' --format frames -o '" + frames.string() + "'",
              frames / "frame_00001.png");
    for (const int k : {0, 7, 60}) {
        const auto r = get("/api/frame" + q(id) + "&seq=" + std::to_string(10 + k) +
                           "&frame=" + std::to_string(k));
        ASSERT_EQ(r->status, 200) << r->body;
        EXPECT_EQ(r->get_header_value("X-Phasespace-Frame"), std::to_string(k));
        // frame k shows t = k time_scale / fps, at most the run's 2 s
        EXPECT_DOUBLE_EQ(std::stod(r->get_header_value("X-Phasespace-Time")),
                         std::min(2.0, k * 8.0 / 240.0));
        EXPECT_EQ(r->body, read_file(frames / animation::frame_name(k, 61))) << "frame " << k;
    }
    EXPECT_EQ(get("/api/frame" + q(id) + "&seq=99&frame=61")->status, 400);  // 61 frames: 0..60
    EXPECT_EQ(get("/api/frame" + q(id) + "&seq=5&frame=1")->status, 409);    // older than 70
}

TEST_F(ServeLiveTest, AStreamedScenesScrubbedAndPlayedFramesAreTheFramesAnimateWrites) {
    // density panels only: the scrubber keeps the stream and steps on to a later frame, or
    // from the start to an earlier one; the player steps from frame to frame
    const std::uint64_t id = rendered_client(1);
    const std::filesystem::path dir = scratch("scrub-density");
    const std::filesystem::path scene = downloaded_scene(id, dir);
    const std::filesystem::path frames = dir / "frames";
    (void)cli("animate '" + scene.string() + "' --format frames -o '" + frames.string() + "'",
              frames / "frame_00001.png");
    int seq = 10;
    for (const int k : {4, 4, 20, 2, 30, 0}) {
        const auto r = get("/api/frame" + q(id) + "&seq=" + std::to_string(++seq) +
                           "&frame=" + std::to_string(k));
        ASSERT_EQ(r->status, 200) << r->body;
        EXPECT_EQ(r->body, read_file(frames / animation::frame_name(k, 31))) << "frame " << k;
    }
    std::string text;
    const auto r = client().Get(("/api/play" + q(id) + "&from=25").c_str(), auth(),
                                [&](const char* data, std::size_t n) {
                                    text.append(data, n);
                                    return true;
                                });
    ASSERT_TRUE(r);
    const auto events = events_of(text);
    ASSERT_GE(events.size(), 2u);
    EXPECT_EQ(events.back().first, "end");
    for (std::size_t i = 0; i + 1 < events.size(); ++i) {
        const std::int64_t k = events[i].second.at("frame");
        EXPECT_EQ(unbase64(events[i].second.at("png")),
                  read_file(frames / animation::frame_name(k, 31)))
            << "played frame " << k;
    }
}

TEST_F(ServeLiveTest, PlayStreamsAnimateFramesInOrderFromTheAskedOneToTheLastThenEnds) {
    const std::uint64_t id = rendered_client();
    std::string text;
    const auto r = client().Get(("/api/play" + q(id) + "&from=3").c_str(), auth(),
                                [&](const char* data, std::size_t n) {
                                    text.append(data, n);
                                    return true;
                                });
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
    const auto events = events_of(text);
    ASSERT_GE(events.size(), 3u);
    EXPECT_EQ(events.back().first, "end");
    EXPECT_EQ(events.back().second.at("frames"), 61);
    std::int64_t last = -1;
    for (std::size_t i = 0; i + 1 < events.size(); ++i) {
        EXPECT_EQ(events[i].first, "frame");
        const std::int64_t k = events[i].second.at("frame");
        EXPECT_GT(k, last);
        last = k;
    }
    EXPECT_EQ(events.front().second.at("frame"), 3);  // the first asked is always rendered
    EXPECT_EQ(last, 60);                              // and the last
    // the pushed frames are the scrubber's (and so animate's) bytes
    for (const std::size_t i : {std::size_t{0}, events.size() - 2}) {
        const std::int64_t k = events[i].second.at("frame");
        const auto f = get("/api/frame" + q(id) + "&seq=" + std::to_string(100 + i) +
                           "&frame=" + std::to_string(k));
        ASSERT_EQ(f->status, 200);
        EXPECT_EQ(unbase64(events[i].second.at("png")), f->body) << "frame " << k;
    }
    EXPECT_EQ(get("/api/play" + q(id) + "&from=61")->status, 400);
    EXPECT_EQ(get("/api/play?client=999")->status, 404);
}

/// A socket that asked for a play stream and then reads nothing (a receive buffer of 4 KiB).
int stalled_reader(int port, const std::string& token, std::uint64_t id) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    int small = 4096;
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    const std::string request = "GET /api/play?client=" + std::to_string(id) +
                                " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nX-Phasespace-Token: " + token + "\r\n\r\n";
    EXPECT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
    return fd;
}

TEST(ServeLiveSlowReader, AReaderThatStopsReadingDropsFramesAndStallsNoOtherClient) {
    // 960 x 720 frames (tens of KiB each), 241 of them at 60 fps over 4 s: a reader that reads
    // nothing fills its socket's buffers within a few frames, then the queue drops
    ServeOptions o;
    o.port = 0;
    o.scenes = {{"big", std::string(R"([figure]
width = 960
height = 720

[sim]
schemes = ["forward-euler", "symplectic-euler"]
dt = 0.01
duration = 4

[animation]
fps = 60
)"),
                 "big.toml"}};
    o.contexts = 2;
    Server server(o);
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(120, 0);
    const httplib::Headers h = {{"X-Phasespace-Token", server.token()}};
    const auto new_client = [&] {
        const auto made = c.Post("/api/clients", h, "{}", "application/json");
        return json::parse(made->body).at("client").get<std::uint64_t>();
    };
    const std::uint64_t slow = new_client(), other = new_client();
    const json first = {{"client", slow}, {"seq", 1}};
    ASSERT_EQ(c.Post("/api/render", h, first.dump(), "application/json")->status, 200);
    const int fd = stalled_reader(server.port(), server.token(), slow);
    // the other client renders (each answered) until the slow one's stream has dropped frames
    json play;
    int renders = 0;
    for (std::uint64_t seq = 1; seq <= 400; ++seq) {
        const json body = {{"client", other},
                           {"seq", seq},
                           {"width", 160},
                           {"height", 120},
                           {"set", {{"model.k", 100 + static_cast<double>(seq)}}}};
        const auto r = c.Post("/api/render", h, body.dump(), "application/json");
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200) << r->body;
        ++renders;
        play = json::parse(c.Get(("/api/controls?client=" + std::to_string(slow)).c_str(), h)->body)
                   .at("play");
        if (!play.is_null() && play.at("dropped").get<std::uint64_t>() > 0) break;
    }
    ASSERT_FALSE(play.is_null());
    EXPECT_GT(play.at("dropped").get<std::uint64_t>(), 0u) << play.dump();
    EXPECT_LT(play.at("sent").get<std::int64_t>(), 241) << play.dump();
    EXPECT_GE(renders, 1);
    ::close(fd);
}

TEST_F(ServeLiveTest, StoppingTheServerEndsAnOpenStream) {
    const std::uint64_t id = rendered_client();
    std::string text;
    bool first = false;
    std::mutex m;
    std::condition_variable cv;
    std::thread reader([&] {
        httplib::Client c = client();
        (void)c.Get(("/api/play" + q(id)).c_str(), auth(), [&](const char* data, std::size_t n) {
            const std::lock_guard lock(m);
            text.append(data, n);
            first = true;
            cv.notify_all();
            return true;
        });
    });
    {
        std::unique_lock lock(m);
        cv.wait(lock, [&] { return first; });
    }
    server_->stop();  // returns: the stream's producer and HTTP thread are done
    reader.join();
    const auto events = events_of(text);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front().first, "frame");
}

TEST_F(ServeLiveTest, DownloadsAreTheBytesAnimateAndRenderWriteOfTheDownloadedScene) {
    const std::uint64_t id = rendered_client();
    const std::filesystem::path dir = scratch("downloads");
    const std::string scene = "'" + downloaded_scene(id, dir).string() + "'";
    const auto gif = get("/api/animation" + q(id) + "&format=gif");
    ASSERT_EQ(gif->status, 200) << gif->body;
    EXPECT_EQ(gif->get_header_value("Content-Type"), "image/gif");
    EXPECT_EQ(gif->get_header_value("Content-Disposition"), "attachment; filename=\"tiny.gif\"");
    EXPECT_EQ(gif->body,
              cli("animate " + scene + " -o '" + (dir / "a.gif").string() + "'", dir / "a.gif"));
    for (const char* format : {"pdf", "svg"}) {
        const auto v = get("/api/vector" + q(id) + "&format=" + format);
        ASSERT_EQ(v->status, 200) << v->body;
        const std::filesystem::path out = dir / (std::string("a.") + format);
        EXPECT_EQ(v->body, cli("render " + scene + " -o '" + out.string() + "'", out)) << format;
    }
    const bool ffmpeg = json::parse(get("/api/scenes")->body).at("ffmpeg");
    const auto mp4 = get("/api/animation" + q(id) + "&format=mp4");
    if (ffmpeg) {
        ASSERT_EQ(mp4->status, 200) << mp4->body;
        EXPECT_EQ(mp4->body, cli("animate " + scene + " -o '" + (dir / "a.mp4").string() + "'",
                                 dir / "a.mp4"));
    } else {
        EXPECT_EQ(mp4->status, 501);
        EXPECT_NE(mp4->body.find("ffmpeg"), std::string::npos);
    }
    EXPECT_EQ(get("/api/animation" + q(id) + "&format=webm")->status, 400);
    EXPECT_EQ(get("/api/vector" + q(id) + "&format=eps")->status, 400);
    // nothing is left in the temporary folder
    for (const auto& e :
         std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
        EXPECT_EQ(e.path().filename().string().rfind("phasespace-serve-", 0), std::string::npos);
}

TEST(ServeLiveBudgets, PlayAndTheGifAreRefusedOverTheFramesBudgetsAsAnimateRefusesThem) {
    // 100 KiB of output: enough for the still, not for 61 frames (4.72 MiB, the cost model's)
    ServeOptions o;
    o.port = 0;
    o.scenes = {{"tiny", kScene, "tiny.toml"}};
    o.overrides = {scene::budget_override("output=100K")};
    o.contexts = 1;
    Server server(o);
    httplib::Client c("127.0.0.1", server.port());
    c.set_read_timeout(60, 0);
    const httplib::Headers h = {{"X-Phasespace-Token", server.token()}};
    const auto made = c.Post("/api/clients", h, "{}", "application/json");
    const std::uint64_t id = json::parse(made->body).at("client");
    const json render = {{"client", id}, {"seq", 1}};
    ASSERT_EQ(c.Post("/api/render", h, render.dump(), "application/json")->status, 200);
    const std::string q = "?client=" + std::to_string(id);
    for (const std::string& path : {"/api/play" + q, "/api/animation" + q + "&format=gif"}) {
        const auto r = c.Get(path.c_str(), h);
        ASSERT_TRUE(r) << path;
        EXPECT_EQ(r->status, 400) << path;
        EXPECT_NE(r->body.find("over the output budget of 100 KiB"), std::string::npos) << r->body;
    }
}

TEST_F(ServeLiveTest, TheForceSelectorAndItsParametersAreSceneKeys) {
    const std::uint64_t id = rendered_client();
    const auto scenes = json::parse(get("/api/scenes")->body);
    EXPECT_EQ(scenes.at("forces"),
              json::array({"linear", "duffing", "pendulum", "van-der-pol", "morse"}));
    auto controls = [&] { return json::parse(get("/api/controls" + q(id))->body); };
    EXPECT_EQ(controls().at("controls").at("force"), "linear");
    EXPECT_TRUE(controls().at("controls").at("params").empty());
    ASSERT_EQ(post("/api/render",
                   {{"client", id},
                    {"seq", 2},
                    {"set", {{"model.force", "duffing"}, {"model.params", json::object()}}}})
                  ->status,
              200);
    json c = controls();
    EXPECT_EQ(c.at("controls").at("force"), "duffing");
    EXPECT_EQ(c.at("controls").at("params"),
              json::parse(R"([{"name": "beta", "value": 1.0, "default": 1.0}])"));
    ASSERT_EQ(post("/api/render", {{"client", id}, {"seq", 3}, {"set", {{"model.params.beta", 3}}}})
                  ->status,
              200);
    EXPECT_EQ(controls().at("controls").at("params").at(0).at("value"), 3.0);
    // the downloaded scene says it
    const scene::Scene s = scene::parse_scene(get("/api/scene" + q(id))->body, "d.toml");
    EXPECT_EQ(s.model.force, "duffing");
    ASSERT_EQ(s.model.params.size(), 1u);
    EXPECT_EQ(s.model.params[0].second, std::vector<double>{3});
    // another law: beta goes with the old one (the pendulum has no beta)
    ASSERT_EQ(post("/api/render",
                   {{"client", id},
                    {"seq", 4},
                    {"set", {{"model.force", "pendulum"}, {"model.params", json::object()}}}})
                  ->status,
              200);
    c = controls();
    EXPECT_FALSE(c.at("sets").contains("model.params.beta"));
    EXPECT_EQ(c.at("controls").at("params").size(), 2u);  // g, L
    // an unknown parameter is a JSON error naming it; the state stays
    const auto bad =
        post("/api/render", {{"client", id}, {"seq", 5}, {"set", {{"model.params.beta", 2}}}});
    EXPECT_EQ(bad->status, 400);
    EXPECT_NE(bad->body.find("beta"), std::string::npos) << bad->body;
    EXPECT_EQ(controls().at("controls").at("force"), "pendulum");
}

}  // namespace
}  // namespace phasespace::server

// The Session behind `phasespace interactive`, driven in-process: the preview is replaced by a
// rename, a change that fails leaves everything as it was, the command language's parsing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "figure/density_stream.h"
#include "figure/render.h"
#include "figure/runs.h"
#include "session/session.h"
#include "session/session_commands.h"

namespace phasespace {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

constexpr const char* kScene =
    "[figure]\nwidth = 240\nheight = 160\n"
    "[sim]\nschemes = [\"forward-euler\", \"symplectic-euler\"]\ndt = 0.02\nduration = 1\n"
    "[[panel]]\nkind = \"phase\"\nrepeat = \"scheme\"\n";

/// A session on kScene whose preview goes to a fresh folder.
class SessionTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = std::filesystem::path(PHASESPACE_BINARY_DIR) / "test-scratch" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
        std::filesystem::remove_all(dir_);
        session::SessionOptions o;
        o.preview = dir_ / "preview.png";
        session_.emplace(kScene, "scene.toml", o);
    }
    std::vector<std::string> files() const {
        std::vector<std::string> out;
        for (const auto& e : std::filesystem::directory_iterator(dir_))
            out.push_back(e.path().filename().string());
        return out;
    }
    ino_t inode() const {
        struct stat st {};
        ::stat((dir_ / "preview.png").c_str(), &st);
        return st.st_ino;
    }

    std::filesystem::path dir_;
    std::optional<session::Session> session_;
};

TEST_F(SessionTest, EveryChangeReplacesThePreviewByARenameLeavingNoOtherFile) {
    const std::string first = read_text(dir_ / "preview.png");
    ASSERT_GT(first.size(), 100u);
    EXPECT_EQ(files(), std::vector<std::string>{"preview.png"});
    ino_t before = inode();
    for (const auto& change : {std::pair<std::string, std::string>{"sim.dt", "0.05"},
                               {"model.k", "25"},
                               {"figure.theme", "dark"}}) {
        session_->set(change.first, change.second);
        // a new file renamed into place, not the old one rewritten
        const ino_t after = inode();
        EXPECT_NE(after, before) << change.first;
        before = after;
        EXPECT_EQ(files(), std::vector<std::string>{"preview.png"});
    }
    session_->step(3);
    EXPECT_NE(inode(), before);
    EXPECT_NE(read_text(dir_ / "preview.png"), first);
}

TEST_F(SessionTest, AChangeThatFailsLeavesTheSceneAndThePreviewAsTheyWere) {
    session_->set("sim.dt", "0.05");
    const scene::Scene before = session_->scene();
    const std::string preview = read_text(dir_ / "preview.png");
    const ino_t node = inode();
    EXPECT_THROW(session_->set("sim.dt", "0"), InvalidInput);
    EXPECT_THROW(session_->set("panel[0].kind", "\"bogus\""), InvalidInput);
    EXPECT_THROW(session_->set_schemes("nope"), InvalidInput);
    EXPECT_THROW(session_->step(-1), InvalidInput);
    EXPECT_THROW(session_->run(std::nan("")), InvalidInput);
    // 1e9 s at dt = 0.05: 2e10 samples, over the memory budget
    try {
        session_->run(1e9, "run 1e9");
        ADD_FAILURE() << "run 1e9 did not throw";
    } catch (const InvalidInput& e) {
        EXPECT_THAT(e.what(), HasSubstr("run 1e9: "));
        EXPECT_THAT(e.what(), HasSubstr("memory budget"));
        EXPECT_THAT(std::string(e.what()), ::testing::Not(HasSubstr("<session>")));
    }
    EXPECT_EQ(session_->scene(), before);
    EXPECT_EQ(inode(), node);
    EXPECT_EQ(read_text(dir_ / "preview.png"), preview);
    // and it goes on from there
    session_->step(2);
    EXPECT_EQ(session_->status().at(0).step, 22);
}

TEST_F(SessionTest, ResetGoesBackToTheInitialStatesKeepingTheSettings) {
    session_->set("sim.dt", "0.1");
    session_->reset();
    for (const session::RunStatus& r : session_->status()) {
        EXPECT_EQ(r.step, 0);
        EXPECT_EQ(r.t, 0);
        EXPECT_EQ(r.q, 1);
        EXPECT_EQ(r.v, 0);
        EXPECT_EQ(r.dt, 0.1);
        EXPECT_EQ(r.drift, 0);
    }
    session_->step(1);
    // forward Euler's first step from (1, 0): v = -dt k/m q = -10, q = 1
    EXPECT_EQ(session_->status().at(0).v, -10);
    EXPECT_EQ(session_->status().at(0).q, 1);
}

TEST_F(SessionTest, KeysForCompletionNameTheScenesKeys) {
    const std::vector<std::string> keys = session_->keys();
    for (const char* k : {"figure.width", "sim.dt", "sim.duration", "sim.steps", "model.k",
                          "initial.q0", "panel[0].kind", "panel[0].overlays"}) {
        EXPECT_THAT(keys, Contains(std::string(k)));
    }
}

TEST(SessionDensity, AStreamedSceneHasTheRecordedRunsFigureAndStatusAtEveryClock) {
    // a scene whose runs only a density panel reads: the session streams it (no trajectory),
    // its preview and `show` are those of the recorded runs, at every clock it is moved to
    constexpr const char* scene =
        "[figure]\nwidth = 420\nheight = 300\n"
        "[initial]\nkind = \"disk\"\nn = 500\nq0 = 1\nv0 = 0\nradius = 0.3\n"
        "[model]\nk = 4\n"
        "[sim]\nschemes = [\"forward-euler\"]\ndt = 0.05\nduration = 0.5\n"
        "[[panel]]\nkind = \"phase\"\ndraw = \"density\"\nx_limits = [-1.6, 1.6]\n"
        "y_limits = [-3.2, 3.2]\nequal_aspect = false\n";
    const auto dir = std::filesystem::path(PHASESPACE_BINARY_DIR) / "test-scratch" / "density";
    std::filesystem::remove_all(dir);
    session::SessionOptions o;
    o.preview = dir / "preview.png";
    session::Session s(scene, "density.toml", o);
    ASSERT_TRUE(figure::density_streams(s.scene()));
    figure::SceneRenderer recorder(render::Backend::auto_);
    for (int k = 0; k < 3; ++k) {
        if (k == 1) s.step(7);
        if (k == 2) s.reset();
        const std::vector<sim::BatchRun> runs = figure::simulate_scene(s.scene());
        EXPECT_TRUE(s.image() == recorder.render(s.scene(), runs)) << k;
        const session::RunStatus st = s.status().at(0);
        EXPECT_EQ(st.q, runs[0].final_state.q[0]) << k;
        EXPECT_EQ(st.v, runs[0].final_state.v[0]) << k;
        const double q0 = runs[0].trajectory.q(0, 0), v0 = runs[0].trajectory.v(0, 0);
        EXPECT_DOUBLE_EQ(st.energy0, 0.5 * v0 * v0 + 0.5 * 4 * q0 * q0) << k;
        EXPECT_EQ(st.springs, 500u);
    }
}

TEST(SessionCommands, LinesSplitIntoNameAndArguments) {
    session::Command c = session::parse_command("  set   sim.dt   0.05 \r");
    EXPECT_EQ(c.name, "set");
    EXPECT_EQ(c.args, "sim.dt   0.05");
    EXPECT_EQ(session::parse_command("# note").name, "");
    EXPECT_EQ(session::parse_command("   ").name, "");
    c = session::parse_command("render");
    EXPECT_EQ(c.name, "render");
    EXPECT_EQ(c.args, "");
}

TEST(SessionCommands, JsonRequestsBecomeTheSameCommandsAsLines) {
    session::Command c =
        session::parse_json_command(R"({"cmd":"set","key":"sim.dt","value":0.05})");
    EXPECT_EQ(c.text(), "set sim.dt 0.05");
    c = session::parse_json_command(R"({"cmd":"set","key":"sim.dt","value":[0.01, 0.1]})");
    EXPECT_EQ(c.text(), "set sim.dt [0.01, 0.1]");
    c = session::parse_json_command(R"({"cmd":"set","key":"figure.title","value":"a \"b\""})");
    EXPECT_EQ(c.text(), "set figure.title \"a \\\"b\\\"\"");
    c = session::parse_json_command(R"({"cmd":"set","key":"sim","value":{"steps":5}})");
    EXPECT_EQ(c.text(), "set sim {\"steps\" = 5}");
    c = session::parse_json_command(R"({"cmd":"scheme","names":["rk4","heun"],"id":"a"})");
    EXPECT_EQ(c.text(), "scheme rk4,heun");
    EXPECT_EQ(c.id, "\"a\"");
    EXPECT_EQ(session::parse_json_command(R"({"cmd":"step","n":12})").text(), "step 12");
    EXPECT_EQ(session::parse_json_command(R"({"cmd":"run","t":0.25})").text(), "run 0.25");
    EXPECT_EQ(session::parse_json_command(R"({"cmd":"render"})").text(), "render");
    EXPECT_THROW(session::parse_json_command(R"({"cmd":"step","n":1.5})"), InvalidInput);
    EXPECT_THROW(session::parse_json_command(R"({"cmd":"set","key":"sim.dt"})"), InvalidInput);
    EXPECT_THROW(session::parse_json_command(R"({"cmd":"fly"})"), InvalidInput);
    EXPECT_THROW(session::parse_json_command(R"({"step":1})"), InvalidInput);
    EXPECT_THROW(session::parse_json_command("{"), InvalidInput);
}

}  // namespace
}  // namespace phasespace

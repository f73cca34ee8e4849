// `phasespace interactive` driven by piped scripts, plain and --json: every command's effect
// checked against values computed here from the notes' update equations, errors and
// continuation, the exit code at the end of input, and save -> render byte identity.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_test.h"

extern char** environ;

namespace phasespace {
namespace {

using nlohmann::json;
using test::CommandResult;
using test::read_text;
using test::run_shell;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kFiveSchemes =
    std::string(PHASESPACE_SOURCE_DIR) + "/assets/scenes/five-schemes.toml";

/// Runs `phasespace interactive ARGS` in `dir` (so output/ is the folder's) with `input` on
/// stdin (a file, not a terminal).
CommandResult interact(const std::filesystem::path& dir, const std::string& args,
                       const std::string& input) {
    std::ofstream(dir / "in.txt", std::ios::binary) << input;
    return run_shell(
        "cd '" + dir.string() + "' && '" + PHASESPACE_EXE + "' interactive " + args + " <in.txt",
        dir);
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

std::vector<json> replies(const std::string& out) {
    std::vector<json> r;
    for (const std::string& line : lines_of(out)) r.push_back(json::parse(line));
    return r;
}

// The notes' update equations, Y = (v, q), for m q'' = -k q.
struct State {
    double q, v;
};
struct Spring {
    double m = 1, k = 100;
    std::pair<double, double> f(double q, double v) const { return {-k / m * q, v}; }  // dv, dq
};

State forward_euler(State y, double dt, Spring s) {
    return {y.q + dt * y.v, y.v - dt * s.k / s.m * y.q};
}
State symplectic_euler(State y, double dt, Spring s) {
    const double v = y.v - dt * s.k / s.m * y.q;
    return {y.q + dt * v, v};
}
State backward_euler(State y, double dt, Spring s) {
    const double v = (y.v - dt * s.k / s.m * y.q) / (1 + dt * dt * s.k / s.m);
    return {y.q + dt * v, v};
}
State heun(State y, double dt, Spring s) {
    const auto [a1, b1] = s.f(y.q, y.v);
    const auto [a2, b2] = s.f(y.q + dt * b1, y.v + dt * a1);
    return {y.q + dt / 2 * (b1 + b2), y.v + dt / 2 * (a1 + a2)};
}
State rk4(State y, double dt, Spring s) {
    const auto [a1, b1] = s.f(y.q, y.v);
    const auto [a2, b2] = s.f(y.q + dt / 2 * b1, y.v + dt / 2 * a1);
    const auto [a3, b3] = s.f(y.q + dt / 2 * b2, y.v + dt / 2 * a2);
    const auto [a4, b4] = s.f(y.q + dt * b3, y.v + dt * a3);
    return {y.q + dt / 6 * (b1 + 2 * b2 + 2 * b3 + b4), y.v + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)};
}

struct Expected {
    std::string scheme;
    State y;
    double det, radius;
    std::string verdict;
};

/// The five schemes after `n` steps of `dt` from (q, v) = (1, 0), with det M and the spectral
/// radius in closed form: explicit RK schemes have M = R(dt A), so det M = |R(i w dt)|^2 and
/// the radius |R(i w dt)|; backward Euler's eigenvalues are 1 / (1 -+ i w dt); symplectic
/// Euler's lie on the unit circle for w dt < 2.
std::vector<Expected> expected_after(int n, double dt) {
    const Spring s;
    const double z = dt * dt * s.k / s.m;  // (w dt)^2
    const double rk4_re = 1 - z / 2 + z * z / 24, rk4_im = std::sqrt(z) * (1 - z / 6);
    const double rk4_det = rk4_re * rk4_re + rk4_im * rk4_im;
    std::vector<Expected> out = {
        {"forward-euler", {1, 0}, 1 + z, std::sqrt(1 + z), "spirals out"},
        {"heun", {1, 0}, 1 + z * z / 4, std::sqrt(1 + z * z / 4), "spirals out"},
        {"rk4", {1, 0}, rk4_det, std::sqrt(rk4_det), "spirals in"},
        {"backward-euler", {1, 0}, 1 / (1 + z), 1 / std::sqrt(1 + z), "spirals in"},
        {"symplectic-euler", {1, 0}, 1, 1, "closed"},
    };
    for (int i = 0; i < n; ++i) {
        out[0].y = forward_euler(out[0].y, dt, s);
        out[1].y = heun(out[1].y, dt, s);
        out[2].y = rk4(out[2].y, dt, s);
        out[3].y = backward_euler(out[3].y, dt, s);
        out[4].y = symplectic_euler(out[4].y, dt, s);
    }
    return out;
}

double energy(State y) { return 0.5 * y.v * y.v + 0.5 * 100 * y.q * y.q; }

void expect_close(double actual, double expected, const std::string& what) {
    EXPECT_NEAR(actual, expected, 1e-12 * std::max(1.0, std::abs(expected))) << what;
}

TEST(InteractiveCli, JsonShowAfterStepsMatchesTheNotesUpdateEquations) {
    const auto dir = test::scratch_dir("interactive-json-steps");
    const CommandResult r = interact(dir, "--json --width 320 --height 200 '" + kFiveSchemes + "'",
                                     "{\"cmd\":\"reset\"}\n"
                                     "{\"cmd\":\"set\",\"key\":\"sim.dt\",\"value\":0.1}\n"
                                     "{\"cmd\":\"step\",\"n\":10}\n"
                                     "{\"cmd\":\"show\",\"id\":7}\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::vector<json> rs = replies(r.out);
    ASSERT_EQ(rs.size(), 4u) << r.out;
    for (const json& x : rs) EXPECT_TRUE(x.at("ok").get<bool>()) << x.dump();
    EXPECT_EQ(rs[0].at("preview"), "output/preview.png");
    EXPECT_EQ(rs[0].at("runs").at(0).at("step"), 0);
    EXPECT_EQ(rs[3].at("id"), 7);
    EXPECT_EQ(rs[3].at("cmd"), "show");
    const json& runs = rs[3].at("runs");
    const std::vector<Expected> want = expected_after(10, 0.1);
    ASSERT_EQ(runs.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        const json& run = runs[i];
        const Expected& w = want[i];
        SCOPED_TRACE(w.scheme);
        EXPECT_EQ(run.at("scheme"), w.scheme);
        EXPECT_EQ(run.at("dt").get<double>(), 0.1);
        EXPECT_EQ(run.at("step"), 10);
        EXPECT_EQ(run.at("t").get<double>(), 1.0);
        expect_close(run.at("q"), w.y.q, "q");
        expect_close(run.at("v"), w.y.v, "v");
        expect_close(run.at("energy"), energy(w.y), "energy");
        expect_close(run.at("energy0"), 50, "energy0");
        expect_close(run.at("drift"), energy(w.y) / 50 - 1, "drift");
        expect_close(run.at("det"), w.det, "det M");
        expect_close(run.at("spectral_radius"), w.radius, "spectral radius");
        EXPECT_EQ(run.at("verdict"), w.verdict);
        EXPECT_EQ(run.at("springs"), 1);
    }
}

TEST(InteractiveCli, PlainShowTableHoldsTheSameValuesAndRunAddsSimulatedTime) {
    const auto dir = test::scratch_dir("interactive-plain-show");
    const CommandResult r = interact(dir, "--no-preview '" + kFiveSchemes + "'",
                                     "reset\nset sim.dt 0.05\nstep 4\nrun 0.3\nshow\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::vector<std::string> out = lines_of(r.out);
    // reset, set, step, run: one line each saying where the clock is; then the table
    ASSERT_EQ(out.size(), 4u + 1 + 5) << r.out;
    EXPECT_EQ(out[0], "t = 0 s (0 steps at dt = 0.01)");
    EXPECT_EQ(out[1], "t = 0 s (0 steps at dt = 0.05)");
    EXPECT_EQ(out[2], "t = 0.2 s (4 steps at dt = 0.05)");
    EXPECT_EQ(out[3], "t = 0.5 s (10 steps at dt = 0.05)");
    EXPECT_THAT(out[4], StartsWith("scheme"));
    const std::vector<Expected> want = expected_after(10, 0.05);
    for (std::size_t i = 0; i < want.size(); ++i) {
        std::istringstream row(out[5 + i]);
        std::string scheme, verdict;
        double dt, t, q, v, e, drift, det, radius;
        long step;
        row >> scheme >> dt >> step >> t >> q >> v >> e >> drift >> det >> radius;
        std::getline(row >> std::ws, verdict);
        SCOPED_TRACE(want[i].scheme);
        EXPECT_EQ(scheme, want[i].scheme);
        EXPECT_EQ(dt, 0.05);
        EXPECT_EQ(step, 10);
        EXPECT_DOUBLE_EQ(t, 0.5);
        expect_close(q, want[i].y.q, "q");
        expect_close(v, want[i].y.v, "v");
        expect_close(det, want[i].det, "det M");
        expect_close(radius, want[i].radius, "spectral radius");
        EXPECT_EQ(verdict, want[i].verdict);
    }
}

TEST(InteractiveCli, BadCommandsPrintOneErrorLineEachAndTheSessionGoesOn) {
    const auto dir = test::scratch_dir("interactive-errors");
    const CommandResult r =
        interact(dir, "--no-preview '" + kFiveSchemes + "'",
                 "set sim.dt -1\nfly away\nstep two\nrun -1\nset figure.nope 3\n"
                 "scheme nope\nhelp nope\nset sim.dt 0.02\nshow\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<std::string> err = lines_of(r.err);
    ASSERT_EQ(err.size(), 7u) << r.err;
    for (const std::string& line : err) EXPECT_THAT(line, StartsWith("phasespace: error: "));
    // the value errors are the scene parser's, as `render --set` prints them
    const CommandResult render =
        test::run_phasespace("render '" + kFiveSchemes + "' --set sim.dt=-1 -o /dev/null");
    EXPECT_EQ(render.exit_code, 2);
    const std::string render_what = render.err.substr(render.err.find("--set sim.dt=-1") +
                                                      std::string("--set sim.dt=-1").size());
    EXPECT_EQ(err[0] + "\n", "phasespace: error: set sim.dt -1" + render_what);
    EXPECT_EQ(err[0], "phasespace: error: set sim.dt -1: sim.dt: must be > 0, got -1");
    EXPECT_THAT(err[1], StartsWith("phasespace: error: fly away: unknown command 'fly'"));
    EXPECT_THAT(err[2], HasSubstr("step two: expected a whole number of steps"));
    EXPECT_THAT(err[3], HasSubstr("run -1: expected a simulated time"));
    EXPECT_THAT(err[4],
                StartsWith("phasespace: error: set figure.nope 3: figure.nope: unknown key"));
    EXPECT_THAT(err[5], StartsWith("phasespace: error: scheme nope: "));
    EXPECT_THAT(err[5], HasSubstr("nope"));
    EXPECT_THAT(err[6], StartsWith("phasespace: error: help nope: unknown command"));
    // the good commands after the errors took effect: dt 0.02 for the scene's 3 s
    const std::vector<std::string> out = lines_of(r.out);
    ASSERT_EQ(out.size(), 1u + 1 + 5) << r.out;
    EXPECT_EQ(out[0], "t = 3 s (150 steps at dt = 0.02)");
    EXPECT_THAT(out[2], StartsWith("forward-euler     0.02  150   3"));
}

TEST(InteractiveCli, JsonErrorsAreRepliesWithOkFalseAndTheSessionGoesOn) {
    const auto dir = test::scratch_dir("interactive-json-errors");
    const CommandResult r = interact(dir, "--json --no-preview '" + kFiveSchemes + "'",
                                     "{\"cmd\":\"set\",\"key\":\"sim.dt\",\"value\":\"fast\"}\n"
                                     "not json\n"
                                     "{\"cmd\":\"step\",\"n\":2,\"speed\":3}\n"
                                     "[1]\n"
                                     "\n"
                                     "{\"cmd\":\"step\",\"n\":2}\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::vector<json> rs = replies(r.out);
    ASSERT_EQ(rs.size(), 5u) << r.out;  // the blank line is not a request
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_FALSE(rs[i].at("ok").get<bool>()) << rs[i].dump();
        EXPECT_TRUE(rs[i].at("error").is_string());
        EXPECT_EQ(rs[i].at("runs").size(), 5u);  // the show data, unchanged
        EXPECT_EQ(rs[i].at("runs").at(0).at("step"), 300);
    }
    EXPECT_EQ(rs[0].at("error"),
              "set sim.dt \"fast\": sim.dt: expected a number or an array of numbers, got a "
              "string");
    EXPECT_THAT(rs[1].at("error").get<std::string>(), StartsWith("invalid JSON: "));
    EXPECT_TRUE(rs[1].at("cmd").is_null());
    EXPECT_EQ(rs[2].at("error"), "step: unknown field \"speed\" (fields: n)");
    EXPECT_TRUE(rs[4].at("ok").get<bool>());
    EXPECT_FALSE(rs[4].contains("error"));
    EXPECT_EQ(rs[4].at("runs").at(0).at("step"), 302);
}

TEST(InteractiveCli, AnErrorQuotingAHugeCommandIsOneBoundedLineInBothForms) {
    const auto dir = test::scratch_dir("interactive-huge");
    const std::string huge(std::size_t{1} << 20, 'x');
    const CommandResult plain = interact(dir, "--no-preview '" + kFiveSchemes + "'",
                                         "fly " + huge + "\nscheme " + huge + "\nshow\n");
    ASSERT_EQ(plain.exit_code, 0) << plain.err.size();
    const std::vector<std::string> err = lines_of(plain.err);
    ASSERT_EQ(err.size(), 2u) << plain.err.size();
    for (const std::string& line : err) {
        EXPECT_THAT(line, StartsWith("phasespace: error: "));
        EXPECT_THAT(line, HasSubstr("... (10485"));
        EXPECT_LT(line.size(), 4200u);
    }
    EXPECT_EQ(lines_of(plain.out).size(), 6u);  // show still answers: t, the header, 5 runs
    const CommandResult js =
        interact(dir, "--json --no-preview '" + kFiveSchemes + "'",
                 "{\"cmd\":\"" + huge + "\"}\n{\"cmd\":\"scheme\",\"names\":\"" + huge + "\"}\n");
    ASSERT_EQ(js.exit_code, 0) << js.err.size();
    const std::vector<json> rs = replies(js.out);
    ASSERT_EQ(rs.size(), 2u);
    for (const json& r : rs) {
        EXPECT_FALSE(r.at("ok").get<bool>());
        EXPECT_THAT(r.at("error").get<std::string>(), HasSubstr("... (10485"));
        EXPECT_LT(r.at("error").get<std::string>().size(), 4200u);
    }
}

TEST(InteractiveCli, EndOfInputAndQuitEndTheSessionWithExitCodeZero) {
    const auto dir = test::scratch_dir("interactive-quit");
    CommandResult r = interact(dir, "--no-preview '" + kFiveSchemes + "'", "");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "");  // piped: no prompt, no banner
    EXPECT_EQ(r.err, "");
    r = interact(dir, "--no-preview '" + kFiveSchemes + "'", "quit\nset sim.dt -1\nshow\n");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");  // nothing after quit was read
    r = interact(dir, "--no-preview '" + kFiveSchemes + "'", "# a comment\n\nexit");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.out + r.err, "");
}

TEST(InteractiveCli, ABadSceneOrOverrideFailsBeforeTheSessionStarts) {
    const auto dir = test::scratch_dir("interactive-bad-scene");
    std::ofstream(dir / "bad.toml") << "[sim]\ndt = -1\n";
    CommandResult r = interact(dir, "bad.toml", "show\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("bad.toml:2:6: sim.dt: must be > 0, got -1"));
    EXPECT_EQ(r.out, "");
    r = interact(dir, "--set sim.steps=-3 '" + kFiveSchemes + "'", "show\n");
    EXPECT_EQ(r.exit_code, 2);
    // a figure flag is named as typed, as render names it
    r = interact(dir, "--width 100000 '" + kFiveSchemes + "'", "show\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "phasespace: error: --width: figure.width: must be between 16 and 16384 px, got "
              "100000\n");
    EXPECT_FALSE(std::filesystem::exists(dir / "output"));
}

TEST(InteractiveCli, SetDtKeepsTheSimulatedTimeOrTheStepCountAsTheSceneGivesIt) {
    const auto dir = test::scratch_dir("interactive-clock");
    // five-schemes gives sim.duration = 3: the time stays, the steps follow dt
    CommandResult r = interact(dir, "--no-preview '" + kFiveSchemes + "'",
                               "set sim.dt 0.05\nset sim.duration 1\nrun 0.5\nset sim.dt [0.1, "
                               "0.25]\nrun 1\nstep 1\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> out = lines_of(r.out);
    ASSERT_EQ(out.size(), 5u) << r.out;
    EXPECT_EQ(out[0], "t = 3 s (60 steps at dt = 0.05)");
    EXPECT_EQ(out[1], "t = 1 s (20 steps at dt = 0.05)");
    EXPECT_EQ(out[2], "t = 1.5 s (30 steps at dt = 0.05)");
    EXPECT_EQ(out[3], "t = 1.5 s (15 steps at dt = 0.1); t = 1.5 s (6 steps at dt = 0.25)");
    EXPECT_EQ(out[4], "t = 2.5 s (25 steps at dt = 0.1); t = 2.5 s (10 steps at dt = 0.25)");
    EXPECT_THAT(r.err, HasSubstr("step 1: sim.dt has 2 values (0.1, 0.25)"));
    // a scene that counts sim.steps keeps the step count
    std::ofstream(dir / "steps.toml") << "[figure]\nwidth = 200\nheight = 150\n"
                                         "[sim]\nschemes = [\"rk4\"]\ndt = 0.01\nsteps = 100\n";
    r = interact(dir, "--no-preview steps.toml", "set sim.dt 0.02\nstep 5\nrun 0.1\nreset\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    out = lines_of(r.out);
    ASSERT_EQ(out.size(), 4u) << r.out;
    EXPECT_EQ(out[0], "t = 2 s (100 steps at dt = 0.02)");
    EXPECT_EQ(out[1], "t = 2.1 s (105 steps at dt = 0.02)");
    EXPECT_EQ(out[2], "t = 2.2 s (110 steps at dt = 0.02)");
    EXPECT_EQ(out[3], "t = 0 s (0 steps at dt = 0.02)");
}

TEST(InteractiveCli, SavedSceneRendersTheSamePngAsThePreview) {
    const auto dir = test::scratch_dir("interactive-save");
    const CommandResult r =
        interact(dir, "--width 480 --height 300 '" + kFiveSchemes + "'",
                 "render start.png\nset sim.dt 0.03\nrun 0.5\nscheme forward-euler,rk4\n"
                 "set figure.theme dark\nsave saved.toml\nrender\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    // the first preview is the scene as `render` draws it
    CommandResult render =
        test::run_phasespace("render '" + kFiveSchemes + "' --width 480 --height 300 -o '" +
                             (dir / "file.png").string() + "'");
    ASSERT_EQ(render.exit_code, 0) << render.err;
    EXPECT_EQ(read_text(dir / "start.png"), read_text(dir / "file.png"));
    // the saved scene renders the last preview, byte for byte
    render = test::run_phasespace("render '" + (dir / "saved.toml").string() + "' -o '" +
                                  (dir / "saved.png").string() + "'");
    ASSERT_EQ(render.exit_code, 0) << render.err;
    const std::string preview = read_text(dir / "output/preview.png");
    ASSERT_GT(preview.size(), 1000u);
    EXPECT_EQ(read_text(dir / "saved.png"), preview);
    EXPECT_NE(preview, read_text(dir / "file.png"));
    // `render` with no path writes the scene's output name into output/
    EXPECT_EQ(read_text(dir / "output/five-schemes.png"), preview);
    EXPECT_THAT(r.out, HasSubstr("wrote output/five-schemes.png"));
    const std::string saved = read_text(dir / "saved.toml");
    EXPECT_THAT(saved, HasSubstr("schemes = [\"forward-euler\", \"rk4\"]"));
    EXPECT_THAT(saved, HasSubstr("duration = 3.5"));
    // only the preview and the rendered figure in output/: no temporary files
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir / "output"))
        files.push_back(e.path().filename().string());
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files, (std::vector<std::string>{"five-schemes.png", "preview.png"}));
}

TEST(InteractiveCli, AnimateWritesTheRunsFromZeroToNow) {
    const auto dir = test::scratch_dir("interactive-animate");
    const CommandResult r = interact(dir, "--json --width 200 --height 120 '" + kFiveSchemes + "'",
                                     "{\"cmd\":\"reset\"}\n{\"cmd\":\"run\",\"t\":0.1}\n"
                                     "{\"cmd\":\"animate\",\"path\":\"a.gif\"}\n"
                                     "{\"cmd\":\"animate\",\"path\":\"frames\"}\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<json> rs = replies(r.out);
    ASSERT_EQ(rs.size(), 4u) << r.out;
    // t = 0.1 s at the default 30 fps: frames at 0, 1/30, 2/30 and 0.1 s
    EXPECT_EQ(rs[2].at("frames"), 4) << rs[2].dump();
    EXPECT_EQ(rs[2].at("path"), "a.gif");
    EXPECT_EQ(read_text(dir / "a.gif").substr(0, 6), "GIF89a");
    EXPECT_EQ(rs[3].at("frames"), 4);
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir / "frames"))
        files.push_back(e.path().filename().string());
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files, (std::vector<std::string>{"frame_00001.png", "frame_00002.png",
                                               "frame_00003.png", "frame_00004.png"}));
}

TEST(InteractiveCli, HelpListsEveryCommandAndExplainsOne) {
    const auto dir = test::scratch_dir("interactive-help");
    const CommandResult r =
        interact(dir, "--no-preview '" + kFiveSchemes + "'", "help\nhelp set\n");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* c : {"set KEY VALUE", "scheme NAME", "step [N]", "run T", "reset", "render",
                          "animate PATH", "show", "save PATH", "help", "quit"}) {
        EXPECT_THAT(r.out, HasSubstr(std::string("\n  ") + c)) << c;
    }
    EXPECT_THAT(r.out, HasSubstr("set KEY VALUE: set a scene key"));
    EXPECT_THAT(r.out, HasSubstr("set sim.dt keeps the simulated time"));
}

TEST(InteractiveCli, SigtermEndsAPipedSessionAfterTheCommandWithExitCode143) {
    const auto dir = test::scratch_dir("interactive-sigterm");
    int in[2], out[2];
    ASSERT_EQ(::pipe(in), 0);
    ASSERT_EQ(::pipe(out), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in[0], 0);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_addclose(&actions, in[1]);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    const std::string exe = PHASESPACE_EXE, preview = (dir / "p.png").string();
    const char* argv[] = {exe.c_str(), "interactive", "--json",   "--preview", preview.c_str(),
                          "--width",   "200",         "--height", "120",       nullptr};
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &actions, nullptr, const_cast<char**>(argv), environ),
              0);
    posix_spawn_file_actions_destroy(&actions);
    ::close(in[0]);
    ::close(out[1]);
    // the reply to a request says that the session is up and waiting for the next line
    const std::string request = "{\"cmd\":\"step\"}\n";
    ASSERT_EQ(::write(in[1], request.data(), request.size()), static_cast<ssize_t>(request.size()));
    std::string reply;
    char ch = 0;
    while (::read(out[0], &ch, 1) == 1 && ch != '\n') reply += ch;
    EXPECT_EQ(json::parse(reply).at("ok"), true) << reply;
    ::kill(pid, SIGTERM);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ::close(in[1]);
    ::close(out[0]);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 143);
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        files.push_back(e.path().filename().string());
    EXPECT_EQ(files, std::vector<std::string>{"p.png"});
}

}  // namespace
}  // namespace phasespace

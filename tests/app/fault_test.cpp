// Faults around the commands: folders that cannot be written, a full disk, font and shader
// overrides that are missing or broken, ffmpeg dying mid-stream, SIGINT/SIGTERM mid-render.
// Each must give a clear one-line error, its documented exit code and no file under a final
// name that is not complete.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cstdio>

#include <fstream>

#include "fault_util.h"

namespace phasespace {
namespace {

using test::read_text;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::filesystem::path kSource = PHASESPACE_SOURCE_DIR;

/// A small scene file `name` in `dir`.
std::filesystem::path small_scene(const std::filesystem::path& dir,
                                  const std::string& name = "orbit.toml",
                                  const std::string& extra = "") {
    std::ofstream(dir / name) << "[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = "
                                 "[\"forward-euler\"]\ndt = 0.02\nsteps = 200\n"
                              << extra;
    return dir / name;
}

/// A scene that animates 40 frames.
std::filesystem::path small_animation(const std::filesystem::path& dir) {
    return small_scene(dir, "anim.toml", "[animation]\nfps = 10\nframes = 40\n");
}

/// Asserts a run failed with `code` and one "phasespace: " line containing `what`.
void expect_error(const test::Outcome& r, int code, const std::string& what) {
    EXPECT_FALSE(r.signalled) << "signal " << r.signal;
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("phasespace: "));
    EXPECT_THAT(r.err, HasSubstr(what));
}

// ------------------------------------------------------------------------------------------
// Folders that cannot be written

TEST(Faults, AFileWhereTheOutputFolderShouldBeIsAWriteError) {
    const auto dir = test::scratch_dir("fault-file-in-the-way");
    small_scene(dir);
    std::ofstream(dir / "blocker") << "not a folder";
    const auto r =
        test::run_to_end({"render", "orbit.toml", "-o", "blocker/figures"}, dir, dir / "logs");
    expect_error(r, 4, "cannot write 'blocker/figures/orbit.png': cannot create folder");
    EXPECT_EQ(read_text(dir / "blocker"), "not a folder");
}

TEST(Faults, AReadOnlyOutputFolderIsAWriteErrorAndLeavesNothing) {
    if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only folders";
    const auto dir = test::scratch_dir("fault-read-only");
    small_scene(dir);
    std::filesystem::create_directories(dir / "locked");
    ::chmod((dir / "locked").c_str(), 0555);
    const auto r = test::run_to_end({"render", "orbit.toml", "-o", "locked"}, dir, dir / "logs");
    ::chmod((dir / "locked").c_str(), 0755);
    expect_error(r, 4, "cannot write 'locked/orbit.png': create temporary file: Permission denied");
    EXPECT_TRUE(test::all_files(dir / "locked").empty());
}

TEST(Faults, AFolderOnAFileSystemThatRefusesFilesIsAWriteError) {
    // /proc refuses new files even for root
    const auto dir = test::scratch_dir("fault-proc");
    small_scene(dir);
    const auto r =
        test::run_to_end({"render", "orbit.toml", "-o", "/proc/phasespace-out"}, dir, dir / "logs");
    expect_error(r, 4, "cannot write '/proc/phasespace-out/orbit.png'");
}

// ------------------------------------------------------------------------------------------
// A full disk

TEST(Faults, RenderToAFullDiskIsAWriteError) {
    const auto dir = test::scratch_dir("fault-full-render");
    small_scene(dir);
    const auto r = test::run_to_end({"render", "orbit.toml", "-o", "/dev/full"}, dir, dir / "logs");
    expect_error(r, 4, "cannot write '/dev/full': write: No space left on device");
}

TEST(Faults, RenderToStandardOutputWritesThePngThereAndNothingElse) {
    const auto dir = test::scratch_dir("fault-render-stdout");
    small_scene(dir);
    auto r = test::run_to_end({"render", "orbit.toml", "-o", "file.png"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // stdout is a regular file here (logs/stdout): written in place, /dev/stdout not replaced
    r = test::run_to_end({"render", "orbit.toml", "-o", "/dev/stdout"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, read_text(dir / "file.png"));
    EXPECT_TRUE(std::filesystem::is_symlink("/dev/stdout") ||
                !std::filesystem::is_regular_file("/dev/stdout"));
}

TEST(Faults, AnimateToAFullDiskIsAWriteErrorForAGifAndForFrames) {
    const auto dir = test::scratch_dir("fault-full-animate");
    small_animation(dir);
    auto r = test::run_to_end({"animate", "anim.toml", "--format", "gif", "-o", "/dev/full"}, dir,
                              dir / "logs");
    expect_error(r, 4, "'/dev/full'");
    EXPECT_THAT(r.err, HasSubstr("No space left on device"));

    // the third frame's file is the full disk: frames 1 and 2 are whole; frames after it that
    // other encoding workers finished meanwhile (at most a few) are whole too; nothing partial
    std::filesystem::create_directories(dir / "frames");
    std::filesystem::create_symlink("/dev/full", dir / "frames" / "frame_00003.png");
    r = test::run_to_end({"animate", "anim.toml", "--format", "frames", "-o", "frames"}, dir,
                         dir / "logs");
    expect_error(r, 4, "cannot write 'frames/frame_00003.png': write: No space left on device");
    const std::vector<std::string> files = test::all_files(dir / "frames");
    ASSERT_GE(files.size(), 3u);
    EXPECT_LE(files.size(), 3u + 4u);  // at most one more frame per worker
    for (std::size_t i = 0; i < files.size(); ++i) {
        char want[32];
        std::snprintf(want, sizeof want, "frame_%05zu.png", i + 1);
        EXPECT_EQ(files[i], want);  // no temporary file
        if (i != 2) {
            EXPECT_EQ(read_text(dir / "frames" / files[i]).substr(1, 3), "PNG");
        }
    }
    EXPECT_TRUE(std::filesystem::is_symlink(dir / "frames" / "frame_00003.png"));
}

TEST(Faults, CompareDiffToAFullDiskIsAWriteErrorNotADifference) {
    const auto dir = test::scratch_dir("fault-full-compare");
    const std::string good = (kSource / "tests/data/bad/png/good.png").string();
    const auto r =
        test::run_to_end({"compare", good, good, "--diff", "/dev/full"}, dir, dir / "logs");
    expect_error(r, 4, "cannot write '/dev/full': write: No space left on device");
    EXPECT_EQ(r.out, "");  // no verdict: the comparison did not finish
}

// ------------------------------------------------------------------------------------------
// Font and shader overrides

TEST(Faults, AMissingOrUnusableFontIsAnUnreadableInput) {
    const auto dir = test::scratch_dir("fault-font");
    small_scene(dir);
    auto r = test::run_to_end({"render", "orbit.toml", "-o", "out", "--font", "no-such.ttf"}, dir,
                              dir / "logs");
    expect_error(r, 3, "cannot load font 'no-such.ttf': no such file");
    r = test::run_to_end({"render", "orbit.toml", "-o", "out", "--font", "orbit.toml"}, dir,
                         dir / "logs");
    expect_error(r, 3, "cannot load font 'orbit.toml'");
    EXPECT_TRUE(test::all_files(dir / "out").empty());
}

TEST(Faults, AnOverrideFontIsUsedAndChangesTheText) {
    const auto dir = test::scratch_dir("fault-font-used");
    small_scene(dir);
    const auto font = kSource / "assets/fonts/DejaVuSans.ttf";
    if (!std::filesystem::exists(font)) GTEST_SKIP() << font << " not in the tree";
    auto r = test::run_to_end({"render", "orbit.toml", "-o", "embedded.png"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_to_end({"render", "orbit.toml", "-o", "same.png", "--font", font.string()}, dir,
                         dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // the embedded font is this file: the same pixels
    EXPECT_EQ(read_text(dir / "same.png"), read_text(dir / "embedded.png"));
    const std::filesystem::path bold = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
    if (!std::filesystem::exists(bold)) GTEST_SKIP() << bold << " missing (fonts-dejavu-core)";
    r = test::run_to_end({"render", "orbit.toml", "-o", "bold.png", "--font", bold.string()}, dir,
                         dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(read_text(dir / "bold.png"), read_text(dir / "embedded.png"));
    EXPECT_EQ(read_text(dir / "bold.png").size() > 0, true);
}

TEST(Faults, AMissingOrBrokenShaderOverrideIsReportedByFile) {
    const auto dir = test::scratch_dir("fault-shaders");
    small_scene(dir);
    auto r = test::run_to_end({"render", "orbit.toml", "-o", "out", "--shader-dir", "nowhere"}, dir,
                              dir / "logs");
    expect_error(r, 3, "--shader-dir nowhere: no such folder");

    std::filesystem::create_directories(dir / "partial");
    r = test::run_to_end({"render", "orbit.toml", "-o", "out", "--shader-dir", "partial"}, dir,
                         dir / "logs");
    expect_error(r, 3, "partial/");
    EXPECT_THAT(r.err, HasSubstr(": cannot read the shader file (No such file or directory)"));

    std::filesystem::copy(kSource / "shaders", dir / "broken");
    std::ofstream(dir / "broken" / "polyline.frag", std::ios::app) << "\nthis is not GLSL\n";
    r = test::run_to_end({"render", "orbit.toml", "-o", "out", "--shader-dir", "broken"}, dir,
                         dir / "logs");
    expect_error(r, 5, "broken/polyline.frag: GLSL compile error");

    r = test::run_to_end({"render", "orbit.toml", "-o", "out"}, dir, dir / "logs",
                         {"PHASESPACE_SHADER_DIR=" + (dir / "nowhere").string()});
    expect_error(r, 3, "$PHASESPACE_SHADER_DIR " + (dir / "nowhere").string() + ": no such folder");
    EXPECT_TRUE(test::all_files(dir / "out").empty());
}

// ------------------------------------------------------------------------------------------
// ffmpeg dying mid-stream

/// A fake ffmpeg in dir/bin: runs `script` (sh) with the output file as $last.
std::string fake_ffmpeg(const std::filesystem::path& dir, const std::string& script) {
    std::filesystem::create_directories(dir / "bin");
    std::ofstream(dir / "bin" / "ffmpeg") << "#!/bin/sh\n" << script;
    std::filesystem::permissions(dir / "bin" / "ffmpeg", std::filesystem::perms::owner_all);
    return "PATH=" + (dir / "bin").string() + ":/usr/bin:/bin";
}

TEST(Faults, FfmpegDyingMidStreamIsAFailureAndLeavesNoVideoOrTemporaryFile) {
    const auto dir = test::scratch_dir("fault-ffmpeg-dies");
    small_animation(dir);
    // reads about five frames (160 x 120 x 4 bytes each), then fails
    const std::string path = fake_ffmpeg(
        dir, "head -c 400000 >/dev/null\necho 'fake ffmpeg: encoder lost' >&2\nexit 1\n");
    std::filesystem::create_directories(dir / "out");
    const auto r = test::run_to_end({"animate", "anim.toml", "-o", "out/orbit.mp4"}, dir,
                                    dir / "logs", {path});
    expect_error(r, 5, "out/orbit.mp4: ffmpeg stopped reading frames (exit code 1)");
    EXPECT_THAT(r.err, HasSubstr("fake ffmpeg: encoder lost"));
    EXPECT_EQ(test::all_files(dir / "out"), std::vector<std::string>{});
}

TEST(Faults, AVideoWhereItsFolderCannotBeMadeIsAWriteErrorNotAnFfmpegFailure) {
    const auto dir = test::scratch_dir("fault-ffmpeg-folder");
    small_animation(dir);
    const std::string path = fake_ffmpeg(dir, "cat >/dev/null\n");
    std::ofstream(dir / "blocker") << "not a folder";
    const auto r = test::run_to_end({"animate", "anim.toml", "-o", "blocker/orbit.mp4"}, dir,
                                    dir / "logs", {path});
    expect_error(r, 4, "cannot write 'blocker/orbit.mp4': cannot create folder 'blocker'");
    EXPECT_EQ(read_text(dir / "blocker"), "not a folder");
}

TEST(Faults, SigintWhileFfmpegEncodesLeavesNoVideoOrTemporaryFile) {
    const auto dir = test::scratch_dir("fault-ffmpeg-sigint");
    small_scene(dir, "anim.toml", "[animation]\nfps = 10\nframes = 100000\n");
    const std::string path =
        fake_ffmpeg(dir, "touch '" + (dir / "started").string() + "'\nexec cat >/dev/null\n");
    std::filesystem::create_directories(dir / "out");
    const test::Child c = test::spawn_phasespace(
        {"animate", "anim.toml", "-o", "out/orbit.webm", "--quiet"}, dir, dir / "logs", {path});
    ASSERT_TRUE(test::eventually([&] { return std::filesystem::exists(dir / "started"); }));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::kill(c.pid, SIGINT);
    const test::Outcome r = test::wait_for(c);
    expect_error(r, 130, "interrupted by SIGINT; out/orbit.webm was not written");
    EXPECT_EQ(test::all_files(dir / "out"), std::vector<std::string>{});
}

/// True while process `pid` exists (and is not a zombie).
bool process_alive(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const std::size_t close = line.rfind(')');
    return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';
}

TEST(Faults, SignalsEndAnimateWhileFfmpegStopsReadingAndEndFfmpegToo) {
    for (const int sig : {SIGINT, SIGTERM}) {
        const auto dir = test::scratch_dir("fault-ffmpeg-stalled-" + std::to_string(sig));
        small_animation(dir);
        // reads nothing: the first frame (76800 bytes) fills the pipe and the write waits;
        // its child `sleep` must end with it (ffmpeg runs in a process group of its own)
        const std::string path =
            fake_ffmpeg(dir, "sleep 600 &\necho $! > '" + (dir / "sleep.pid").string() +
                                 "'\necho $$ > '" + (dir / "ffmpeg.pid").string() + "'\nwait\n");
        std::filesystem::create_directories(dir / "out");
        const test::Child c = test::spawn_phasespace(
            {"animate", "anim.toml", "-o", "out/orbit.mp4", "--quiet"}, dir, dir / "logs", {path});
        ASSERT_TRUE(test::eventually([&] {
            return !read_text(dir / "sleep.pid").empty() && !read_text(dir / "ffmpeg.pid").empty();
        }));
        std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the write is waiting
        const auto start = std::chrono::steady_clock::now();
        ::kill(c.pid, sig);
        const test::Outcome r = test::wait_for(c);
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("animate ended %.3f s after %s (target 1 s)\n", secs,
                    sig == SIGINT ? "SIGINT" : "SIGTERM");
        EXPECT_LT(secs, 10.0);  // a bound against a hang, not a speed check
        const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
        expect_error(r, 128 + sig, "interrupted by " + name + "; out/orbit.mp4 was not written");
        EXPECT_EQ(test::all_files(dir / "out"), std::vector<std::string>{});
        for (const char* file : {"sleep.pid", "ffmpeg.pid"}) {
            const pid_t pid = std::stoi(read_text(dir / file));
            EXPECT_TRUE(
                test::eventually([&] { return !process_alive(pid); }, std::chrono::seconds(10)))
                << file << " " << pid << " is still running";
        }
    }
}

// ------------------------------------------------------------------------------------------
// SIGINT and SIGTERM during render

TEST(Faults, SignalsStopRenderWith130Or143AndOnlyWholeFiguresExist) {
    for (const int sig : {SIGINT, SIGTERM}) {
        const auto dir = test::scratch_dir("fault-render-signal-" + std::to_string(sig));
        small_scene(dir, "a.toml");
        // about 1e10 spring-steps: minutes of work, stopped within 256 steps of the signal
        std::ofstream(dir / "b.toml") << "[figure]\nwidth = 160\nheight = 120\n[initial]\nkind = "
                                         "\"ring\"\nn = 10000\n[sim]\nschemes = [\"rk4\"]\n"
                                         "steps = 1000000\nevery = 100000\n";
        const test::Child c =
            test::spawn_phasespace({"render", "a.toml", "b.toml", "-o", "out"}, dir, dir / "logs");
        ASSERT_TRUE(test::eventually([&] { return std::filesystem::exists(dir / "out/a.png"); }));
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        ::kill(c.pid, sig);
        const test::Outcome r = test::wait_for(c);
        const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
        EXPECT_FALSE(r.signalled);
        EXPECT_EQ(r.exit_code, 128 + sig) << r.err;
        const std::vector<std::string> lines = test::lines_of(r.err);
        ASSERT_EQ(lines.size(), 2u) << r.err;
        EXPECT_THAT(lines[0], StartsWith("phasespace: rendered a.toml in "));
        EXPECT_EQ(lines[1], "phasespace: error: interrupted by " + name +
                                "; out/b.png was not written (1 of 2 scenes written)");
        EXPECT_EQ(test::all_files(dir / "out"), std::vector<std::string>{"a.png"});
        EXPECT_EQ(r.out, "out/a.png\n");

        const auto ref = test::run_to_end({"render", "a.toml", "-o", "ref.png"}, dir, dir / "logs");
        ASSERT_EQ(ref.exit_code, 0) << ref.err;
        EXPECT_EQ(read_text(dir / "out/a.png"), read_text(dir / "ref.png"));
    }
}

}  // namespace
}  // namespace phasespace

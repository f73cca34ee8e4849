// Hardening (issue 19) across the commands, for what tests/data/bad/cases.txt cannot express
// (empty arguments, closed or broken standard output, FIFOs, links, file-size limits): inputs
// are bounded, a failed write is never success, an output never replaces an input or a
// device, and stdout carries nothing but an output sent there. Each failure is one line with
// its documented exit code.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <csignal>
#include <fstream>
#include <thread>

#include "fault_util.h"

namespace phasespace {
namespace {

using test::read_text;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

namespace fs = std::filesystem;

const fs::path kSource = PHASESPACE_SOURCE_DIR;

fs::path small_scene(const fs::path& dir, const std::string& name = "orbit.toml",
                     const std::string& extra = "") {
    std::ofstream(dir / name) << "[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = "
                                 "[\"forward-euler\"]\ndt = 0.02\nsteps = 200\n"
                              << extra;
    return dir / name;
}

void expect_error(const test::Outcome& r, int code, const std::string& what) {
    EXPECT_FALSE(r.signalled) << "signal " << r.signal;
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("phasespace: "));
    EXPECT_THAT(r.err, HasSubstr(what));
}

/// Where the child's standard output goes.
enum class Out {
    file,         ///< logs/stdout
    closed,       ///< fd 1 closed
    full,         ///< /dev/full: every write fails with ENOSPC
    broken_pipe,  ///< a pipe whose reading end is closed: EPIPE
};

/// Runs `phasespace args` in `cwd` with its stdout per `out` (stderr to logs/stderr).
test::Outcome run_with_stdout(const std::vector<std::string>& args, const fs::path& cwd, Out out) {
    const fs::path logs = cwd / "logs";
    fs::create_directories(logs);
    std::vector<std::string> argv_s = {PHASESPACE_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    int pipe_fds[2] = {-1, -1};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    switch (out) {
        case Out::file:
            posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, (logs / "stdout").c_str(),
                                             O_WRONLY | O_CREAT | O_TRUNC, 0644);
            break;
        case Out::closed:
            posix_spawn_file_actions_addclose(&fa, STDOUT_FILENO);
            break;
        case Out::full:
            posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/full", O_WRONLY, 0);
            break;
        case Out::broken_pipe:
            if (::pipe(pipe_fds) != 0) ADD_FAILURE() << "pipe";
            ::close(pipe_fds[0]);  // nobody will ever read
            posix_spawn_file_actions_adddup2(&fa, pipe_fds[1], STDOUT_FILENO);
            break;
    }
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, (logs / "stderr").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
    test::Child c{-1, logs / "stdout", logs / "stderr"};
    if (posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) c.pid = -1;
    posix_spawn_file_actions_destroy(&fa);
    if (pipe_fds[1] >= 0) ::close(pipe_fds[1]);
    return test::wait_for(c);
}

bool is_char_device(const fs::path& p) {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

// ------------------------------------------------------------------------------------------
// Class 2: bounded inputs

TEST(Bounded, AShaderInShaderDirThatIsADeviceEndsAtTheOneMebibyteCap) {
    const auto dir = test::scratch_dir("harden-shader-zero");
    small_scene(dir);
    fs::copy(kSource / "shaders", dir / "shaders");
    fs::remove(dir / "shaders" / "polyline.vert");
    fs::create_symlink("/dev/zero", dir / "shaders" / "polyline.vert");
    const auto r = test::run_to_end(
        {"render", "orbit.toml", "-o", "out/", "--shader-dir", "shaders"}, dir, dir / "logs");
    expect_error(r, 3,
                 "shaders/polyline.vert: the shader file is larger than 1 MiB (the limit for a "
                 "shader file)");
    EXPECT_TRUE(test::all_files(dir / "out").empty());
}

TEST(Bounded, AFromFramesFileThatIsADeviceIsNotAPngAndNothingIsDecoded) {
    const auto dir = test::scratch_dir("harden-frames-zero");
    fs::create_directories(dir / "frames");
    fs::create_symlink("/dev/zero", dir / "frames" / "frame_00001.png");
    const auto r =
        test::run_to_end({"animate", "--from-frames", "frames", "-o", "a.gif"}, dir, dir / "logs");
    expect_error(r, 3, "cannot read PNG 'frames/frame_00001.png': not a PNG file");
    EXPECT_FALSE(fs::exists(dir / "a.gif"));
}

TEST(Bounded, AFrameOfAnotherSizeIsRefusedFromItsHeaderBeforeAnyIsDecoded) {
    const auto dir = test::scratch_dir("harden-frames-mixed");
    small_scene(dir, "orbit.toml", "[animation]\nfps = 10\nframes = 3\n");
    auto r = test::run_to_end({"animate", "orbit.toml", "--format", "frames", "-o", "frames"}, dir,
                              dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir / "frames" / "frame_00002.png")) << r.out;
    small_scene(dir, "wide.toml");
    r = test::run_to_end({"render", "wide.toml", "--width", "200", "-o", "frames/frame_00002.png"},
                         dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = test::run_to_end({"animate", "--from-frames", "frames", "-o", "a.gif"}, dir, dir / "logs");
    expect_error(r, 2,
                 "--from-frames frames: frame_00002.png is 200 x 120, 8-bit, unlike "
                 "frame_00001.png (160 x 120, 8-bit); every frame must match the first");
    EXPECT_FALSE(fs::exists(dir / "a.gif"));
}

TEST(Bounded, AFifoSceneIsReadAndAnEndlessOneStopsAtTheCap) {
    std::signal(SIGPIPE, SIG_IGN);  // the writer below sees EPIPE when phasespace gives up
    const auto dir = test::scratch_dir("harden-fifo");
    small_scene(dir);
    const std::string scene = read_text(dir / "orbit.toml");
    ASSERT_EQ(::mkfifo((dir / "scene.fifo").c_str(), 0644), 0);
    std::thread writer([&] {
        const int fd = ::open((dir / "scene.fifo").c_str(), O_WRONLY);
        if (fd >= 0) {
            (void)!::write(fd, scene.data(), scene.size());
            ::close(fd);
        }
    });
    auto r = test::run_to_end({"render", "scene.fifo", "-o", "fifo.png"}, dir, dir / "logs");
    writer.join();
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / "fifo.png"));

    std::thread endless([&] {
        const int fd = ::open((dir / "scene.fifo").c_str(), O_WRONLY);
        if (fd < 0) return;
        const std::string comments(1 << 16, '#');
        while (::write(fd, comments.data(), comments.size()) > 0) {
        }
        ::close(fd);
    });
    r = test::run_to_end({"render", "scene.fifo", "-o", "endless.png"}, dir, dir / "logs");
    endless.join();
    expect_error(r, 3, "scene.fifo: the scene file is larger than 16 MiB");
    EXPECT_FALSE(fs::exists(dir / "endless.png"));
}

// ------------------------------------------------------------------------------------------
// Class 3: a failed write is never success

TEST(FailedWrites, RenderToAClosedStdoutIsAWriteError) {
    const auto dir = test::scratch_dir("harden-closed-stdout");
    small_scene(dir);
    const auto r = run_with_stdout({"render", "orbit.toml", "-o", "/dev/stdout"}, dir, Out::closed);
    expect_error(r, 4, "cannot write '/dev/stdout': standard output is closed");
}

TEST(FailedWrites, AGifToAPipeNobodyReadsIsAWriteErrorNotASilentZero) {
    const auto dir = test::scratch_dir("harden-broken-pipe");
    // more than a pipe's 64 KiB buffer, so that the writes meet the closed end
    small_scene(dir, "anim.toml", "[animation]\nfps = 10\nframes = 20\n");
    const auto r =
        run_with_stdout({"animate", "anim.toml", "-o", "/dev/stdout", "--format", "gif", "--quiet",
                         "--set", "figure.width=1200", "--set", "figure.height=900"},
                        dir, Out::broken_pipe);
    expect_error(r, 4, "cannot write '/dev/stdout': write: Broken pipe");
}

TEST(FailedWrites, SimulateToAFullStdoutAndRenderToDevFullAreWriteErrors) {
    const auto dir = test::scratch_dir("harden-full");
    small_scene(dir);
    auto r = run_with_stdout({"simulate", "--steps", "1000"}, dir, Out::full);
    expect_error(r, 4, "cannot write '-': write: No space left on device");
    r = test::run_to_end({"render", "orbit.toml", "-o", "/dev/full"}, dir, dir / "logs");
    expect_error(r, 4, "cannot write '/dev/full': write: No space left on device");
    EXPECT_TRUE(is_char_device("/dev/full"));
    // what a command prints on stdout (compare's verdict) is checked as well
    r = test::run_to_end({"render", "orbit.toml", "-o", "a.png"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = run_with_stdout({"compare", "a.png", "a.png", "--json"}, dir, Out::full);
    expect_error(r, 4, "cannot write '-' (standard output): No space left on device");
}

TEST(FailedWrites, AnMp4ToDevFullSurfacesTheFailureAndKeepsTheDevice) {
    std::error_code ec;
    bool have_ffmpeg = false;
    for (const char* d : {"/usr/bin/ffmpeg", "/usr/local/bin/ffmpeg"}) {
        have_ffmpeg = have_ffmpeg || fs::exists(d, ec);
    }
    if (!have_ffmpeg) GTEST_SKIP() << "no ffmpeg";
    const auto dir = test::scratch_dir("harden-mp4-full");
    small_scene(dir, "anim.toml", "[animation]\nfps = 10\nframes = 4\n");
    const auto r =
        test::run_to_end({"animate", "anim.toml", "-o", "/dev/full", "--format", "mp4", "--quiet"},
                         dir, dir / "logs");
    expect_error(r, 4, "cannot write '/dev/full': write: No space left on device");
    EXPECT_TRUE(is_char_device("/dev/full"));
}

TEST(FailedWrites, AFileSizeLimitIsAWriteErrorNotAKill) {
    const auto dir = test::scratch_dir("harden-ulimit");
    small_scene(dir);
    const auto r =
        test::run_shell("ulimit -f 1; exec '" + std::string(PHASESPACE_EXE) + "' render '" +
                            (dir / "orbit.toml").string() + "' --width 800 --height 600 -o '" +
                            (dir / "big.png").string() + "' </dev/null",
                        dir);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot write '" + (dir / "big.png").string() +
                                 "': write: File too large"));
    EXPECT_FALSE(fs::exists(dir / "big.png"));
}

// ------------------------------------------------------------------------------------------
// Class 5: arguments that mean nothing

TEST(MeaninglessArguments, EmptyValuesAreUsageErrorsNamingTheFlag) {
    const auto dir = test::scratch_dir("harden-empty");
    small_scene(dir, "orbit.toml", "[animation]\nfps = 10\nframes = 3\n");
    ASSERT_EQ(
        test::run_to_end({"render", "orbit.toml", "-o", "a.png"}, dir, dir / "logs").exit_code, 0);
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"render", "orbit.toml", "-o", ""}, "--output: an empty value"},
        {{"animate", "orbit.toml", "-o", "a.gif", "--frames", ""}, "--frames: an empty value"},
        {{"animate", "orbit.toml", "-o", ""}, "--output: an empty value"},
        {{"simulate", "-o", ""}, "--output: an empty value"},
        {{"compare", "a.png", "a.png", "--diff", ""}, "--diff: an empty value"},
        {{"interactive", "orbit.toml", "--preview", ""}, "--preview: an empty value"},
        {{"render", ""}, "scenes: an empty value"},
    };
    for (const auto& [args, message] : cases) {
        const auto r = test::run_to_end(args, dir, dir / "logs");
        SCOPED_TRACE(args[0] + " " + args.back());
        expect_error(r, 2, message);
    }
}

// ------------------------------------------------------------------------------------------
// Class 6: never destroy an input, never replace a device

TEST(Inputs, AHardLinkToTheExpectedImageIsRefusedAsTheDiff) {
    const auto dir = test::scratch_dir("harden-hard-link");
    small_scene(dir);
    ASSERT_EQ(
        test::run_to_end({"render", "orbit.toml", "-o", "a.png"}, dir, dir / "logs").exit_code, 0);
    const std::string before = read_text(dir / "a.png");
    fs::create_hard_link(dir / "a.png", dir / "same.png");
    const auto r =
        test::run_to_end({"compare", "a.png", "a.png", "--diff", "same.png"}, dir, dir / "logs");
    expect_error(r, 2, "--diff 'same.png': the output is the input 'a.png' of this command");
    EXPECT_EQ(read_text(dir / "a.png"), before);
}

// With CI set too: missing baselines are not written then, but --update all still rewrites
// the existing ones, so the check holds in both (a CI runner sets CI for every test)
TEST(Inputs, AGoldenBaselineNamingTheManifestOrASceneIsRefusedUnderUpdate) {
    for (const std::string ci : {"CI=", "CI=1"}) {
        SCOPED_TRACE(ci);
        const auto dir = test::scratch_dir("harden-golden-baseline");
        small_scene(dir);
        const std::string manifest =
            "[[case]]\nname = \"a\"\nscene = \"orbit.toml\"\nbaseline = \"manifest.toml\"\n";
        std::ofstream(dir / "manifest.toml") << manifest;
        auto r = test::run_to_end({"golden", "run", "manifest.toml", "--update", "all"}, dir,
                                  dir / "logs", {ci});
        expect_error(r, 2, "manifest.toml:1:1: baseline '");
        EXPECT_THAT(r.err, HasSubstr("the output is the input"));
        EXPECT_EQ(read_text(dir / "manifest.toml"), manifest);

        const std::string scene = read_text(dir / "orbit.toml");
        std::ofstream(dir / "manifest.toml")
            << "[[case]]\nname = \"a\"\nscene = \"orbit.toml\"\nbaseline = \"orbit.toml\"\n";
        r = test::run_to_end({"golden", "run", "manifest.toml", "--update", "all"}, dir,
                             dir / "logs", {ci});
        expect_error(r, 2, "the output is the input");
        EXPECT_EQ(read_text(dir / "orbit.toml"), scene);
    }
}

TEST(Inputs, InteractivesPreviewNamingTheSceneIsRefused) {
    const auto dir = test::scratch_dir("harden-preview");
    small_scene(dir, "scene.png");  // a scene file named like a preview
    const std::string scene = read_text(dir / "scene.png");
    const auto r =
        test::run_to_end({"interactive", "scene.png", "--preview", "scene.png"}, dir, dir / "logs");
    expect_error(r, 2, "--preview 'scene.png': the output is the input 'scene.png'");
    EXPECT_EQ(read_text(dir / "scene.png"), scene);
}

TEST(Inputs, TwoScenesWithOneFigureOutputAreRefusedBeforeEitherIsRendered) {
    const auto dir = test::scratch_dir("harden-collide");
    fs::create_directories(dir / "a");
    fs::create_directories(dir / "b");
    small_scene(dir / "a", "s.toml");
    small_scene(dir / "b", "s.toml");
    const auto r =
        test::run_to_end({"render", "a/s.toml", "b/s.toml", "-o", "out/"}, dir, dir / "logs");
    expect_error(r, 2, "'out/s.png': the same file as the output");
    EXPECT_TRUE(test::all_files(dir / "out").empty());
}

TEST(Devices, DevNullAsTheDiffIsWrittenInPlaceNotReplaced) {
    const auto dir = test::scratch_dir("harden-dev-null");
    small_scene(dir);
    ASSERT_EQ(
        test::run_to_end({"render", "orbit.toml", "-o", "a.png"}, dir, dir / "logs").exit_code, 0);
    const auto r =
        test::run_to_end({"compare", "a.png", "a.png", "--diff", "/dev/null"}, dir, dir / "logs");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(is_char_device("/dev/null"));
    for (const auto& e : fs::directory_iterator("/dev")) {
        EXPECT_FALSE(e.path().filename().string().starts_with(".null.")) << e.path();
    }
}

TEST(Devices, ASymlinkAtTheOutputIsWrittenThroughAndStaysALink) {
    const auto dir = test::scratch_dir("harden-symlink");
    small_scene(dir);
    fs::create_directories(dir / "store");
    fs::create_symlink("store/real.png", dir / "link.png");
    const auto r = test::run_to_end({"render", "orbit.toml", "-o", "link.png"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
    EXPECT_THAT(read_text(dir / "store" / "real.png"), StartsWith("\x89PNG"));
    EXPECT_EQ(test::all_files(dir / "store"), std::vector<std::string>{"real.png"});
}

// ffmpeg writes its own file: the video goes beside the link's target and replaces the target,
// the link stays (as for every other output)
TEST(Devices, ASymlinkAtAnMp4OutputIsWrittenThroughAndStaysALink) {
    std::error_code ec;
    if (!fs::exists("/usr/bin/ffmpeg", ec)) GTEST_SKIP() << "no /usr/bin/ffmpeg";
    const auto dir = test::scratch_dir("harden-symlink-mp4");
    small_scene(dir, "anim.toml", "[animation]\nfps = 10\nframes = 4\n");
    fs::create_directories(dir / "store");
    fs::create_symlink("store/real.mp4", dir / "link.mp4");
    const auto r =
        test::run_to_end({"animate", "anim.toml", "-o", "link.mp4", "--quiet"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(dir / "link.mp4"));
    // an MP4 (ISO base media) file: a box size, then "ftyp"
    EXPECT_EQ(read_text(dir / "store" / "real.mp4").substr(4, 4), "ftyp");
    EXPECT_EQ(test::all_files(dir / "store"), std::vector<std::string>{"real.mp4"});
    EXPECT_EQ(test::all_files(dir),
              (std::vector<std::string>{"anim.toml", "link.mp4", "logs", "logs/stderr",
                                        "logs/stdout", "store", "store/real.mp4"}));
}

// ------------------------------------------------------------------------------------------
// Class 7: streams that stay clean, bounded error lines

TEST(Streams, AGifSentToStdoutIsAllThatGoesToStdout) {
    const auto dir = test::scratch_dir("harden-gif-stdout");
    small_scene(dir, "anim.toml", "[animation]\nfps = 10\nframes = 3\n");
    const auto r = test::run_to_end(
        {"animate", "anim.toml", "-o", "/dev/stdout", "--format", "gif"}, dir, dir / "logs");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, StartsWith("GIF89a"));
    EXPECT_EQ(r.out.back(), ';');  // the GIF trailer is the last byte: no path line after it
    EXPECT_THAT(r.out, Not(HasSubstr("/dev/stdout")));
}

TEST(Streams, AnErrorAboutAHugeLineQuotesAShortExcerpt) {
    const auto dir = test::scratch_dir("harden-long-line");
    // a 4 MB tableau and a 4 MB title, each one line
    std::ofstream(dir / "tableau.toml")
        << "[sim]\nschemes = [\"tableau:" << std::string(4'000'000, '1') << "\"]\n";
    std::ofstream(dir / "title.toml")
        << "[figure]\ntitle = \"" << std::string(4'000'000, 'x') << "\nwidth = 10\n";
    for (const char* scene : {"tableau.toml", "title.toml"}) {
        const auto r = test::run_to_end({"render", scene, "-o", "out/"}, dir, dir / "logs");
        SCOPED_TRACE(scene);
        expect_error(r, 2, scene);
        EXPECT_LT(r.err.size(), 1000u);
    }
}

// ------------------------------------------------------------------------------------------
// Class 8: the same error gets the same code

TEST(Consistency, AShaderFolderThatIsNowhereIsCode3WhicheverWayItIsGiven) {
    const auto dir = test::scratch_dir("harden-shader-nowhere");
    small_scene(dir);
    const auto flag = test::run_to_end(
        {"render", "orbit.toml", "-o", "out/", "--shader-dir", "/nowhere"}, dir, dir / "logs");
    expect_error(flag, 3, "--shader-dir /nowhere: no such folder");
    for (const char* command : {"render", "info"}) {
        std::vector<std::string> args = {command};
        if (std::string(command) == "render") args = {"render", "orbit.toml", "-o", "out/"};
        const auto env =
            test::run_to_end(args, dir, dir / "logs", {"PHASESPACE_SHADER_DIR=/nowhere"});
        SCOPED_TRACE(command);
        expect_error(env, 3, "$PHASESPACE_SHADER_DIR /nowhere: no such folder");
    }
}

}  // namespace
}  // namespace phasespace

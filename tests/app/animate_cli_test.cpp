// `phasespace animate` run the way a user runs it: frame folders, shards, errors, signals.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

#include "cli_test.h"

extern char** environ;

namespace phasespace {
namespace {

using test::read_text;
using test::run_phasespace;
using ::testing::HasSubstr;

/// A small scene file in `dir`; `frames` frames at 10 fps.
std::filesystem::path write_scene(const std::filesystem::path& dir, int frames, int size = 160) {
    const auto path = dir / "orbit.toml";
    std::ofstream(path) << "[figure]\nwidth = " << size << "\nheight = " << size
                        << "\n[sim]\nschemes = [\"forward-euler\"]\ndt = 0.01\nduration = 3\n"
                           "[animation]\nfps = 10\nframes = "
                        << frames << "\n";
    return path;
}

std::vector<std::string> files_in(const std::filesystem::path& dir) {
    std::vector<std::string> out;
    if (!std::filesystem::exists(dir)) return out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(AnimateCli, FramesFolderHoldsNumberedPngsAndShardsGiveTheSameBytes) {
    const auto dir = test::scratch_dir("animate-cli-frames");
    const auto scene = write_scene(dir, 6);
    const auto full = dir / "full", shards = dir / "shards";
    auto r = run_phasespace("animate '" + scene.string() + "' -o '" + full.string() +
                            "' --format frames --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");  // --quiet, and stderr is not a terminal
    EXPECT_EQ(files_in(full),
              (std::vector<std::string>{"frame_00001.png", "frame_00002.png", "frame_00003.png",
                                        "frame_00004.png", "frame_00005.png", "frame_00006.png"}));
    for (const char* range : {"1:3", "4:"}) {
        r = run_phasespace("animate '" + scene.string() + "' -o '" + shards.string() +
                           "' --format frames --frames " + range);
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    ASSERT_EQ(files_in(shards), files_in(full));
    for (const std::string& f : files_in(full))
        EXPECT_TRUE(read_text(full / f) == read_text(shards / f)) << f;
    EXPECT_FALSE(read_text(full / "frame_00001.png") == read_text(full / "frame_00006.png"));
}

TEST(AnimateCli, AnOrbitThatOverflowsIsAnimatedAsItIsRendered) {
    // the orbit: forward Euler at omega dt = 5 overflows near t = 215 s; frames every
    // 75 s cut the run after it (they failed: "spring 0: position q = nan must be finite")
    const auto dir = test::scratch_dir("animate-cli-overflow");
    const auto scene = dir / "overflow.toml";
    std::ofstream(scene) << "[figure]\nwidth = 320\nheight = 240\n[model]\nk = 100\n[sim]\n"
                            "schemes = [\"forward-euler\"]\ndt = 0.5\nduration = 300\n"
                            "[animation]\nfps = 1\ntime_scale = 75\n";
    auto r = run_phasespace("animate '" + scene.string() + "' -o '" + (dir / "frames").string() +
                            "' --format frames --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(files_in(dir / "frames"),
              (std::vector<std::string>{"frame_00001.png", "frame_00002.png", "frame_00003.png",
                                        "frame_00004.png", "frame_00005.png"}));
    r = run_phasespace("render '" + scene.string() + "' -o '" + (dir / "still.png").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // the last frame (t = 300 s, the run's end) has the still's pixels (the PNG of the still
    // is RGB, a frame RGBA: compared by pixel)
    r = run_phasespace("compare '" + (dir / "still.png").string() + "' '" +
                       (dir / "frames" / "frame_00005.png").string() + "' --threshold 0");
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("(320x240, identical)"));
}

TEST(AnimateCli, FromFramesBuildsTheGifOfAFullRunFromShards) {
    const auto dir = test::scratch_dir("animate-cli-from-frames");
    const auto scene = write_scene(dir, 7);
    const auto shards = dir / "shards";
    for (const char* range : {"5:", "1:4"}) {
        const auto r = run_phasespace("animate '" + scene.string() + "' -o '" + shards.string() +
                                      "' --format frames -q --frames " + range);
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    auto r = run_phasespace("animate '" + scene.string() + "' -q -o '" +
                            (dir / "direct.gif").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // the scene's fps (10): the same GIF byte for byte
    r = run_phasespace("animate '" + scene.string() + "' -q --from-frames '" + shards.string() +
                       "' -o '" + (dir / "assembled.gif").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(read_text(dir / "direct.gif") == read_text(dir / "assembled.gif"));
    // no scene: --fps 10 gives the same; a gap in the numbering is an error
    r = run_phasespace("animate -q --fps 10 --from-frames '" + shards.string() + "' -o '" +
                       (dir / "fps.gif").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(read_text(dir / "direct.gif") == read_text(dir / "fps.gif"));
    std::filesystem::remove(shards / "frame_00003.png");
    r = run_phasespace("animate -q --from-frames '" + shards.string() + "' -o '" +
                       (dir / "gap.gif").string() + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("frame 3 is missing"));
    EXPECT_FALSE(std::filesystem::exists(dir / "gap.gif"));
    r = run_phasespace("animate -q -o '" + (dir / "none.gif").string() + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("--from-frames"));
}

TEST(AnimateCli, FormatComesFromTheExtension) {
    const auto dir = test::scratch_dir("animate-cli-gif");
    const auto scene = write_scene(dir, 3);
    const auto r =
        run_phasespace("animate '" + scene.string() + "' -o '" + (dir / "a.gif").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_text(dir / "a.gif").substr(0, 6), "GIF89a");
    EXPECT_THAT(r.err, HasSubstr("3 frames"));
}

TEST(AnimateCli, BadRangesAndFormatsAreUsageErrors) {
    const auto dir = test::scratch_dir("animate-cli-bad");
    const auto scene = write_scene(dir, 6);
    auto r = run_phasespace("animate '" + scene.string() + "' -o '" + (dir / "f").string() +
                            "' --frames 5:9");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("not within the animation's 1:6"));
    r = run_phasespace("animate '" + scene.string() + "' --frames 0:2");
    EXPECT_EQ(r.exit_code, 2);
    r = run_phasespace("animate '" + scene.string() + "' --format avi");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("expected frames, gif, mp4 or webm"));
    r = run_phasespace("animate '" + scene.string() + "' --set animation.fps=0");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("animation.fps: must be between 1 and 240"));
}

TEST(AnimateCli, MissingFfmpegNamesTheDebianPackage) {
    const auto dir = test::scratch_dir("animate-cli-noffmpeg");
    const auto scene = write_scene(dir, 3);
    const std::string cmd = "PATH=/nonexistent '" + std::string(PHASESPACE_EXE) + "' animate '" +
                            scene.string() + "' -o '" + (dir / "a.mp4").string() + "' 2>'" +
                            (dir / "err").string() + "'";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 5);  // the environment failed
    EXPECT_THAT(read_text(dir / "err"), HasSubstr("apt-get install ffmpeg"));
    EXPECT_FALSE(std::filesystem::exists(dir / "a.mp4"));
}

TEST(AnimateCli, ProgressGoesToATerminalOnly) {
    if (std::system("command -v script >/dev/null 2>&1") != 0) {
        GTEST_SKIP() << "script (util-linux) not on PATH: no pseudo-terminal to test with";
    }
    const auto dir = test::scratch_dir("animate-cli-progress");
    const auto scene = write_scene(dir, 4);
    const std::string animate = "'" + std::string(PHASESPACE_EXE) + "' animate '" + scene.string() +
                                "' -o '" + (dir / "a.gif").string() + "'";
    for (const bool quiet : {false, true}) {
        const std::string cmd = "script -qc \"" + animate + (quiet ? " --quiet" : "") +
                                "\" /dev/null >'" + (dir / "tty").string() + "'";
        ASSERT_EQ(std::system(cmd.c_str()), 0);
        const std::string tty = read_text(dir / "tty");
        if (quiet) {
            // "/4 frames", not "frames": the scratch path may hold that word (wt-frames)
            EXPECT_THAT(tty, ::testing::Not(HasSubstr("/4 frames")));
        } else {
            EXPECT_THAT(tty, HasSubstr("1/4 frames"));
            EXPECT_THAT(tty, HasSubstr("4/4 frames"));
            EXPECT_THAT(tty, HasSubstr("fps"));
            EXPECT_THAT(tty, HasSubstr("left"));
        }
    }
    // not a terminal: only the summary line
    const auto r =
        run_phasespace("animate '" + scene.string() + "' -o '" + (dir / "b.gif").string() + "'");
    ASSERT_EQ(r.exit_code, 0);
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("/4 frames")));
}

bool have_ffmpeg() {
    return std::system("command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") ==
           0;
}

TEST(AnimateCli, Mp4AndWebmThroughFfmpegHoldEveryFrame) {
    if (!have_ffmpeg())
        GTEST_SKIP() << "ffmpeg/ffprobe not on PATH (Debian: apt-get install ffmpeg)";
    const auto dir = test::scratch_dir("animate-cli-video");
    const auto scene = write_scene(dir, 7, 161);  // odd: H.264 yuv420p needs padding
    for (const char* ext : {"mp4", "webm"}) {
        const auto out = dir / (std::string("a.") + ext);
        const auto r = run_phasespace("animate '" + scene.string() + "' -o '" + out.string() + "'");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string probe =
            "ffprobe -v error -count_frames -select_streams v:0 "
            "-show_entries stream=codec_name,pix_fmt,width,nb_read_frames "
            "-of default=noprint_wrappers=1 '" +
            out.string() + "' >'" + (dir / "probe").string() + "'";
        ASSERT_EQ(std::system(probe.c_str()), 0);
        const std::string info = read_text(dir / "probe");
        EXPECT_THAT(info, HasSubstr(std::string("codec_name=") + (ext[0] == 'm' ? "h264" : "vp9")));
        EXPECT_THAT(info, HasSubstr("pix_fmt=yuv420p"));
        EXPECT_THAT(info, HasSubstr("width=162"));
        EXPECT_THAT(info, HasSubstr("nb_read_frames=7"));
    }
    // only the two videos and the scene files: no temporary files
    EXPECT_EQ(files_in(dir), (std::vector<std::string>{"a.mp4", "a.webm", "orbit.toml", "probe"}));
}

TEST(AnimateCli, ADyingFfmpegIsReportedWithItsStderr) {
    const auto dir = test::scratch_dir("animate-cli-bad-ffmpeg");
    const auto scene = write_scene(dir, 5);
    std::filesystem::create_directories(dir / "bin");
    std::ofstream(dir / "bin" / "ffmpeg")
        << "#!/bin/sh\necho 'fake ffmpeg: the codec exploded' >&2\nexit 3\n";
    std::filesystem::permissions(dir / "bin" / "ffmpeg", std::filesystem::perms::owner_all);
    std::filesystem::create_directories(dir / "out");
    const std::string cmd = "PATH='" + (dir / "bin").string() + "':/usr/bin:/bin '" +
                            std::string(PHASESPACE_EXE) + "' animate '" + scene.string() +
                            "' -o '" + (dir / "out" / "a.mp4").string() + "' 2>'" +
                            (dir / "err").string() + "'";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 5);  // a child process failed
    const std::string err = read_text(dir / "err");
    EXPECT_THAT(err, HasSubstr("fake ffmpeg: the codec exploded"));
    EXPECT_THAT(err, HasSubstr("exit code 3"));
    EXPECT_TRUE(files_in(dir / "out").empty());
}

/// Starts `phasespace animate SCENE -o OUT`, waits until `ready` exists (or a file appears in
/// `watch`), sends SIGINT and returns the exit status.
/// Starts `phasespace ARGS...` with stdout and stderr on /dev/null; returns its pid.
pid_t spawn_phasespace(std::vector<std::string> args) {
    args.insert(args.begin(), PHASESPACE_EXE);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}

int interrupt_animate(const std::filesystem::path& scene, const std::filesystem::path& out,
                      const std::filesystem::path& watch, const std::string& ready) {
    const pid_t pid = spawn_phasespace({"animate", scene.string(), "-o", out.string(), "--quiet"});
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        if (ready.empty() ? !files_in(watch).empty() : std::filesystem::exists(watch / ready))
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
}

TEST(AnimateCli, SigintStopsAGifAndLeavesNothingBehind) {
    const auto dir = test::scratch_dir("animate-cli-sigint-gif");
    const auto scene = write_scene(dir, 300, 320);
    const auto out = dir / "out";
    std::filesystem::create_directories(out);
    const int status = interrupt_animate(scene, out / "x.gif", out, "");
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_TRUE(files_in(out).empty()) << files_in(out).front();
}

TEST(AnimateCli, SigintStopsFramesAndLeavesOnlyWholeFrames) {
    const auto dir = test::scratch_dir("animate-cli-sigint-frames");
    const auto scene = write_scene(dir, 300, 320);
    const auto out = dir / "frames";
    const int status = interrupt_animate(scene, out, out, "frame_00001.png");
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const auto files = files_in(out);
    ASSERT_FALSE(files.empty());
    EXPECT_LT(files.size(), 300u);
    for (std::size_t i = 0; i < files.size(); ++i) {
        char want[32];
        std::snprintf(want, sizeof want, "frame_%05zu.png", i + 1);
        EXPECT_EQ(files[i], want);  // no temporary file, no gap
        EXPECT_EQ(read_text(out / files[i]).substr(1, 3), "PNG");
    }
}

/// Runs `phasespace ARGS...` to completion; returns its peak resident set [bytes] (getrusage of
/// the child, ru_maxrss) and sets `status`.
long long peak_rss_bytes(std::vector<std::string> args, int& status) {
    const pid_t pid = spawn_phasespace(std::move(args));
    rusage usage{};
    status = -1;
    ::wait4(pid, &status, 0, &usage);
    return static_cast<long long>(usage.ru_maxrss) * 1024;
}

TEST(AnimateCli, MemoryStaysFlatInTheFrameCount) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer keeps freed memory in quarantine and adds shadow memory, "
                    "so peak RSS is not the program's; measured in the release build";
#endif
    // one orbit growing at every step (dt 1 ms, sim.every = 1), the run as long as the video:
    // 30 frames per simulated second, 200 frames against 3000 (6.7 s against 100 s simulated)
    const auto dir = test::scratch_dir("animate-cli-memory");
    const auto scene = dir / "long.toml";
    std::ofstream(scene) << "[figure]\nwidth = 128\nheight = 128\n[sim]\n"
                            "schemes = [\"symplectic-euler\"]\ndt = 0.001\nduration = 100\n"
                            "[[panel]]\nkind = \"phase\"\noverlays = [\"exact\"]\n"
                            "[animation]\nfps = 30\nframes = 3000\n";
    int status = 0;
    const long long shorter =
        peak_rss_bytes({"animate", scene.string(), "-o", (dir / "short.gif").string(), "--quiet",
                        "--set", "animation.frames=200", "--set", "sim.duration=6.6666666667"},
                       status);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    const long long longer = peak_rss_bytes(
        {"animate", scene.string(), "-o", (dir / "long.gif").string(), "--quiet"}, status);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    // The whole history of the longer run: 100 000 samples of one spring, each a row of
    // q and v padded to a tile of 64 springs (sim/trajectory.h), 102 MB; the curve's points
    // for the figure are 1.6 MB more. Holding a fraction of it shows as growth.
    const double whole_history = 100000.0 * 64 * 2 * sizeof(double);
    EXPECT_LT(static_cast<double>(longer - shorter), whole_history / 8)
        << "peak RSS " << shorter / 1024 << " kB at 200 frames, " << longer / 1024 << " kB at 3000";
    EXPECT_TRUE(std::filesystem::file_size(dir / "long.gif") >
                std::filesystem::file_size(dir / "short.gif"));
    // a shard at the end goes through the 2990 frames before it without holding their history
    const long long shard =
        peak_rss_bytes({"animate", scene.string(), "-o", (dir / "shard").string(), "--quiet",
                        "--format", "frames", "--frames", "2991:3000"},
                       status);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
    EXPECT_LT(static_cast<double>(shard - shorter), whole_history / 8)
        << "peak RSS " << shorter / 1024 << " kB at 200 frames, " << shard / 1024
        << " kB for frames 2991:3000";
    EXPECT_TRUE(std::filesystem::exists(dir / "shard" / "frame_03000.png"));
}

}  // namespace
}  // namespace phasespace

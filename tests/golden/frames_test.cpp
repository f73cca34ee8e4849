// Frames cases (assets/docs/golden.md#frames-cases): the manifest keys, the hash file, and
// `phasespace golden run` over a scene's animation and a command's GIF, PNG-frame folder and MP4;
// `compare A.mp4 B.mp4`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../app/fault_util.h"
#include "golden/baselines.h"
#include "golden/frames_case.h"
#include "golden/manifest.h"
#include "io/png.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

std::string manifest_error(const std::string& text) {
    try {
        (void)golden::parse_manifest(text, "dir/m.toml");
    } catch (const golden::ManifestError& e) {
        return e.what();
    }
    return "(no error)";
}

const std::string kScene = "[[case]]\nname = \"a\"\nscene = \"s.toml\"\n";
const std::string kCommand = "[[case]]\nname = \"a\"\ncommand = [\"x\", \"{out}\"]\n";

TEST(FramesManifest, SelectionsAreOneBasedWithTheLastFrameIncluded) {
    const auto frames = [](const std::string& value) {
        return golden::parse_manifest(kScene + "frames = " + value + "\n", "dir/m.toml")
            .cases[0]
            .frames->indices(12);
    };
    EXPECT_EQ(frames("\"all\"").size(), 12u);
    EXPECT_THAT(frames("[1, \"3:7:2\"]"), ElementsAre(1, 3, 5, 7));
    EXPECT_THAT(frames("\"10:\""), ElementsAre(10, 11, 12));
    EXPECT_THAT(frames("\":3\""), ElementsAre(1, 2, 3));
    EXPECT_THAT(frames("\"1:600:5\""), ElementsAre(1, 6, 11));
    EXPECT_THAT(frames("[4, 2, 4]"), ElementsAre(2, 4));
    const golden::Case c =
        golden::parse_manifest(kScene + "frames = [1, \"3:7:2\"]\nkeyframes = [5, 1, 5]\n",
                               "dir/m.toml")
            .cases[0];
    EXPECT_EQ(c.frames->text(), "[1, 3:7:2]");
    EXPECT_THAT(c.keyframes, ElementsAre(1, 5));
    EXPECT_EQ(c.baseline_file, "a.frames.sha256");
    EXPECT_EQ(c.keyframe_file(5), "a.frame-5.png");
    EXPECT_EQ(c.source_text(), "scene dir/s.toml, frames [1, 3:7:2]");
    EXPECT_EQ(c.frames->beyond(4), (std::vector<std::int64_t>{}));
    EXPECT_EQ(c.frames->beyond(2), (std::vector<std::int64_t>{3}));
    const golden::Case m =
        golden::parse_manifest(kCommand + "frames = \"all\"\noutput = \"mp4\"\n", "dir/m.toml")
            .cases[0];
    EXPECT_EQ(m.frames_from, golden::FramesFrom::mp4);
    EXPECT_EQ(m.source_text(), "command x {out}, frames all of its mp4");
}

TEST(FramesManifest, BadFramesKeysNameTheirPlace) {
    EXPECT_THAT(manifest_error(kScene + "frames = 0\n"),
                StartsWith("dir/m.toml:4:10: case[0].frames: must be between 1 and"));
    EXPECT_THAT(
        manifest_error(kScene + "frames = \"5:3\"\n"),
        AllOf(StartsWith("dir/m.toml:4:10: case[0].frames"), HasSubstr("selects no frame")));
    EXPECT_THAT(manifest_error(kScene + "frames = \"0:3\"\n"), HasSubstr("numbered from 1"));
    EXPECT_THAT(manifest_error(kScene + "frames = \"1-3\"\n"),
                HasSubstr("not a frame range FIRST:LAST[:STEP]"));
    EXPECT_THAT(manifest_error(kScene + "frames = \"1:9:0\"\n"),
                HasSubstr("step must be at least 1"));
    EXPECT_THAT(manifest_error(kScene + "frames = []\n"), HasSubstr("selects no frame"));
    EXPECT_THAT(manifest_error(kScene + "frames = \"2:8:2\"\nkeyframes = [3]\n"),
                AllOf(StartsWith("dir/m.toml:5:14: case[0].keyframes"),
                      HasSubstr("frame 3 is not among the checked frames (2:8:2)")));
    EXPECT_THAT(manifest_error(kScene + "keyframes = [3]\n"),
                HasSubstr("only frames cases (the 'frames' key) have keyframes"));
    EXPECT_THAT(manifest_error(kScene + "frames = \"all\"\nframe = 2\n"),
                HasSubstr("one frame or 'frames', not both"));
    EXPECT_THAT(manifest_error(kScene + "frames = \"all\"\nbaseline = \"a.gif\"\n"),
                HasSubstr("NAME.frames.sha256 and NAME.frame-K.png"));
    EXPECT_THAT(manifest_error(kCommand + "frames = \"all\"\n"),
                AllOf(StartsWith("dir/m.toml:4:10: case[0].frames"), HasSubstr("need 'output'")));
    EXPECT_THAT(manifest_error(kCommand + "frames = \"all\"\noutput = \"png\"\n"),
                AllOf(StartsWith("dir/m.toml:5:10: case[0].output"), HasSubstr("gif|mp4|frames")));
    EXPECT_THAT(manifest_error(kScene + "frames = \"all\"\noutput = \"gif\"\n"),
                HasSubstr("a scene's frames are rendered"));
}

TEST(FrameHashes, TheTextRoundTripsAndBadLinesNameTheirLine) {
    golden::FrameHashes h;
    h.count = 9;
    h.hashes[1] = std::string(64, 'a');
    h.hashes[7] = std::string(64, '0');
    const std::string text = golden::frame_hashes_text(h);
    EXPECT_THAT(text, HasSubstr("\ncount 9\n1 " + std::string(64, 'a') + "\n7 " +
                                std::string(64, '0') + "\n"));
    const golden::FrameHashes back = golden::parse_frame_hashes(text, "x.frames.sha256");
    EXPECT_EQ(back.count, 9);
    EXPECT_EQ(back.hashes, h.hashes);
    const auto error = [](const std::string& t) {
        try {
            (void)golden::parse_frame_hashes(t, "x.frames.sha256");
        } catch (const golden::ManifestError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(error("count 3\n2 abc\n"),
              "x.frames.sha256:2:1: expected 'INDEX SHA256' (64 lowercase hex digits)");
    EXPECT_EQ(error("1 " + std::string(64, 'a') + "\n"),
              "x.frames.sha256:1:1: expected 'count N' before the frames");
    EXPECT_EQ(error("# only a comment\n"),
              "x.frames.sha256:2:1: no 'count N' line: not a frame hash file");
    EXPECT_THAT(error("count 3\n2 " + std::string(64, 'a') + "\n2 " + std::string(64, 'b') + "\n"),
                HasSubstr(":3:1: frame 2 is listed twice"));
}

/// Runs `phasespace ARGS` with CI unset.
test::CommandResult run(const std::string& args) {
    ::unsetenv("CI");
    return test::run_phasespace(args);
}

/// The SHA-256 `sha256sum` prints for the pixel-hash bytes of the PNG at `png` (width and
/// height big-endian, RGBA rows): the independent check of the hash file's lines.
std::string sha256sum_of_pixels(const fs::path& png, const fs::path& scratch) {
    const io::Image image = io::read_png(png);
    std::string bytes;
    for (const std::uint32_t v : {std::uint32_t(image.width()), std::uint32_t(image.height())}) {
        for (int s = 24; s >= 0; s -= 8) bytes.push_back(char((v >> s) & 0xff));
    }
    bytes.append(reinterpret_cast<const char*>(image.bytes().data()), image.bytes().size());
    const fs::path raw = scratch / "pixels.bin";
    std::ofstream(raw, std::ios::binary) << bytes;
    FILE* p = ::popen(("sha256sum " + q(raw)).c_str(), "r");
    char out[65] = {};
    const std::size_t n = std::fread(out, 1, 64, p);
    ::pclose(p);
    return std::string(out, n);
}

/// A 6-frame animation of 96x72 (2 fps over 3 s), drawn with `scheme`.
void write_orbit(const fs::path& path, const std::string& scheme) {
    std::ofstream(path) << "[figure]\nwidth = 96\nheight = 72\n[sim]\nschemes = [\"" << scheme
                        << "\"]\ndt = 0.01\nduration = 3\n[animation]\nfps = 2\nframes = 6\n";
}

TEST(FramesCases, ASceneAnimationStoresOneHashPerFrameAndKeyframeImages) {
    const fs::path dir = test::scratch_dir("golden-frames-scene");
    write_orbit(dir / "orbit.toml", "forward-euler");
    std::ofstream(dir / "m.toml")
        << "baselines = \"baselines\"\n[[case]]\nname = \"orbit\"\n"
           "scene = \"orbit.toml\"\nframes = \"all\"\nkeyframes = [2, 5]\n"
           "[[case]]\nname = \"some\"\nscene = \"orbit.toml\"\n"
           "frames = [1, \"4:6:2\"]\n";
    const std::string golden_run = "golden run " + q(dir / "m.toml") + " --report " + q(dir / "r");
    auto r = run(golden_run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("WROTE   orbit: baseline written (it was missing): 6 checked "
                                 "frames of 6"));
    EXPECT_THAT(r.out, HasSubstr("WROTE   some: baseline written (it was missing): 3 checked "
                                 "frames of 6"));
    // the reference: the frames `phasespace animate` writes, hashed by sha256sum
    r = run("animate " + q(dir / "orbit.toml") + " -o " + q(dir / "frames") +
            " --format frames --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const fs::path set = fs::directory_iterator(dir / "baselines")->path();
    const golden::FrameHashes all =
        golden::parse_frame_hashes(read_text(set / "orbit.frames.sha256"), "orbit");
    ASSERT_EQ(all.count, 6);
    ASSERT_EQ(all.hashes.size(), 6u);
    for (int k = 1; k <= 6; ++k) {
        const fs::path png = dir / "frames" / ("frame_0000" + std::to_string(k) + ".png");
        EXPECT_EQ(all.hashes.at(k), sha256sum_of_pixels(png, dir)) << "frame " << k;
    }
    const golden::FrameHashes some =
        golden::parse_frame_hashes(read_text(set / "some.frames.sha256"), "some");
    EXPECT_EQ(some.count, 6);
    EXPECT_THAT(some.hashes,
                ElementsAre(std::pair<const std::int64_t, std::string>(1, all.hashes.at(1)),
                            std::pair<const std::int64_t, std::string>(4, all.hashes.at(4)),
                            std::pair<const std::int64_t, std::string>(6, all.hashes.at(6))));
    // keyframe images only for the keyframes, the frames' pixels
    EXPECT_EQ(io::read_png(set / "orbit.frame-2.png"),
              io::read_png(dir / "frames/frame_00002.png"));
    EXPECT_EQ(io::read_png(set / "orbit.frame-5.png"),
              io::read_png(dir / "frames/frame_00005.png"));
    EXPECT_FALSE(fs::exists(set / "orbit.frame-1.png"));
    EXPECT_FALSE(fs::exists(set / "some.frame-1.png"));
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    orbit: pixel hashes match: 6 checked frames of 6"));

    // another scheme: every frame differs; keyframes are compared and keep a diff
    write_orbit(dir / "orbit.toml", "symplectic-euler");
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("FAIL    orbit: 6 of 6 checked frames of 6 differ; first frame 1: "
                                 "pixel hash differs (no keyframe image to compare)"));
    EXPECT_THAT(r.out, HasSubstr("fails: frame 2: "));
    EXPECT_THAT(r.out, HasSubstr("fails: frame 1: pixel hash differs"));
    r = run("animate " + q(dir / "orbit.toml") + " -o " + q(dir / "frames2") +
            " --format frames --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (int k = 1; k <= 6; ++k) {
        const std::string n = std::to_string(k);
        EXPECT_EQ(io::read_png(dir / "r" / ("orbit.frame-" + n + ".actual.png")),
                  io::read_png(dir / "frames2" / ("frame_0000" + n + ".png")))
            << "frame " << k;
        EXPECT_EQ(fs::exists(dir / "r" / ("orbit.frame-" + n + ".diff.png")), k == 2 || k == 5);
    }
    const golden::FrameHashes actual =
        golden::parse_frame_hashes(read_text(dir / "r/orbit.actual.frames.sha256"), "actual");
    EXPECT_EQ(actual.hashes.at(3), sha256sum_of_pixels(dir / "frames2/frame_00003.png", dir));
    // report.html: the strip marks the failed frames; report.json lists them
    const std::string html = read_text(dir / "r/report.html");
    EXPECT_THAT(html, HasSubstr("<div class=\"strip\" data-frame-count=\"6\"><span>frames (6 "
                                "checked of 6, 6 failed):</span>"));
    EXPECT_THAT(html, HasSubstr("class=\"frame failed key shown\" data-frame=\"2\""));
    EXPECT_THAT(html, HasSubstr("<div data-frame=\"5\"><img alt=\"frame 5 expected\""));
    const nlohmann::json j = nlohmann::json::parse(read_text(dir / "r/report.json"));
    EXPECT_EQ(j["cases"][0]["frames"]["count"], 6);
    EXPECT_EQ(j["cases"][0]["frames"]["checked"].size(), 6u);
    EXPECT_EQ(j["cases"][0]["frames"]["checked"][1]["keyframe"], true);
    EXPECT_EQ(j["cases"][0]["frames"]["checked"][1]["passed"], false);
    // approve writes the hash file and the changed keyframes
    r = run("golden approve " + q(dir / "r") + " orbit");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("orbit.frame-5.png"));
    EXPECT_EQ(read_text(set / "orbit.frames.sha256"),
              read_text(dir / "r/orbit.actual.frames.sha256"));
    EXPECT_EQ(io::read_png(set / "orbit.frame-5.png"),
              io::read_png(dir / "frames2/frame_00005.png"));
    // --update changed rewrites the other one; then both pass
    r = run(golden_run + " --update changed");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    orbit: pixel hashes match"));
    EXPECT_THAT(r.out,
                HasSubstr("UPDATED some: baseline rewritten (was: 3 of 3 checked frames of 6 "
                          "differ"));
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_FALSE(fs::exists(dir / "r/orbit.actual.frames.sha256"));
    EXPECT_FALSE(fs::exists(dir / "r/orbit.frame-2.actual.png"));
    // prune keeps the hash files and the keyframes
    r = run("golden prune " + q(dir / "m.toml") + " --dry-run");
    EXPECT_THAT(r.out, HasSubstr("golden prune: 0 unused")) << r.out;
}

TEST(FramesCases, AStreamedDensityScenesFramesAreAnimatesFrames) {
    // a scene whose runs only a density panel reads streams in the golden run as in animate
    // (no trajectory): its frames case and its `frame = K` case are animate's frames
    const fs::path dir = test::scratch_dir("golden-frames-density");
    std::ofstream(dir / "density.toml")
        << "[figure]\nwidth = 420\nheight = 300\n[initial]\nkind = \"disk\"\nn = 1500\n"
           "q0 = 1\nv0 = 0\nradius = 0.3\n[model]\nk = 4\n[sim]\nschemes = "
           "[\"forward-euler\"]\ndt = 0.05\nduration = 3\n[[panel]]\nkind = \"phase\"\n"
           "draw = \"density\"\ndensity = \"time\"\nx_limits = [-1.6, 1.6]\ny_limits = [-3.2, "
           "3.2]\n"
           "equal_aspect = false\n[animation]\nfps = 2\nframes = 6\n";
    std::ofstream(dir / "m.toml")
        << "baselines = \"baselines\"\n[[case]]\nname = \"dens\"\nscene = \"density.toml\"\n"
           "frames = \"all\"\nkeyframes = [2, 5]\n"
           "[[case]]\nname = \"one\"\nscene = \"density.toml\"\nframe = 4\n";
    const std::string golden_run = "golden run " + q(dir / "m.toml") + " --report " + q(dir / "r");
    auto r = run(golden_run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    r = run("animate " + q(dir / "density.toml") + " -o " + q(dir / "frames") +
            " --format frames --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const fs::path set = fs::directory_iterator(dir / "baselines")->path();
    const golden::FrameHashes all =
        golden::parse_frame_hashes(read_text(set / "dens.frames.sha256"), "dens");
    ASSERT_EQ(all.hashes.size(), 6u);
    for (int k = 1; k <= 6; ++k) {
        const fs::path png = dir / "frames" / ("frame_0000" + std::to_string(k) + ".png");
        EXPECT_EQ(all.hashes.at(k), sha256sum_of_pixels(png, dir)) << "frame " << k;
    }
    EXPECT_EQ(io::read_png(set / "dens.frame-2.png"), io::read_png(dir / "frames/frame_00002.png"));
    EXPECT_EQ(io::read_png(set / "dens.frame-5.png"), io::read_png(dir / "frames/frame_00005.png"));
    EXPECT_EQ(io::read_png(set / "one.png"), io::read_png(dir / "frames/frame_00004.png"));
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    dens: pixel hashes match: 6 checked frames of 6"));
}

TEST(FramesCases, EveryFailingFrameKeepsItsActualImageBeyondTheListedOnes) {
    // 30 frames that all change: the details name the first 24 (kMaxListedFrames), but each of
    // the 30 keeps NAME.frame-K.actual.png, the frame's own pixels, and its image in the strip
    const fs::path dir = test::scratch_dir("golden-frames-keep-all");
    constexpr int kFrames = 30;
    const auto frame = [](int k, std::uint8_t green) {
        return io::Image(8, 6, {std::uint8_t(8 * k), green, 40, 255});
    };
    const auto write_frames = [&](std::uint8_t green) {
        fs::remove_all(dir / "src");
        fs::create_directories(dir / "src");
        for (int k = 1; k <= kFrames; ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "f%03d.png", k);
            io::write_png(dir / "src" / name, frame(k, green));
        }
    };
    std::ofstream(dir / "m.toml")
        << "[[case]]\nname = \"many\"\ncommand = \"cp src/*.png {out}/\"\n"
           "output = \"frames\"\nframes = \"all\"\n";
    const std::string golden_run = "golden run " + q(dir / "m.toml") + " --report " + q(dir / "r");
    write_frames(0);
    auto r = run(golden_run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    write_frames(9);
    r = run(golden_run);
    ASSERT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("FAIL    many: 30 of 30 checked frames of 30 differ"));
    EXPECT_THAT(r.out, HasSubstr("fails: frame 24: pixel hash differs"));
    EXPECT_THAT(r.out, Not(HasSubstr("fails: frame 25:")));
    EXPECT_THAT(r.out, HasSubstr("fails: more frames (the report's frame strip lists all)"));
    const std::string html = read_text(dir / "r/report.html");
    for (int k = 1; k <= kFrames; ++k) {
        const fs::path kept = dir / "r" / ("many.frame-" + std::to_string(k) + ".actual.png");
        ASSERT_TRUE(fs::exists(kept)) << kept;
        EXPECT_EQ(io::read_png(kept), frame(k, 9)) << "frame " << k;
        EXPECT_THAT(html, HasSubstr("<div data-frame=\"" + std::to_string(k) +
                                    "\"><img alt=\"frame " + std::to_string(k) + " actual\""));
    }
    // approve takes the kept hash file; the next run passes and the kept frames go
    r = run("golden approve " + q(dir / "r") + " many");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_FALSE(fs::exists(dir / "r/many.frame-30.actual.png"));
}

TEST(FramesCases, AnAnimationFromFewerFramesFailsNamingTheCount) {
    const fs::path dir = test::scratch_dir("golden-frames-count");
    write_orbit(dir / "orbit.toml", "forward-euler");
    std::ofstream(dir / "m.toml") << "[[case]]\nname = \"orbit\"\nscene = \"orbit.toml\"\n"
                                     "frames = \"all\"\n[[case]]\nname = \"late\"\n"
                                     "scene = \"orbit.toml\"\nframes = [2, 9]\n";
    const std::string golden_run = "golden run " + q(dir / "m.toml") + " --report " + q(dir / "r");
    auto r = run(golden_run + " --update missing");
    ASSERT_EQ(r.exit_code, 1) << r.out;  // no baseline sets: next to the manifest
    EXPECT_TRUE(fs::exists(dir / "orbit.frames.sha256"));
    EXPECT_THAT(r.out, HasSubstr("FAIL    late: frame 9 is beyond the animation's 6 frames"));
    EXPECT_FALSE(fs::exists(dir / "late.frames.sha256"));
    std::string scene = read_text(dir / "orbit.toml");
    scene.replace(scene.find("frames = 6"), 10, "frames = 4");
    std::ofstream(dir / "orbit.toml") << scene;
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("FAIL    orbit: 4 frames, the baseline has 6"));
}

bool have_ffmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

TEST(FramesCases, CommandsWriteAGifAFolderOfFramesOrAnMp4) {
    if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg";
    const fs::path dir = test::scratch_dir("golden-frames-commands");
    write_orbit(dir / "orbit.toml", "forward-euler");
    const std::string animate =
        "command = [\"{phasespace}\", \"animate\", \"orbit.toml\", \"-o\", \"{out}\", \"--quiet\"";
    std::ofstream(dir / "m.toml")
        << "baselines = \"b\"\n"
           "[[case]]\nname = \"scene\"\nscene = \"orbit.toml\"\nframes = \"all\"\nkeyframes = [3]\n"
           "[[case]]\nname = \"folder\"\n"
        << animate
        << ", \"--format\", \"frames\"]\n"
           "output = \"frames\"\nframes = \"2:\"\n"
           "[[case]]\nname = \"gif\"\n"
        << animate
        << "]\noutput = \"gif\"\nframes = \"all\"\n"
           "[[case]]\nname = \"mp4\"\n"
        << animate << "]\noutput = \"mp4\"\nframes = \"all\"\n";
    const std::string golden_run = "golden run " + q(dir / "m.toml") + " --report " + q(dir / "r");
    auto r = run(golden_run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const fs::path set = fs::directory_iterator(dir / "b")->path();
    const auto hashes = [&](const std::string& name) {
        return golden::parse_frame_hashes(read_text(set / (name + ".frames.sha256")), name).hashes;
    };
    // the folder's and the GIF's frames are the scene's pixels (a 6-frame GIF of few colours)
    auto scene = hashes("scene");
    EXPECT_EQ(hashes("gif"), scene);
    scene.erase(1);
    EXPECT_EQ(hashes("folder"), scene);
    // the MP4's are lossy: its own hashes, as many
    EXPECT_EQ(hashes("mp4").size(), 6u);
    EXPECT_NE(hashes("mp4").at(3), hashes("scene").at(3));
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    mp4: pixel hashes match: 6 checked frames of 6"));
}

TEST(FramesCases, AnMp4PassesAgainstLosslessKeyframesWithinItsTolerance) {
    if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg";
    // the keyframe images are the scene's own (lossless) frames; the MP4's decoded frames
    // (H.264 ultrafast, yuv420p) differ from them a little: at pixelmatch's threshold 0.1 no
    // pixel differs, at threshold 0 about a fifth do (1553 of 6912 at 96x72, RMS 1.1, SSIM
    // 0.998). The test's tolerance: threshold 0, SSIM >= 0.99 passes; no differing pixel fails
    const fs::path dir = test::scratch_dir("golden-frames-mp4-tolerance");
    write_orbit(dir / "orbit.toml", "forward-euler");
    const auto manifest = [&](const std::string& tolerance) {
        std::ofstream(dir / "m.toml")
            << "[[case]]\nname = \"mp4\"\ncommand = [\"{phasespace}\", \"animate\", "
               "\"orbit.toml\", "
               "\"-o\", \"{out}\", \"--quiet\"]\noutput = \"mp4\"\nframes = [3]\nkeyframes = [3]\n"
            << tolerance;
    };
    auto r = run("animate " + q(dir / "orbit.toml") + " -o " + q(dir / "frames") +
                 " --format frames --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    fs::copy_file(dir / "frames/frame_00003.png", dir / "mp4.frame-3.png");
    std::ofstream(dir / "mp4.frames.sha256") << "count 6\n3 " << std::string(64, '0') << "\n";
    const std::string golden_run = "golden run " + q(dir / "m.toml") + " --report " + q(dir / "r");
    manifest("threshold = 0\nmin_ssim = 0.99\nmax_diff_ratio = 1\n");
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    mp4: within tolerance: 1 checked frame of 6"));
    manifest("threshold = 0\nmax_diff_pixels = 0\n");
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("fails: frame 3: "));
    EXPECT_THAT(r.out, HasSubstr("differing pixels > --max-diff-pixels 0"));
    manifest("threshold = 0\nmin_ssim = 0.9999\nmax_diff_ratio = 1\n");
    r = run(golden_run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("SSIM"));
    EXPECT_TRUE(fs::exists(dir / "r/mp4.frame-3.diff.png"));
}

TEST(CompareVideos, TwoMp4sAreComparedFrameByFrameAsTheirDecodedPngsAre) {
    if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg";
    const fs::path dir = test::scratch_dir("compare-mp4");
    write_orbit(dir / "a.toml", "forward-euler");
    write_orbit(dir / "b.toml", "symplectic-euler");
    for (const char* n : {"a", "b"}) {
        const auto r = run("animate " + q(dir / (std::string(n) + ".toml")) + " -o " +
                           q(dir / (std::string(n) + ".mp4")) + " --quiet");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        // the independent decode: ffmpeg's own PNGs of every frame
        fs::create_directories(dir / (std::string(n) + "-png"));
        ASSERT_EQ(std::system(("ffmpeg -v error -i " + q(dir / (std::string(n) + ".mp4")) +
                               " -fps_mode passthrough -pix_fmt rgba " +
                               q(dir / (std::string(n) + "-png") / "f%03d.png"))
                                  .c_str()),
                  0);
    }
    auto r = run("compare " + q(dir / "a.mp4") + " " + q(dir / "a.mp4"));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_THAT(r.out, HasSubstr("match: "));
    EXPECT_THAT(r.out, HasSubstr("(video, 96x72, 6 frames, expected 6)"));
    EXPECT_THAT(r.out, HasSubstr("frame 6: 0 differing pixels, 0 anti-aliased, SSIM 1, identical"));
    r = run("compare " + q(dir / "a.mp4") + " " + q(dir / "b.mp4") + " --json --diff " +
            q(dir / "d.png"));
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    const nlohmann::json v = nlohmann::json::parse(r.out);
    r = run("compare " + q(dir / "a-png") + " " + q(dir / "b-png") + " --json");
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    const nlohmann::json p = nlohmann::json::parse(r.out);
    EXPECT_EQ(v["animation"], "video");
    EXPECT_EQ(v["frames_compared"], 6);
    ASSERT_EQ(p["frames_compared"], 6);
    for (int k = 0; k < 6; ++k) {
        EXPECT_EQ(v["frames"][k]["diff_pixels"], p["frames"][k]["diff_pixels"])
            << "frame " << k + 1;
    }
    EXPECT_GT(v["worst_diff_pixels"].get<long long>(), 0);
    EXPECT_EQ(v["worst_frame"], p["worst_frame"]);
    EXPECT_TRUE(fs::exists(dir / "d.png"));
    // a video against a GIF: usage error; no ffmpeg on PATH: exit 5, saying so
    r = run("compare " + q(dir / "a.mp4") + " " + q(dir / "a.toml"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("is a video and the other is not"));
    const fs::path empty = dir / "empty-path";
    fs::create_directories(empty);
    const std::string no_ffmpeg = "PATH=" + q(empty) + " '" + std::string(PHASESPACE_EXE) +
                                  "' compare " + q(dir / "a.mp4") + " " + q(dir / "b.mp4");
    const int status = std::system((no_ffmpeg + " 2>" + q(dir / "err")).c_str());
    EXPECT_EQ(WEXITSTATUS(status), 5);
    EXPECT_THAT(read_text(dir / "err"),
                HasSubstr("phasespace: error: cannot read video '" + (dir / "a.mp4").string() +
                          "': ffmpeg is not on PATH"));
    // not a video: exit 3 naming the file
    std::ofstream(dir / "bad.mp4") << "not a video";
    r = run("compare " + q(dir / "bad.mp4") + " " + q(dir / "a.mp4"));
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr("cannot read video '" + (dir / "bad.mp4").string() + "'"));
}

}  // namespace
}  // namespace phasespace

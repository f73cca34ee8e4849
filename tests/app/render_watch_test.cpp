// `phasespace render --watch` run as a user runs it: a child process watching a scene while the
// test saves it the ways editors do; every re-render must equal a one-shot `render`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "fault_util.h"

namespace phasespace {
namespace {

using test::read_text;
using ::testing::HasSubstr;

/// A small scene: one scheme, a `width` x 120 figure.
std::string scene_text(int width, const std::string& scheme = "forward-euler") {
    return "[figure]\nwidth = " + std::to_string(width) + "\nheight = 120\n[sim]\nschemes = [\"" +
           scheme + "\"]\ndt = 0.02\nsteps = 300\n";
}

void write_in_place(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;  // IN_CLOSE_WRITE
}

/// As vim, emacs and VS Code save: a new file beside it, renamed over it (IN_MOVED_TO).
void write_by_rename(const std::filesystem::path& path, const std::string& text) {
    const auto fresh = path.parent_path() / (path.filename().string() + ".new");
    std::ofstream(fresh, std::ios::binary) << text;
    std::filesystem::rename(fresh, path);
}

/// The bytes a one-shot `render` writes for `text` (saved as `name` in a folder of its own).
std::string one_shot(const std::string& text, const std::string& name, const std::string& tag,
                     const std::vector<std::string>& flags = {}) {
    const auto dir = test::scratch_dir("watch-reference-" + tag);
    std::ofstream(dir / name, std::ios::binary) << text;
    std::vector<std::string> args = {"render", name, "-o", "ref.png"};
    args.insert(args.end(), flags.begin(), flags.end());
    const test::Outcome r = test::run_to_end(args, dir, dir / "logs");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return read_text(dir / "ref.png");
}

int count_of(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
        ++n;
    return n;
}

/// A watch on `scene` in `dir`, output into dir/out; stopped with SIGINT at the end of a test.
class Watch {
  public:
    Watch(const std::filesystem::path& dir, const std::vector<std::string>& extra = {})
        : dir_(dir) {
        std::vector<std::string> args = {"render", "--watch", "orbit.toml", "-o", "out"};
        args.insert(args.end(), extra.begin(), extra.end());
        child_ = test::spawn_phasespace(args, dir, dir / "logs");
    }
    ~Watch() {
        if (!ended_) stop();
    }
    std::string out() const { return read_text(child_.out); }
    std::string err() const { return read_text(child_.err); }
    std::string png() const { return read_text(dir_ / "out" / "orbit.png"); }
    /// Waits until `n` renders have been reported.
    bool renders(int n) const {
        return test::eventually([&] { return count_of(out(), " rendered ") >= n; });
    }
    /// Waits until the output PNG holds `bytes`.
    bool shows(const std::string& bytes) const {
        return test::eventually([&] { return png() == bytes; });
    }
    bool alive() const { return ::waitpid(child_.pid, nullptr, WNOHANG) == 0; }
    test::Outcome stop(int sig = SIGINT) {
        ::kill(child_.pid, sig);
        ended_ = true;
        return test::wait_for(child_);
    }

  private:
    std::filesystem::path dir_;
    test::Child child_;
    bool ended_ = false;
};

TEST(RenderWatch, RendersAgainOnSavesInPlaceAndByRenameAsAOneShotRenderWould) {
    const auto dir = test::scratch_dir("watch-saves");
    write_in_place(dir / "orbit.toml", scene_text(160));
    Watch watch(dir);
    ASSERT_TRUE(watch.renders(1)) << watch.err();
    EXPECT_EQ(watch.png(), one_shot(scene_text(160), "orbit.toml", "saves-0"));

    const std::string in_place = scene_text(176, "heun");
    write_in_place(dir / "orbit.toml", in_place);
    const std::string expected_in_place = one_shot(in_place, "orbit.toml", "saves-1");
    ASSERT_TRUE(watch.shows(expected_in_place)) << watch.out() << watch.err();

    const std::string renamed = scene_text(192, "symplectic-euler");
    write_by_rename(dir / "orbit.toml", renamed);
    const std::string expected_renamed = one_shot(renamed, "orbit.toml", "saves-2");
    ASSERT_NE(expected_renamed, expected_in_place);
    ASSERT_TRUE(watch.shows(expected_renamed)) << watch.out() << watch.err();

    // deleted and written anew (IN_CREATE, then IN_CLOSE_WRITE)
    const std::string recreated = scene_text(208, "rk4");
    std::filesystem::remove(dir / "orbit.toml");
    write_in_place(dir / "orbit.toml", recreated);
    ASSERT_TRUE(watch.shows(one_shot(recreated, "orbit.toml", "saves-3")))
        << watch.out() << watch.err();

    // a file of another name in the folder is not the scene
    const int renders = count_of(watch.out(), " rendered ");
    write_in_place(dir / "other.toml", scene_text(300));
    write_in_place(dir / "orbit.toml.swp", "x");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(count_of(watch.out(), " rendered "), renders);

    for (const std::string& line : test::lines_of(watch.out())) {
        EXPECT_THAT(line,
                    ::testing::MatchesRegex(
                        "phasespace: [0-9:]+ rendered orbit.toml -> out/orbit.png in [0-9]+ ms"));
    }
}

TEST(RenderWatch, ABrokenSaveIsReportedAndTheNextGoodSaveRendersAgain) {
    const auto dir = test::scratch_dir("watch-broken");
    write_in_place(dir / "orbit.toml", scene_text(160));
    Watch watch(dir);
    ASSERT_TRUE(watch.renders(1)) << watch.err();
    const std::string first = watch.png();

    write_in_place(dir / "orbit.toml", "[sim]\ndt = 0\n");
    ASSERT_TRUE(test::eventually([&] { return watch.err().find("error: ") != std::string::npos; }))
        << watch.err();
    const std::vector<std::string> lines = test::lines_of(watch.err());
    ASSERT_EQ(lines.size(), 2u) << watch.err();  // "watching ...", then the error
    EXPECT_THAT(lines[1], HasSubstr(" error: orbit.toml:2:6: sim.dt: must be > 0, got 0"));
    EXPECT_TRUE(watch.alive());
    EXPECT_EQ(watch.png(), first);  // the last good figure stays

    write_in_place(dir / "orbit.toml", "[figure\n");  // not TOML at all
    ASSERT_TRUE(test::eventually([&] { return test::lines_of(watch.err()).size() == 3; }));
    EXPECT_THAT(test::lines_of(watch.err())[2], HasSubstr(" error: orbit.toml:1:8: "));

    // an error quoting a 1 MB value is still one bounded line
    write_in_place(dir / "orbit.toml",
                   "[sim]\nschemes = [\"" + std::string(std::size_t{1} << 20, 'x') + "\"]\n");
    ASSERT_TRUE(test::eventually([&] { return test::lines_of(watch.err()).size() == 4; }))
        << watch.err().size();
    EXPECT_THAT(test::lines_of(watch.err())[3], HasSubstr(" error: orbit.toml:2:"));
    EXPECT_LT(test::lines_of(watch.err())[3].size(), 4200u);

    const std::string good = scene_text(200, "backward-euler");
    write_by_rename(dir / "orbit.toml", good);
    ASSERT_TRUE(watch.shows(one_shot(good, "orbit.toml", "broken"))) << watch.err();
    EXPECT_EQ(count_of(watch.out(), " rendered "), 2);
}

TEST(RenderWatch, SigintAndSigtermEndItWithZeroAndNoTemporaryFiles) {
    for (const int sig : {SIGINT, SIGTERM}) {
        const auto dir = test::scratch_dir("watch-signal-" + std::to_string(sig));
        write_in_place(dir / "orbit.toml", scene_text(160));
        Watch watch(dir);
        ASSERT_TRUE(watch.renders(1)) << watch.err();
        const test::Outcome r = watch.stop(sig);
        EXPECT_FALSE(r.signalled);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_THAT(
            test::lines_of(r.err).back(),
            HasSubstr(sig == SIGINT ? "stopped watching (SIGINT)" : "stopped watching (SIGTERM)"));
        EXPECT_EQ(test::all_files(dir / "out"), std::vector<std::string>{"orbit.png"});
        EXPECT_EQ(test::all_files(dir),
                  (std::vector<std::string>{"logs", "logs/stderr", "logs/stdout", "orbit.toml",
                                            "out", "out/orbit.png"}));
    }
}

TEST(RenderWatch, AChangedShaderInTheShaderDirRendersAgainAndABrokenOneIsReported) {
    const auto dir = test::scratch_dir("watch-shaders");
    const auto shaders = dir / "shaders";
    std::filesystem::copy(std::filesystem::path(PHASESPACE_SOURCE_DIR) / "shaders", shaders);
    write_in_place(dir / "orbit.toml", scene_text(160));
    Watch watch(dir, {"--shader-dir", "shaders"});
    ASSERT_TRUE(watch.renders(1)) << watch.err();
    EXPECT_EQ(watch.png(), one_shot(scene_text(160), "orbit.toml", "shaders"));

    const std::string fill = read_text(shaders / "fill.frag");
    write_in_place(shaders / "fill.frag", fill + "\n#error broken on purpose\n");
    ASSERT_TRUE(test::eventually([&] { return watch.err().find("error: ") != std::string::npos; }))
        << watch.err();
    EXPECT_THAT(watch.err(), HasSubstr("shaders/fill.frag: GLSL compile error"));
    EXPECT_EQ(test::lines_of(watch.err()).size(), 2u) << watch.err();

    write_by_rename(shaders / "fill.frag", fill);
    ASSERT_TRUE(watch.renders(2)) << watch.err();
    EXPECT_EQ(watch.png(), one_shot(scene_text(160), "orbit.toml", "shaders"));
}

TEST(RenderWatch, AWatchedFolderThatIsRemovedEndsTheWatchAsAnUnreadableInput) {
    const auto dir = test::scratch_dir("watch-folder-removed");
    std::filesystem::create_directories(dir / "scenes");
    write_in_place(dir / "scenes" / "orbit.toml", scene_text(160));
    const test::Child child = test::spawn_phasespace(
        {"render", "--watch", "scenes/orbit.toml", "-o", "out"}, dir, dir / "logs");
    ASSERT_TRUE(test::eventually([&] { return count_of(read_text(child.out), " rendered ") >= 1; }))
        << read_text(child.err);
    std::filesystem::remove_all(dir / "scenes");
    const test::Outcome r = test::wait_for(child);
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr("the folder 'scenes' was removed or moved; stopped watching"));
    EXPECT_EQ(test::line_count(r.err), 2) << r.err;  // "watching 1 scene", then the error
}

TEST(RenderWatch, AMissingSceneOrFolderIsAnUnreadableInput) {
    const auto dir = test::scratch_dir("watch-missing");
    test::Outcome r = test::run_to_end({"render", "--watch", "nope.toml"}, dir, dir / "logs");
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_THAT(r.err, HasSubstr("nope.toml: cannot read the scene file (No such file"));
    EXPECT_EQ(test::line_count(r.err), 1);
    std::filesystem::create_directories(dir / "folder.toml");
    r = test::run_to_end({"render", "--watch", "folder.toml"}, dir, dir / "logs");
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_THAT(r.err, HasSubstr("folder.toml: cannot read the scene file (it is a folder)"));
}

}  // namespace
}  // namespace phasespace

// Baseline sets per rendering environment, hash baselines and `golden prune`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "../app/cli_test.h"
#include "core/sha256.h"
#include "golden/baselines.h"
#include "golden/manifest.h"
#include "io/png.h"

namespace phasespace::golden {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string()).push_back('\'');
    return s;
}

test::CommandResult golden(const std::string& args) {
    ::unsetenv("CI");
    return test::run_phasespace("golden " + args);
}

Fingerprint mesa(const std::string& backend) {
    return {"0.1.0", backend, "llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile) Mesa 22.3.6",
            "4.50"};
}

TEST(BaselineSets, TheChainGoesFromTheWholeEnvironmentToTheDefaultSet) {
    EXPECT_THAT(
        baseline_set_chain(mesa("osmesa")),
        ElementsAre("llvmpipe-mesa-22.3.6-osmesa", "llvmpipe-mesa-22.3.6", "llvmpipe", "default"));
    EXPECT_EQ(baseline_set_chain(mesa("egl"))[0], "llvmpipe-mesa-22.3.6-egl");
    const Fingerprint nvidia{"0.1.0", "egl", "NVIDIA GeForce RTX 3060/PCIe/SSE2",
                             "4.6.0 NVIDIA 535.54.03", "4.60 NVIDIA"};
    EXPECT_THAT(baseline_set_chain(nvidia),
                ElementsAre("nvidia-gl-4.6.0-nvidia-535.54.03-egl",
                            "nvidia-gl-4.6.0-nvidia-535.54.03", "nvidia", "default"));
    EXPECT_THAT(baseline_set_chain({"0.1.0", "unavailable: no GL", "", "", ""}),
                ElementsAre("nogl", "default"));
}

TEST(BaselineSets, PixelHashIsTheSha256OfTheSizeAndTheRgbaBytes) {
    // Python's hashlib.sha256(struct.pack('>II', w, h) + rgba.tobytes()) of committed images
    EXPECT_EQ(pixel_sha256(io::read_png(std::string(PHASESPACE_SOURCE_DIR) +
                                        "/tests/compare/skimage/one-pixel.a.png")),
              "f43cdc0e4b35067fde5c3efa15718b6ad87d172d3a634bca59c2ba499d669c49");
    EXPECT_EQ(pixel_sha256(io::read_png(std::string(PHASESPACE_SOURCE_DIR) +
                                        "/tests/compare/skimage/alpha.b.png")),
              "2bcef7b97631f9e93655bbbd23d9a23a35ba9a1d0c7cf5ba59c905eb2c35c6c3");
    // the size is part of the hash: 2x1 and 1x2 of the same bytes differ
    const io::Image wide(2, 1, {1, 2, 3, 4}), tall(1, 2, {1, 2, 3, 4});
    EXPECT_NE(pixel_sha256(wide), pixel_sha256(tall));
    const std::vector<std::uint8_t> bytes{0, 0, 0, 2, 0, 0, 0, 1, 1, 2, 3, 4, 1, 2, 3, 4};
    EXPECT_EQ(pixel_sha256(wide), core::sha256_hex(bytes));
}

TEST(BaselineSets, ABadHashFileNamesItsLine) {
    const fs::path dir = test::scratch_dir("golden-sets-bad-hash");
    std::ofstream(dir / "hashes.toml") << "[hashes]\na = \"abc\"\n";
    try {
        (void)read_hashes(dir / "hashes.toml");
        FAIL() << "no error";
    } catch (const ManifestError& e) {
        EXPECT_THAT(e.what(), HasSubstr("hashes.toml:2:5: hashes.a: expected a SHA-256"));
    }
}

void write_scene(const fs::path& path, const std::string& scheme) {
    std::ofstream(path) << "[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = [\"" << scheme
                        << "\"]\ndt = 0.01\nduration = 2\n";
}

/// The one folder under `dir`.
std::vector<std::string> folders(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.is_directory()) out.push_back(e.path().filename().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

TEST(BaselineSets, NewBaselinesGoToTheEnvironmentsSetAndADefaultSetIsTheFallback) {
    const fs::path dir = test::scratch_dir("golden-sets-run");
    write_scene(dir / "a.toml", "forward-euler");
    write_scene(dir / "b.toml", "backward-euler");
    std::ofstream(dir / "manifest.toml")
        << "baselines = \"sets\"\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\n"
           "[[case]]\nname = \"b\"\nscene = \"b.toml\"\n";
    const std::string run = "run " + q(dir / "manifest.toml") + " --report " + q(dir / "report");
    auto r = golden(run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const std::vector<std::string> sets = folders(dir / "sets");
    ASSERT_EQ(sets.size(), 1u);
    const std::string key = sets[0];
    EXPECT_NE(key, "default");
    EXPECT_THAT(r.out, HasSubstr("WROTE   a: baseline written (it was missing)"));
    EXPECT_THAT(r.out, HasSubstr("[baselines " + key + "]"));
    EXPECT_TRUE(fs::is_regular_file(dir / "sets" / key / "a.png"));
    EXPECT_TRUE(fs::is_regular_file(dir / "sets" / key / "fingerprint.toml"));
    // the baseline is what `render` writes
    const auto rendered =
        test::run_phasespace("render " + q(dir / "a.toml") + " -o " + q(dir / "a-rendered.png"));
    ASSERT_EQ(rendered.exit_code, 0);
    EXPECT_EQ(test::read_text(dir / "sets" / key / "a.png"),
              test::read_text(dir / "a-rendered.png"));

    // the set renamed to the default one: every case falls back to it, and says so
    fs::rename(dir / "sets" / key, dir / "sets" / "default");
    r = golden(run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    a: identical bytes"));
    EXPECT_THAT(r.out, HasSubstr("[baselines default, a fallback of " + key + "]"));

    // a changed figure fails against the default set; --update changed writes the
    // environment's own set and leaves the default set alone
    const std::string old_default_b = test::read_text(dir / "sets" / "default" / "b.png");
    write_scene(dir / "b.toml", "symplectic-euler");
    r = golden(run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("FAIL    b:"));
    r = golden(run + " --update changed");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("UPDATED b: baseline rewritten"));
    EXPECT_TRUE(fs::is_regular_file(dir / "sets" / key / "b.png"));
    EXPECT_FALSE(fs::exists(dir / "sets" / key / "a.png"));
    EXPECT_EQ(test::read_text(dir / "sets" / "default" / "b.png"), old_default_b);
    r = golden(run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    a: identical bytes (")) << r.out;
    EXPECT_THAT(r.out, HasSubstr("[baselines default, a fallback of " + key + "]"));
    EXPECT_THAT(r.out, HasSubstr("[baselines " + key + "]"));
}

TEST(BaselineSets, AHashBaselineStoresNoImageAndFallsBackToOneWhenPresent) {
    const fs::path dir = test::scratch_dir("golden-sets-hash");
    write_scene(dir / "a.toml", "forward-euler");
    std::ofstream(dir / "manifest.toml")
        << "baselines = \"sets\"\n[defaults]\nstore = \"hash\"\nmax_diff_pixels = 100000\n"
           "[[case]]\nname = \"a\"\nscene = \"a.toml\"\n";
    const std::string run = "run " + q(dir / "manifest.toml") + " --report " + q(dir / "report");
    auto r = golden(run + " --update missing");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const std::string key = folders(dir / "sets").at(0);
    EXPECT_FALSE(fs::exists(dir / "sets" / key / "a.png"));
    const auto rendered =
        test::run_phasespace("render " + q(dir / "a.toml") + " -o " + q(dir / "a-rendered.png"));
    ASSERT_EQ(rendered.exit_code, 0);
    const Hashes hashes = read_hashes(dir / "sets" / key / "hashes.toml");
    ASSERT_EQ(hashes.count("a"), 1u);
    EXPECT_EQ(hashes.at("a"), pixel_sha256(io::read_png(dir / "a-rendered.png")));
    r = golden(run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    a: pixel hash matches"));
    // another image: the hash alone cannot say how far off it is, so the case fails...
    write_scene(dir / "a.toml", "backward-euler");
    r = golden(run);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr("FAIL    a: pixel hash differs from the baseline's (no image"));
    // ...unless the set also holds the image: then it is compared within the tolerance
    fs::copy_file(dir / "a-rendered.png", dir / "sets" / key / "a.png");
    r = golden(run);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr("PASS    a: within tolerance"));
    // stored as an image again: the rewrite drops the stale hash
    std::ofstream(dir / "manifest.toml")
        << "baselines = \"sets\"\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\n";
    r = golden(run + " --update all");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(read_hashes(dir / "sets" / key / "hashes.toml").count("a"), 0u);
    EXPECT_TRUE(fs::is_regular_file(dir / "sets" / key / "a.png"));
}

TEST(BaselineSets, PruneListsAndRemovesWhatNoCaseUses) {
    const fs::path dir = test::scratch_dir("golden-sets-prune");
    fs::create_directories(dir / "sets" / "default" / "sub");
    fs::create_directories(dir / "sets" / "other");
    for (const char* f : {"default/a.png", "default/old.png", "default/sub/b.png", "other/a.png",
                          "other/gone.png"}) {
        std::ofstream(dir / "sets" / f) << "png";
    }
    std::ofstream(dir / "sets" / "default" / "hashes.toml")
        << "[hashes]\na = \"" << std::string(64, 'a') << "\"\nzzz = \"" << std::string(64, 'b')
        << "\"\n";
    std::ofstream(dir / "sets" / "default" / "notes.txt") << "kept";
    std::ofstream(dir / "manifest.toml")
        << "baselines = \"sets\"\n[[case]]\nname = \"a\"\ncommand = \"cp x {out}\"\n"
           "[[case]]\nname = \"b\"\nscene = \"b.toml\"\nbaseline = \"sub/b.png\"\n";
    auto r = golden("prune " + q(dir / "manifest.toml") + " --dry-run");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out,
              "unused  sets/default/old.png\nunused  sets/default/hashes.toml: zzz\n"
              "unused  sets/other/gone.png\n"
              "golden prune: 3 unused (nothing removed: --dry-run)\n");
    EXPECT_TRUE(fs::exists(dir / "sets" / "default" / "old.png"));
    r = golden("prune " + q(dir / "manifest.toml"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("removed sets/other/gone.png\ngolden prune: 3 removed\n"));
    EXPECT_FALSE(fs::exists(dir / "sets" / "default" / "old.png"));
    EXPECT_FALSE(fs::exists(dir / "sets" / "other" / "gone.png"));
    for (const char* f :
         {"default/a.png", "default/sub/b.png", "other/a.png", "default/notes.txt"}) {
        EXPECT_TRUE(fs::exists(dir / "sets" / f)) << f;
    }
    EXPECT_EQ(read_hashes(dir / "sets" / "default" / "hashes.toml").size(), 1u);
    // nothing left to prune
    r = golden("prune " + q(dir / "manifest.toml"));
    EXPECT_EQ(r.out, "golden prune: 0 removed\n");
}

TEST(BaselineSets, ManifestKeysOfTheSetsAreValidated) {
    const auto fails = [](const std::string& text, const std::string& message) {
        try {
            (void)parse_manifest(text, "m.toml");
            ADD_FAILURE() << "no error for " << text;
        } catch (const ManifestError& e) {
            EXPECT_THAT(e.what(), HasSubstr(message)) << text;
        }
    };
    fails("[[case]]\nname = \"a\"\nscene = \"a.toml\"\nstore = \"hash\"\n",
          "m.toml:4:9: case[0].store: hash baselines need the top-level 'baselines' folder");
    fails("baselines = \"b\"\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\nstore = \"png\"\n",
          "case[0].store: 'png' is not one of image|hash|both");
    fails(
        "baselines = \"b\"\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\nbaseline = \"../x.png\"\n",
        "case[0].baseline: with 'baselines', a path inside the set folder");
    fails(
        "baselines = \"b\"\nfingerprint = \"f.toml\"\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\n",
        "m.toml:2:15: fingerprint: with 'baselines', each set keeps its own fingerprint.toml");
    const Manifest m = parse_manifest(
        "baselines = \"b\"\n[[case]]\nname = \"a\"\nscene = \"a.toml\"\nstore = \"both\"\n",
        "dir/m.toml");
    EXPECT_EQ(m.baselines, fs::path("dir/b"));
    EXPECT_EQ(m.cases[0].store, Store::both);
    EXPECT_EQ(m.cases[0].baseline_file, fs::path("a.png"));
}

TEST(BaselineSets, PruneWithoutSetsIsAUsageError) {
    const fs::path dir = test::scratch_dir("golden-sets-prune-none");
    std::ofstream(dir / "manifest.toml") << "[[case]]\nname = \"a\"\nscene = \"a.toml\"\n";
    const auto r = golden("prune " + q(dir / "manifest.toml"));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr("no 'baselines' folder"));
}

}  // namespace
}  // namespace phasespace::golden

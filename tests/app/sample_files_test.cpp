// `simulate --format csv|npy|hdf5`, `--springs A:B` shards and `merge`, run as a user would:
// NPY and HDF5 read back with Debian's numpy and h5py (tests/app/read_samples.py) equal the CSV
// of the same run value for value; the bytes do not depend on the thread count; the shards of
// a run, run 4-way through GNU parallel, concatenate (CSV of one run) or merge to the whole
// run's file byte for byte; the runs are streamed (peak RSS far below the whole trajectory).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fault_util.h"

namespace phasespace {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kExe = std::string("'") + PHASESPACE_EXE + "'";
const std::string kReader =
    std::string("/usr/bin/python3 '") + PHASESPACE_SOURCE_DIR + "/tests/app/read_samples.py'";

/// A run with 3 schemes x 2 dt values x 2 k values x a ring of 5, recorded every 3rd step and
/// the last, with c > 0 on some springs: 8 samples.
const std::string kRun =
    "simulate -s forward-euler,backward-euler,rk4 --dt 0.01,0.13 --k 50,100 --c 0,0.5 "
    "--ensemble ring:5:0.5 --steps 19 --every 3";

std::string q(const std::filesystem::path& p) {
    std::string out = "'";  // piecewise: GCC 12 warns falsely (-Wrestrict) on "x" + string
    out += p.string();
    return out + "'";
}

/// Runs a shell command in `dir`, its output captured in dir/.capture.
test::CommandResult in_dir(const std::string& cmd, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir / ".capture");
    return test::run_shell(std::string("cd ") + q(dir) + " && { " + cmd + "; }", dir / ".capture");
}

/// Runs a shell command in `dir`; fails the test when it does not exit 0.
test::CommandResult sh(const std::string& cmd, const std::filesystem::path& dir) {
    const auto r = in_dir(cmd, dir);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.err << r.out;
    return r;
}

std::string bytes(const std::filesystem::path& p) { return test::read_text(p); }

TEST(SampleFiles, NpyReadsBackEqualToTheCsv) {
    const auto dir = test::scratch_dir("samples-npy");
    sh(kExe + " " + kRun + " -o run.csv", dir);
    sh(kExe + " " + kRun + " -o run.npy", dir);
    const auto r = sh(kReader + " npy run.csv run.npy", dir);
    // 3 x 2 runs x 20 springs x 8 samples (0, 3, ..., 18, 19)
    EXPECT_EQ(r.out, "equal 960 rows\n");
    // --format npy to standard output: the same bytes
    sh(kExe + " " + kRun + " --format npy > stdout.npy", dir);
    EXPECT_TRUE(bytes(dir / "stdout.npy") == bytes(dir / "run.npy"));
    // the header: NumPy 1.0, padded to 64 bytes
    const std::string npy = bytes(dir / "run.npy");
    EXPECT_EQ(npy.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
    const std::size_t header =
        10 + static_cast<unsigned char>(npy[8]) + 256 * static_cast<unsigned char>(npy[9]);
    EXPECT_EQ(header % 64, 0u);
    EXPECT_EQ(npy.size(), header + 960 * 88);
}

TEST(SampleFiles, Hdf5ReadsBackEqualToTheCsv) {
    const auto dir = test::scratch_dir("samples-hdf5");
    sh(kExe + " " + kRun + " -o run.csv", dir);
    sh(kExe + " " + kRun + " -o run.h5", dir);
    EXPECT_EQ(sh(kReader + " hdf5 run.csv run.h5", dir).out, "equal 960 rows\n");
    // attributes and columns as h5py sees them
    const auto a = sh(
        "/usr/bin/python3 -c \"import h5py; f = h5py.File('run.h5'); "
        "print(list(f.attrs['scheme']), list(f.attrs['dt']), f.attrs['steps'], f.attrs['every'], "
        "list(f['k'][:4]), list(f['c'][:4]), list(f['step']), f['q'].shape)\"",
        dir);
    EXPECT_EQ(a.out,
              "['forward-euler', 'forward-euler', 'backward-euler', 'backward-euler', 'rk4', "
              "'rk4'] [0.01, 0.13, 0.01, 0.13, 0.01, 0.13] 19 3 [50.0, 50.0, 100.0, 100.0] "
              "[0.0, 0.5, 0.0, 0.5] [0, 3, 6, 9, 12, 15, 18, 19] (6, 20, 8)\n");
}

TEST(SampleFiles, BytesDoNotDependOnThreadsOrRun) {
    const auto dir = test::scratch_dir("samples-determinism");
    for (const char* ext : {"csv", "npy", "h5"}) {
        sh(kExe + " " + kRun + " -j 1 -o one." + ext, dir);
        sh(kExe + " " + kRun + " -j 2 -o two." + ext, dir);
        sh(kExe + " " + kRun + " -j 2 -o three." + ext, dir);
        EXPECT_TRUE(bytes(dir / std::string("one.").append(ext)) ==
                    bytes(dir / std::string("two.").append(ext)))
            << ext;
        EXPECT_TRUE(bytes(dir / std::string("two.").append(ext)) ==
                    bytes(dir / std::string("three.").append(ext)))
            << ext;
    }
}

TEST(SampleFiles, ShardsConcatenateOrMergeToTheWholeRun) {
    const auto dir = test::scratch_dir("samples-shards");
    // one run: the CSV shards concatenate; random initial states keep their values
    const std::string one =
        "simulate -s symplectic-euler --ensemble random:23:7:-1:1:-2:2 "
        "--k log:10:1000:23 --steps 30 --every 4";
    sh(kExe + " " + one + " -o whole.csv", dir);
    sh(kExe + " " + one + " --springs :5 -o a.csv", dir);
    sh(kExe + " " + one + " --springs 5:17 -o b.csv", dir);
    sh(kExe + " " + one + " --springs 17: -o c.csv", dir);
    EXPECT_THAT(bytes(dir / "a.csv"), StartsWith("scheme,"));
    EXPECT_THAT(bytes(dir / "b.csv"), StartsWith("symplectic-euler,0.01,5,0,"));
    EXPECT_TRUE(bytes(dir / "a.csv") + bytes(dir / "b.csv") + bytes(dir / "c.csv") ==
                bytes(dir / "whole.csv"));
    // many runs, every format: merge
    for (const char* ext : {"csv", "npy", "h5"}) {
        const std::string e = ext;
        sh(kExe + " " + kRun + " -o whole." + e, dir);
        sh(kExe + " " + kRun + " --springs 0:7 -o s1." + e, dir);
        sh(kExe + " " + kRun + " --springs 7:8 -o s2." + e, dir);
        sh(kExe + " " + kRun + " --springs 8: -o s3." + e, dir);
        sh(kExe + " merge s1." + e + " s2." + e + " s3." + e + " -o merged." + e, dir);
        EXPECT_TRUE(bytes(dir / ("merged." + e)) == bytes(dir / ("whole." + e))) << e;
        // a merge of the later shards is the run of their slice
        sh(kExe + " " + kRun + " --springs 7: -o tail." + e, dir);
        sh(kExe + " merge s2." + e + " s3." + e + " -o merged-tail." + e, dir);
        EXPECT_TRUE(bytes(dir / ("merged-tail." + e)) == bytes(dir / ("tail." + e))) << e;
    }
}

TEST(SampleFiles, GnuParallelRunsFourShards) {
    const auto dir = test::scratch_dir("samples-parallel");
    ASSERT_EQ(std::system("command -v parallel >/dev/null"), 0)
        << "GNU parallel (Debian: parallel, in scripts/debian-packages.txt) is not installed";
    const std::string run =
        "simulate -s forward-euler,symplectic-euler --ensemble disk:100:0.3 "
        "--steps 200 --every 10";
    for (const char* ext : {"csv", "h5"}) {
        const std::string e = ext;
        sh(kExe + " " + run + " -o whole." + e, dir);
        // {#} is the job's number: shard_1 holds springs 0 to 24, ...
        sh("parallel --will-cite -j 2 " + kExe + " " + run + " --springs {} -o shard_{#}." + e +
               " ::: 0:25 25:50 50:75 75:",
           dir);
        sh(kExe + " merge shard_1." + e + " shard_2." + e + " shard_3." + e + " shard_4." + e +
               " -o merged." + e,
           dir);
        EXPECT_TRUE(bytes(dir / ("merged." + e)) == bytes(dir / ("whole." + e))) << e;
    }
}

TEST(SampleFiles, DensityCountsOfFourSpringShardsSumToTheWholeRunsFigure) {
    // render --springs A:B --density-counts 4-way through GNU parallel, merge --density sums
    // the shards to the whole run's counts byte for byte, and render --density-from draws the
    // whole run's figure from them, byte for byte
    const auto dir = test::scratch_dir("density-parallel");
    ASSERT_EQ(std::system("command -v parallel >/dev/null"), 0)
        << "GNU parallel (Debian: parallel, in scripts/debian-packages.txt) is not installed";
    const std::string scene = std::string("'") + PHASESPACE_SOURCE_DIR +
                              "/assets/scenes/phase-area-density.toml' --set initial.n=4000 "
                              "--set 'panel.0.overlays=[]'";
    sh(kExe + " render " + scene + " -o whole.png", dir);
    sh(kExe + " render " + scene + " --density-counts whole.npy", dir);
    sh("parallel --will-cite -j 2 " + kExe + " render " + scene +
           " --springs {} --density-counts shard_{#}.npy ::: 0:1000 1000:2500 2500:3999 3999:",
       dir);
    sh(kExe + " merge --density shard_1.npy shard_2.npy shard_3.npy shard_4.npy -o sum.npy", dir);
    EXPECT_TRUE(bytes(dir / "sum.npy") == bytes(dir / "whole.npy"));
    EXPECT_FALSE(bytes(dir / "shard_1.npy") == bytes(dir / "whole.npy"));
    sh(kExe + " render " + scene + " --density-from sum.npy -o from.png", dir);
    EXPECT_TRUE(bytes(dir / "from.png") == bytes(dir / "whole.png"));
    // the figure is drawn from the counts given: one shard's differ
    sh(kExe + " render " + scene + " --density-from shard_1.npy -o part.png", dir);
    EXPECT_FALSE(bytes(dir / "part.png") == bytes(dir / "whole.png"));
    // numpy reads the counts as written: the shards' totals sum to the whole's, which counts
    // at most the 3 x 4000 springs
    sh("/usr/bin/python3 -c \"import numpy as n; w = n.load('whole.npy')['count']; "
       "s = sum(int(n.load('shard_%d.npy' % k)['count'].sum()) for k in (1, 2, 3, 4)); "
       "t = int(w.sum()); assert w.dtype == n.uint32 and t == s and 10000 < t <= 12000, (t, s)\"",
       dir);
    // a scene whose panels need every spring is refused, naming the flag
    const test::CommandResult bad = in_dir(kExe + " render '" + PHASESPACE_SOURCE_DIR +
                                               "/assets/scenes/phase-area-density.toml' "
                                               "--density-counts x.npy",
                                           dir);
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_THAT(bad.err, HasSubstr("--density-counts: panel 1"));
    EXPECT_FALSE(std::filesystem::exists(dir / "x.npy"));
}

TEST(SampleFiles, GnuParallelAnimatesFourFrameShardsAndSlurmResumes) {
    // animate --frames A:B 4-way through GNU parallel writes the frames of one full run, byte for
    // byte, and the GIF built from them is the full run's; scripts/slurm-animate.sh, run as four
    // array tasks after frames were lost, writes only the missing ones and gives the same frames
    const auto dir = test::scratch_dir("animate-parallel");
    ASSERT_EQ(std::system("command -v parallel >/dev/null"), 0)
        << "GNU parallel (Debian: parallel, in scripts/debian-packages.txt) is not installed";
    const std::string scene = std::string("'") + PHASESPACE_SOURCE_DIR +
                              "/assets/scenes/euler-spirals-animation.toml'"
                              " --set figure.width=160 --set figure.height=90";
    sh(kExe + " animate " + scene + " -q --format frames -o whole", dir);
    sh(kExe + " animate " + scene + " -q -o whole.gif", dir);
    sh("parallel --will-cite -j 2 " + kExe + " animate " + scene +
           " -q --format frames -o shards --frames {} ::: 1:16 17:32 33:48 49:",
       dir);
    sh(kExe + " animate " + scene + " -q --from-frames shards -o shards.gif", dir);
    const auto frame = [](int k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", k);
        return std::string(name);
    };
    int frames = 0;
    for (; std::filesystem::exists(dir / "whole" / frame(frames + 1)); ++frames) {
        EXPECT_TRUE(bytes(dir / "shards" / frame(frames + 1)) ==
                    bytes(dir / "whole" / frame(frames + 1)))
            << frame(frames + 1);
    }
    EXPECT_EQ(frames, 61);
    EXPECT_FALSE(std::filesystem::exists(dir / "shards" / frame(62)));
    EXPECT_TRUE(bytes(dir / "shards.gif") == bytes(dir / "whole.gif"));
    // lose frames in two shards, then every task of the array once more
    std::filesystem::remove(dir / "shards" / frame(3));
    std::filesystem::remove(dir / "shards" / frame(40));
    std::filesystem::remove(dir / "shards" / frame(61));
    const auto kept = std::filesystem::last_write_time(dir / "shards" / frame(20));
    for (int task = 0; task < 4; ++task) {
        sh("FRAMES=61 PER_TASK=16 PHASESPACE=" + kExe +
               " SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash '" + PHASESPACE_SOURCE_DIR +
               "/scripts/slurm-animate.sh' " + scene.substr(0, scene.find(" --set")) +
               " shards --set figure.width=160 --set figure.height=90",
           dir);
    }
    for (int k = 1; k <= 61; ++k)
        EXPECT_TRUE(bytes(dir / "shards" / frame(k)) == bytes(dir / "whole" / frame(k))) << k;
    EXPECT_EQ(std::filesystem::last_write_time(dir / "shards" / frame(20)), kept)
        << "a complete shard is not written again";
}

TEST(SampleFiles, BadFormatsSlicesAndShardsAreOneLine) {
    const auto dir = test::scratch_dir("samples-bad");
    sh(kExe + " " + kRun + " --springs 0:10 -o a.csv", dir);
    sh(kExe + " " + kRun + " --springs 11: -o b.csv", dir);
    sh(kExe + " simulate -s rk4 --ensemble ring:20:0.5 --steps 19 --every 3 --springs 10: -o c.csv",
       dir);
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases{
        {kRun + " --springs 5:3 -o x.csv", "phasespace: error: --springs 5:3: an empty slice"},
        {kRun + " --springs 0:21 -o x.csv",
         "phasespace: error: --springs 0:21: past the ensemble's 20 springs"},
        {kRun + " --springs 1-3 -o x.csv", "phasespace: error: --springs 1-3: expected A:B"},
        {kRun + " --format xml -o x.csv",
         "phasespace: error: --format xml: unknown format (known: csv, npy, hdf5)"},
        {kRun + " --format npy -o x.csv",
         "phasespace: error: --format npy: -o 'x.csv' is a '.csv' file"},
        {kRun + " --format hdf5", "phasespace: error: -o -: an HDF5 file needs a file"},
        {kRun + " -o x.txt", "phasespace: error: -o 'x.txt': '.txt' files cannot be written"},
        {"merge a.csv b.csv -o x.csv",
         "phasespace: error: merge: 'b.csv' starts at spring 11, not at 10 where 'a.csv' ends"},
        {"merge a.csv c.csv -o x.csv", "phasespace: error: merge: 'c.csv' holds other runs"},
        {"merge a.csv missing.csv -o x.csv",
         "phasespace: error: merge: 'missing.csv': no such file"},
        {"merge a.csv b.npy -o x.csv", "phasespace: error: merge: 'b.npy' is not a file of"},
    };
    for (const Case& c : cases) {
        const auto r = in_dir(kExe + " " + c.args, dir);
        EXPECT_TRUE(r.exit_code == 2 || r.exit_code == 3) << c.args << ": " << r.exit_code;
        EXPECT_THAT(r.err, StartsWith(c.message)) << c.args;
        EXPECT_EQ(test::line_count(r.err), 1) << c.args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir / "x.csv")) << c.args;
    }
    const auto m = in_dir(kExe + " merge a.csv missing.csv -o x.csv", dir);
    EXPECT_EQ(m.exit_code, 3);
}

TEST(DensityCli, AnimationFramesBinEachFramesStates) {
    const auto dir = test::scratch_dir("density-animation");
    std::ofstream(dir / "d.toml")
        << "[figure]\nwidth = 480\nheight = 320\n[initial]\nkind = \"disk\"\nn = 3000\n"
           "radius = 0.25\n[sim]\nschemes = [\"forward-euler\"]\ndt = 0.02\nduration = 0.6\n"
           "[[panel]]\ndraw = \"density\"\nx_limits = [-2.5, 2.5]\ny_limits = [-20, 20]\n"
           "[animation]\nfps = 50\nframes = 3\n";
    sh(kExe + " animate d.toml -q --format frames -o frames/", dir);
    const std::string a = bytes(dir / "frames/frame_00001.png"),
                      b = bytes(dir / "frames/frame_00002.png"),
                      c = bytes(dir / "frames/frame_00003.png");
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a != b && b != c);  // the disk moves and spreads
    // frame 3 (t = 2/50 s, 2 steps) has the pixels of the still render of a run of 2 steps
    sh(kExe + " render d.toml --set sim.duration=0.04 -o still.png", dir);
    sh(kExe + " compare still.png frames/frame_00003.png", dir);
}

/// Peak RSS of `phasespace args` in `dir` [bytes], from wait4()'s rusage.
double peak_rss(const std::vector<std::string>& args, const std::filesystem::path& dir) {
    const test::Child c = test::spawn_phasespace(args, dir, dir / "logs");
    int status = 0;
    rusage ru{};
    while (::wait4(c.pid, &status, 0, &ru) < 0 && errno == EINTR) {
    }
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << test::read_text(c.err);
    return static_cast<double>(ru.ru_maxrss) * 1024;
}

TEST(SampleFiles, RunsAreStreamedABlockOfSpringsAtATime) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer keeps freed memory in quarantine (256 MB by default), so "
                    "a peak RSS measures its quarantine; the Release build runs this test";
#endif
    const auto dir = test::scratch_dir("samples-stream");
    // 10 000 springs x 1001 samples: the whole trajectory would take 160 MB; one block of
    // 512 springs takes 8 MB
    const auto peak = [&](const std::string& ensemble, const std::string& format,
                          const std::string& out) {
        return peak_rss({"simulate", "-s", "symplectic-euler", "--ensemble", ensemble, "--q0", "0",
                         "--steps", "1000", "--format", format, "-o", out},
                        dir);
    };
    const double small_npy = peak("disk:100:0.5", "npy", "/dev/null");
    const double large_npy = peak("disk:10000:0.5", "npy", "/dev/null");
    EXPECT_LT(large_npy - small_npy, 32.0 * (1 << 20)) << small_npy << " " << large_npy;
    // HDF5 (zeros, which deflate fast): the spring-major copies of a block take 12 MB more
    const double small_h5 = peak("disk:100:0", "hdf5", "small.h5");
    const double large_h5 = peak("disk:10000:0", "hdf5", "large.h5");
    EXPECT_LT(large_h5 - small_h5, 48.0 * (1 << 20)) << small_h5 << " " << large_h5;
}

}  // namespace
}  // namespace phasespace

// `phasespace simulate`, `schemes` and the exit codes, run as a user would.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_test.h"

namespace phasespace {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string l; std::getline(ss, l);) out.push_back(l);
    return out;
}

TEST(Cli, VersionAndHelp) {
    const auto v = test::run_phasespace("--version");
    EXPECT_EQ(v.exit_code, 0);
    EXPECT_EQ(v.out, "phasespace " PHASESPACE_VERSION "\n");
    const auto h = test::run_phasespace("simulate --help");
    EXPECT_EQ(h.exit_code, 0);
    EXPECT_THAT(h.out, HasSubstr("--scheme"));
    EXPECT_THAT(h.out, HasSubstr("--ensemble"));
    // the one exit-code table, under every command's list
    const auto top = test::run_phasespace("--help");
    EXPECT_EQ(top.exit_code, 0);
    EXPECT_THAT(top.out, HasSubstr("Exit codes, the same for every command: 0 success"));
    EXPECT_THAT(top.out, HasSubstr("4 an output that cannot be written, 5 the environment failed"));
    EXPECT_THAT(top.out, HasSubstr("6 compare: the image sizes differ, 128+N stopped by signal N"));
    for (const char* command : {"render", "animate", "interactive"}) {
        const auto c = test::run_phasespace(std::string(command) + " --help");
        EXPECT_THAT(c.out, HasSubstr("3 unreadable input")) << command;
        EXPECT_THAT(c.out, HasSubstr("5 environment failure")) << command;
        EXPECT_THAT(c.out, HasSubstr("--font")) << command;
        EXPECT_THAT(c.out, HasSubstr("--shader-dir")) << command;
    }
}

TEST(Cli, SimulateWritesTheLectureSpringAsCsv) {
    const auto dir = test::scratch_dir("simulate-csv");
    const auto r = test::run_phasespace("simulate --scheme forward-euler --steps 2 -o '" +
                                        (dir / "sub/out.csv").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = lines(test::read_text(dir / "sub/out.csv"));
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0], "scheme,dt,spring,step,t,q,v,energy");
    EXPECT_EQ(rows[1], "forward-euler,0.01,0,0,0,1,0,50");
    // v1 = 0 - 0.01 * 100 * 1 = -1, q1 = 1, E = 1/2 + 50
    EXPECT_EQ(rows[2], "forward-euler,0.01,0,1,0.01,1,-1,50.5");
    // v2 = -1 - 1 * 1 = -2, q2 = 1 + 0.01 * -1 = 0.99, E = 2 + 50 * 0.9801 = 51.005
    EXPECT_EQ(rows[3], "forward-euler,0.01,0,2,0.02,0.99,-2,51.005");
    // nothing but the output is left in the folder (no temporary file)
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "sub"),
                            std::filesystem::directory_iterator{}),
              1);
}

TEST(Cli, NumbersRoundTrip) {
    const auto r = test::run_phasespace("simulate --scheme rk4 --steps 7 --every 7");
    ASSERT_EQ(r.exit_code, 0);
    const auto rows = lines(r.out);
    ASSERT_EQ(rows.size(), 3u);
    std::stringstream ss(rows[2]);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(ss, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 8u);
    const double q = std::stod(f[5]);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", q);
    EXPECT_EQ(std::stod(buf), q);
    EXPECT_EQ(std::strtod(f[5].c_str(), nullptr), q);
}

TEST(Cli, BatchOfSchemesTimesDtsAndEnsembles) {
    const auto r = test::run_phasespace(
        "simulate --scheme heun,backward-euler --dt 0.01,0.02 --steps 10 --every 5 "
        "--ensemble ring:3:0.1 --k 50,100");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // 2 schemes x 2 dts x (3 states x 2 k) springs x 3 samples + header
    EXPECT_EQ(test::line_count(r.out), 1 + 2 * 2 * 6 * 3);
    EXPECT_THAT(r.out, HasSubstr("\nbackward-euler,0.02,5,10,0.2,"));
}

TEST(Cli, ThreadCountDoesNotChangeTheBytes) {
    const std::string args = "simulate --scheme all --steps 50 --every 10 --ensemble disk:300:0.5 ";
    const auto one = test::run_phasespace(args + "--threads 1");
    const auto two = test::run_phasespace(args + "--threads 2");
    const auto seven = test::run_phasespace(args + "--threads 7");
    ASSERT_EQ(one.exit_code, 0);
    EXPECT_GT(one.out.size(), 100000u);
    EXPECT_EQ(one.out, two.out);
    EXPECT_EQ(one.out, seven.out);
}

TEST(Cli, OverflowIsReportedAndTheRunGoesOn) {
    const auto r = test::run_phasespace(
        "simulate --scheme forward-euler,symplectic-euler --dt 0.5 --steps 2000 --every 1000 "
        "--k 100,0.01");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_THAT(r.err, HasSubstr("forward-euler at dt = 0.5: 1 of 2 springs became non-finite"));
    EXPECT_THAT(r.out, HasSubstr("forward-euler,0.5,0,2000,1000,nan,nan,nan"));
    // the stable spring's last row is finite
    EXPECT_THAT(r.out, ::testing::Not(HasSubstr("forward-euler,0.5,1,2000,1000,nan")));
}

TEST(Cli, EnergyOverflowWithFiniteStateWarnsOnce) {
    // q0 = 1e160: k q^2 / 2 = 5e321 overflows while q and v stay finite for the first steps
    const auto r =
        test::run_phasespace("simulate --scheme symplectic-euler,rk4 --steps 3 --q0 1e160 --k 100");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("symplectic-euler,0.01,0,0,0,1e+160,0,inf"));
    // one warning per run, naming the first such row
    const std::string w1 =
        "phasespace: warning: symplectic-euler at dt = 0.01: 4 rows have energy inf while q and "
        "v are finite (spring 0 at step 0)";
    const std::string w2 = "phasespace: warning: rk4 at dt = 0.01: 4 rows have energy inf";
    EXPECT_THAT(r.err, HasSubstr(w1));
    EXPECT_THAT(r.err, HasSubstr(w2));
    EXPECT_EQ(test::line_count(r.err), 2) << r.err;
    // a finite energy warns nothing
    const auto fine = test::run_phasespace("simulate --scheme rk4 --steps 3 --q0 1e150");
    EXPECT_EQ(fine.exit_code, 0);
    EXPECT_EQ(fine.err, "");
}

TEST(Cli, RingIsTheSceneRingOfTheSameRadius) {
    // the scene test DefaultRadiusVMakesTheRingRoundInThePhasePortrait (tests/scene) has the same
    // ring from a scene: m = 4 (first), k = 25, radius 0.3 around (1, 0), 8 states
    const auto r = test::run_phasespace(
        "simulate --scheme rk4 --steps 1 --every 1 --m 4,1 --k 25 --q0 1 --ensemble ring:8:0.3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = lines(r.out);
    // springs: state-major, then m; spring 2 i is state i with m = 4; row of step 0 is 1 + 2 s
    const double pi = 3.14159265358979323846, omega = 2.5;  // sqrt(25 / 4)
    for (int i = 0; i < 8; ++i) {
        const std::string& row = rows[static_cast<std::size_t>(1 + 2 * (2 * i))];
        std::vector<std::string> f;
        std::stringstream ss(row);
        for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
        ASSERT_EQ(f.size(), 8u) << row;
        ASSERT_EQ(f[2], std::to_string(2 * i)) << row;
        ASSERT_EQ(f[3], "0") << row;
        // closed form: (1 + R cos a, R omega sin a), a = 2 pi i / 8
        const double a = 2 * pi * i / 8;
        EXPECT_NEAR(std::stod(f[5]), 1 + 0.3 * std::cos(a), 1e-15) << row;
        EXPECT_NEAR(std::stod(f[6]), 0.3 * omega * std::sin(a), 1e-15) << row;
    }
    // RV given: it wins
    const auto given = test::run_phasespace(
        "simulate --scheme forward-euler --steps 1 --k 25 --q0 0 --ensemble ring:4:0.3:0.5");
    ASSERT_EQ(given.exit_code, 0) << given.err;
    EXPECT_THAT(given.out, HasSubstr("\nforward-euler,0.01,1,0,0,"));
    const auto grows = lines(given.out);
    EXPECT_THAT(grows[3], HasSubstr(",0.5,"));  // spring 1, step 0: (0, RV)
}

struct BadInput {
    const char* args;
    const char* message;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.args; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithOneLineNamingTheProblemAndWritesNothing) {
    const auto dir =
        test::scratch_dir(std::string("bad-input-") +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    const auto r = test::run_phasespace(std::string("simulate ") + GetParam().args + " -o '" +
                                        (dir / "out.csv").string() + "'");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(test::line_count(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(GetParam().message));
    EXPECT_THAT(r.err, StartsWith("phasespace: "));
    EXPECT_FALSE(std::filesystem::exists(dir / "out.csv"));
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

INSTANTIATE_TEST_SUITE_P(
    Values, CliBadInput,
    ::testing::Values(BadInput{"--m -1", "mass m = -1 must be finite and > 0"},
                      BadInput{"--k 0", "stiffness k = 0"},
                      BadInput{"--c -0.1", "damping c = -0.1"},
                      BadInput{"--c nan", "damping c = nan"},
                      BadInput{"--dt 0", "dt = 0 must be finite and > 0"},
                      BadInput{"--dt inf", "dt = inf"}, BadInput{"--dt 0.01,-1", "dt = -1"},
                      BadInput{"--steps -5", "steps = -5"}, BadInput{"--every 0", "every = 0"},
                      BadInput{"--scheme euler", "unknown scheme 'euler'"},
                      BadInput{"--ensemble ring:0:1", "number of points must be >= 1"},
                      BadInput{"--ensemble blob:3", "unknown kind"},
                      // the runs are written a block of springs at a time: the memory budget
                      // holds one block (here one spring) of the trajectory
                      BadInput{"--steps 200000000", "1 springs x 200000001 samples"},
                      BadInput{"--memory-budget lots", "--memory-budget 'lots'"},
                      BadInput{"--q0 x", "--q0"}, BadInput{"--frobnicate", "frobnicate"}));

TEST(Cli, UnwritableDestinationsFailWithExitFour) {
    const auto full = test::run_phasespace("simulate --steps 100000 -o /dev/full");
    EXPECT_EQ(full.exit_code, 4);
    EXPECT_THAT(full.err, HasSubstr("cannot write '/dev/full'"));
    EXPECT_THAT(full.err, HasSubstr("No space left on device"));
    EXPECT_EQ(test::line_count(full.err), 1);
    const auto dir = test::scratch_dir("unwritable");
    const auto isdir = test::run_phasespace("simulate -o '" + dir.string() + "'");
    EXPECT_EQ(isdir.exit_code, 4);
    EXPECT_THAT(isdir.err, HasSubstr("is a directory"));
}

TEST(Cli, SchemesListsTheRegistryWithVerdicts) {
    const auto r = test::run_phasespace("schemes");
    ASSERT_EQ(r.exit_code, 0);
    EXPECT_EQ(test::line_count(r.out), 3 + 13);
    EXPECT_THAT(r.out, HasSubstr("omega dt = 0.1"));
    const auto rows = lines(r.out);
    auto row = [&](const std::string& name) {
        for (const auto& l : rows)
            if (l.rfind(name + " ", 0) == 0) return l;
        return std::string();
    };
    EXPECT_THAT(row("forward-euler"), HasSubstr("spirals out"));
    EXPECT_THAT(row("forward-euler"), HasSubstr(" +1.0000e-02 "));  // det M - 1 = dt^2 k/m
    EXPECT_THAT(row("backward-euler"), HasSubstr("spirals in"));
    EXPECT_THAT(row("symplectic-euler"), HasSubstr("closed"));
    EXPECT_THAT(row("rk4"), HasSubstr("spirals in"));
    EXPECT_THAT(row("heun"), HasSubstr("spirals out"));
    const auto big = test::run_phasespace("schemes --dt 0.3 --scheme symplectic-euler");
    EXPECT_THAT(big.out, HasSubstr("spirals out"));  // omega dt = 3 > 2
    const auto bad = test::run_phasespace("schemes --m 0");
    EXPECT_EQ(bad.exit_code, 2);
}

}  // namespace
}  // namespace phasespace

namespace phasespace {
namespace {

TEST(CliRender, DemoWritesTheNineteenLectureFiguresAndThreeAnimations) {
    const auto dir = test::scratch_dir("demo");
    const auto r = test::run_phasespace("demo -o '" + dir.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(test::line_count(r.out), 22);
    for (const char* name :
         {"euler-spirals-animation", "phase-area-animation", "rk4-heun-animation"}) {
        const auto gif = dir / (std::string(name) + ".gif");
        EXPECT_THAT(r.out, ::testing::HasSubstr(gif.string()));
        const std::string bytes = test::read_text(gif);
        EXPECT_EQ(bytes.substr(0, 6), "GIF89a") << gif;
        EXPECT_LT(bytes.size(), 2000000u) << gif;  // modest
    }
    for (const char* name :
         {"phase-plane", "five-schemes", "explicit-implicit", "symplectic-ellipse",
          "symplectic-limit", "phase-area", "energy", "positions", "stability", "stability-sweep",
          "eigenvalues", "convergence", "damped", "ensemble", "duffing-double-well", "pendulum",
          "van-der-pol", "driven-damped", "stiff-spring"}) {
        const auto png = dir / (std::string(name) + ".png");
        EXPECT_THAT(r.out, ::testing::HasSubstr(png.string()));
        ASSERT_TRUE(std::filesystem::exists(png)) << png;
        const std::string bytes = test::read_text(png);
        ASSERT_GT(bytes.size(), 10000u) << png;
        EXPECT_EQ(bytes.substr(1, 3), "PNG");
    }
    // nothing else (no temporary files) in the folder
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                            std::filesystem::directory_iterator{}),
              22);
}

TEST(CliRender, ThreadCountAndRepeatsGiveIdenticalImages) {
    const auto dir = test::scratch_dir("render-threads");
    const std::string scene = std::string(PHASESPACE_SOURCE_DIR) + "/assets/scenes/phase-area.toml";
    const std::string size = " --width 800 --height 300 ";
    const auto a =
        test::run_phasespace("render '" + scene + "'" + size + "--set sim.threads=1 -o '" +
                             (dir / "a.png").string() + "'");
    const auto b =
        test::run_phasespace("render '" + scene + "'" + size + "--set sim.threads=2 -o '" +
                             (dir / "b.png").string() + "'");
    const auto c =
        test::run_phasespace("render '" + scene + "'" + size + "--set sim.threads=7 -o '" +
                             (dir / "c.png").string() + "'");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const std::string pa = test::read_text(dir / "a.png");
    EXPECT_GT(pa.size(), 5000u);
    EXPECT_EQ(pa, test::read_text(dir / "b.png"));
    EXPECT_EQ(pa, test::read_text(dir / "c.png"));
}

TEST(CliRender, BadScenesAndOverridesExitTwoAndAMissingSceneThreeNamingTheProblem) {
    const auto dir = test::scratch_dir("render-bad");
    const std::string scene =
        std::string(PHASESPACE_SOURCE_DIR) + "/assets/scenes/five-schemes.toml";
    const auto bad_set =
        test::run_phasespace("render '" + scene + "' --set sim.dt=-1 -o '" + dir.string() + "'");
    EXPECT_EQ(bad_set.exit_code, 2);
    EXPECT_THAT(bad_set.err, ::testing::HasSubstr("sim.dt"));
    EXPECT_EQ(test::line_count(bad_set.err), 1);
    const auto missing = test::run_phasespace("render '" + (dir / "nope.toml").string() + "'");
    EXPECT_EQ(missing.exit_code, 3);
    EXPECT_THAT(missing.err, ::testing::HasSubstr("nope.toml: cannot read the scene file (No such "
                                                  "file or directory)"));
    EXPECT_EQ(test::line_count(missing.err), 1);
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace phasespace

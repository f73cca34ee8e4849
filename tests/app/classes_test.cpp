// Issue 19's classes of hostile input, each across every command that can meet it: one row per
// (class, command), the documented exit code and one line naming the problem. The mechanisms
// are shared (core/bounded_read, io/atomic_file, core/stop, scene/cost, the exit-code table);
// these rows check that no command goes around them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <fstream>
#include <utility>

#include "fault_util.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using ::testing::HasSubstr;
using ::testing::StartsWith;

/// A command line (shell syntax, run in the fixture's folder) and what it must give.
struct Row {
    Row(std::string command_, int code_, std::string says_, std::string env_ = "")
        : command(std::move(command_)), code(code_), says(std::move(says_)), env(std::move(env_)) {}
    std::string command;  ///< after the executable's path
    int code;
    std::string says;  ///< a substring of the one error line
    std::string env;   ///< NAME=value exported for it, if any
};

/// A folder with a small scene, two PNGs that differ, a CSV shard and a golden manifest.
class Classes : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        // a folder per process: ctest runs the tests of this suite in parallel processes
        dir_ = test::scratch_dir("classes-" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "logs");
        std::ofstream(dir_ / "s.toml") << "[figure]\nwidth = 160\nheight = 120\n[sim]\nschemes = "
                                          "[\"forward-euler\"]\ndt = 0.02\nsteps = 200\n";
        std::ofstream(dir_ / "m.toml") << "[[case]]\nname = \"s\"\nscene = \"s.toml\"\n";
        ASSERT_EQ(run("render s.toml -o a.png").exit_code, 0);
        ASSERT_EQ(run("render s.toml -o b.png --set figure.width=170").exit_code, 0);
        ASSERT_EQ(run("render s.toml -o c.png --set sim.dt=0.03").exit_code, 0);
        ASSERT_EQ(run("simulate --steps 10 -e ring:4:1 -o shard.csv").exit_code, 0);
    }

    static void TearDownTestSuite() { fs::remove_all(dir_); }

    /// Runs `phasespace ARGS` in the folder with `env` exported, stdin from /dev/null.
    static test::CommandResult run(const std::string& args, const std::string& env = "") {
        const std::string exports = env.empty() ? "" : "export " + env + "; ";
        return test::run_shell("cd '" + dir_.string() + "' && { " + exports + "'" + PHASESPACE_EXE +
                                   "' " + args + " </dev/null; }",
                               dir_ / "logs");
    }

    static void check(const std::vector<Row>& rows) {
        for (const Row& row : rows) {
            SCOPED_TRACE(row.command);
            const test::CommandResult r = run(row.command, row.env);
            EXPECT_EQ(r.exit_code, row.code) << r.err;
            EXPECT_EQ(test::line_count(r.err), 1) << r.err;
            EXPECT_THAT(r.err, StartsWith("phasespace: "));
            EXPECT_THAT(r.err, HasSubstr(row.says));
        }
    }

    static fs::path dir_;
};

fs::path Classes::dir_;

// 1. Work over a budget is refused before it starts, naming the budget.
TEST_F(Classes, WorkOverTheBudgetIsRefusedByEveryCommandThatSteps) {
    check({
        {"render s.toml -o r.png --budget work=10", 2, "over the work budget of 10"},
        {"render s.toml -o r.pdf --budget work=10", 2, "over the work budget of 10"},
        {"animate s.toml -o r.gif --budget work=10", 2, "over the work budget of 10"},
        {"interactive --no-preview s.toml --budget work=10", 2, "over the work budget of 10"},
        {"simulate --steps 100 --budget work=10 -o r.csv", 2, "over the work budget of 10"},
    });
    // golden: the case fails (exit 1) with the scene's message on its FAIL line
    const test::CommandResult golden = run("golden run m.toml --report rep --budget work=10");
    EXPECT_EQ(golden.exit_code, 1) << golden.out << golden.err;
    EXPECT_THAT(golden.out, HasSubstr("FAIL    s: "));
    EXPECT_THAT(golden.out, HasSubstr("over the work budget of 10"));
    EXPECT_FALSE(fs::exists(dir_ / "r.png"));
    EXPECT_FALSE(fs::exists(dir_ / "r.csv"));
}

// 2. Inputs are bounded: an endless input stops at its cap.
TEST_F(Classes, AnEndlessInputStopsAtItsCapInEveryCommand) {
    check({
        {"render /dev/zero -o r.png", 3, "/dev/zero: the scene file is larger than 16 MiB"},
        {"animate /dev/zero -o r.gif", 3, "/dev/zero: the scene file is larger than 16 MiB"},
        {"interactive --no-preview /dev/zero", 3, "the scene file is larger than 16 MiB"},
        {"serve /dev/zero", 3, "the scene file is larger than 16 MiB"},
        {"golden run /dev/zero", 3, "larger than 16 MiB"},
        {"render s.toml -o r.png --font /dev/zero", 3, "/dev/zero"},
        {"compare /dev/zero a.png", 3, "/dev/zero"},
        {"merge /dev/zero -o r.csv", 3, "/dev/zero"},
    });
}

// 3. A failed write is never success.
TEST_F(Classes, AWriteToAFullDeviceIsExitFourInEveryCommand) {
    check({
        {"render s.toml -o /dev/full", 4, "/dev/full"},
        {"render s.toml -o /dev/full --format pdf", 4, "/dev/full"},
        {"render s.toml -o /dev/full --format svg", 4, "/dev/full"},
        {"animate s.toml -o /dev/full --format gif", 4, "/dev/full"},
        {"simulate --steps 10 -o /dev/full", 4, "/dev/full"},
        {"simulate --steps 10 -o /dev/full --format npy", 4, "/dev/full"},
        {"merge shard.csv -o /dev/full", 4, "/dev/full"},
        {"compare a.png c.png --diff /dev/full", 4, "/dev/full"},
        {"schemes >/dev/full", 4, "standard output"},
        {"schemes --json >/dev/full", 4, "standard output"},
        {"info >/dev/full", 4, "standard output"},
        {"compare a.png c.png --json >/dev/full", 4, "standard output"},
        {"golden run m.toml --report rep --update missing --json >/dev/full", 4, "standard output"},
    });
}

// 4. Signals stop every command that runs long (render, animate, golden, interactive, watch and
// serve have their own tests); simulate stops within 256 steps and leaves no file.
TEST_F(Classes, SigtermStopsSimulateWith143AndLeavesNoFile) {
    const fs::path dir = test::scratch_dir("classes-simulate-signal");
    const test::Child child = test::spawn_phasespace(
        {"simulate", "--steps", "20000000000", "--every", "100000000", "-o", "long.csv"}, dir,
        dir / "logs");
    ASSERT_GT(child.pid, 0);
    // its output exists under a temporary name once the run has started
    const auto temporary = [&] {
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.path().filename().string().find("long.csv") != std::string::npos) return true;
        }
        return false;
    };
    ASSERT_TRUE(test::eventually(temporary));
    ::kill(child.pid, SIGTERM);
    const test::Outcome o = test::wait_for(child);
    EXPECT_FALSE(o.signalled);
    EXPECT_EQ(o.exit_code, 143) << o.err;
    EXPECT_EQ(o.err,
              "phasespace: error: interrupted by SIGTERM; the samples were not all written "
              "(a file output is not left)\n");
    EXPECT_FALSE(temporary()) << "a file is left";
}

// 5. Arguments that mean nothing are usage errors naming the flag.
TEST_F(Classes, AnEmptyOutputIsAUsageErrorInEveryCommand) {
    check({
        {"render s.toml -o ''", 2, "-o"},
        {"animate s.toml -o ''", 2, "-o"},
        {"simulate --steps 10 -o ''", 2, "-o"},
        {"merge shard.csv -o ''", 2, "-o"},
        {"compare a.png c.png --diff ''", 2, "--diff"},
        {"golden run m.toml --report ''", 2, "--report"},
        {"demo -o ''", 2, "-o"},
        {"interactive s.toml --preview ''", 2, "--preview"},
    });
}

// 6. An output that is an input (a hard link to it, here) is refused before any work.
TEST_F(Classes, AnOutputThatIsAnInputIsRefusedInEveryCommand) {
    fs::remove(dir_ / "scene-link.png");
    fs::remove(dir_ / "scene-link.gif");
    fs::remove(dir_ / "shard-link.csv");
    fs::create_hard_link(dir_ / "s.toml", dir_ / "scene-link.png");
    fs::create_hard_link(dir_ / "s.toml", dir_ / "scene-link.gif");
    fs::create_hard_link(dir_ / "shard.csv", dir_ / "shard-link.csv");
    const std::string scene = read_text(dir_ / "s.toml"), shard = read_text(dir_ / "shard.csv");
    check({
        {"render s.toml -o scene-link.png", 2, "scene-link.png"},
        {"animate s.toml -o scene-link.gif", 2, "scene-link.gif"},
        {"merge shard.csv -o shard-link.csv", 2, "shard-link.csv"},
        {"compare a.png c.png --diff a.png", 2, "a.png"},
        {"interactive s.toml --preview scene-link.png", 2, "scene-link.png"},
    });
    EXPECT_EQ(read_text(dir_ / "s.toml"), scene);
    EXPECT_EQ(read_text(dir_ / "shard.csv"), shard);
}

// 8. The same error gets the same code whichever way it was given.
TEST_F(Classes, AShaderFolderThatIsNowhereIsCodeThreeByFlagAndByEnvironment) {
    check({
        {"render s.toml -o r.png --shader-dir nowhere", 3, "nowhere"},
        {"animate s.toml -o r.gif --shader-dir nowhere", 3, "nowhere"},
        {"interactive --no-preview s.toml --shader-dir nowhere", 3, "nowhere"},
        {"golden run m.toml --report rep --shader-dir nowhere", 3, "nowhere"},
    });
    const std::string env = "PHASESPACE_SHADER_DIR=nowhere";
    check({
        {"render s.toml -o r.png", 3, "nowhere", env},
        {"animate s.toml -o r.gif", 3, "nowhere", env},
        {"interactive --no-preview s.toml", 3, "nowhere", env},
        {"info", 3, "nowhere", env},
    });
}

}  // namespace
}  // namespace phasespace

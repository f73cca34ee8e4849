// Leak check (asan builds only): one `phasespace render` and one `phasespace animate` of lecture
// scenes run with LeakSanitizer on, and are clean; a deliberately leaking program run the same
// way is reported, which shows the check is live. The only suppression is Mesa's own libOSMesa
// leak (tests/lsan-mesa.supp says why).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "../app/cli_test.h"

namespace phasespace::test {
namespace {

const std::string kSource = PHASESPACE_SOURCE_DIR;

/// Runs `exe ARGS` with LeakSanitizer on (whatever the caller's environment says), capturing
/// the exit code, stdout and stderr.
CommandResult run_with_leak_check(const std::string& exe, const std::string& args,
                                  const std::filesystem::path& dir) {
    return run_shell(
        "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS='suppressions=" + kSource +
            "/tests/lsan-mesa.supp:print_suppressions=0' '" + exe + "' " + args + " </dev/null",
        dir);
}

constexpr const char* kLeakReport = "ERROR: LeakSanitizer: detected memory leaks";

TEST(LeakCheck, ADeliberateLeakIsReported) {
    const auto dir = scratch_dir("leak-control");
    const CommandResult r = run_with_leak_check(PHASESPACE_LEAK_EXE, "", dir);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find(kLeakReport), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Direct leak of 4096 byte(s) in 1 object(s)"), std::string::npos) << r.err;
}

TEST(LeakCheck, RenderOfTheFiveSchemeFigureLeaksNothing) {
    const auto dir = scratch_dir("leak-render");
    const CommandResult r = run_with_leak_check(
        PHASESPACE_EXE,
        "render '" + kSource + "/assets/scenes/five-schemes.toml' -o '" + dir.string() + "'", dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("LeakSanitizer"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "five-schemes.png")) << r.out << r.err;
}

TEST(LeakCheck, AnimateOfTheEulerSpiralsLeaksNothing) {
    const auto dir = scratch_dir("leak-animate");
    // the lecture animation, cut to 12 of its 61 frames to keep the sanitized run short
    const CommandResult r = run_with_leak_check(
        PHASESPACE_EXE,
        "animate '" + kSource +
            "/assets/scenes/euler-spirals-animation.toml' --set animation.frames=12 -q -o '" +
            (dir / "spirals.gif").string() + "'",
        dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("LeakSanitizer"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "spirals.gif")) << r.out << r.err;
}

}  // namespace
}  // namespace phasespace::test

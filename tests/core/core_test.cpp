// The shared machinery of core: the thread pool, child processes, the stop token, checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/error.h"
#include "core/message.h"
#include "core/parallel.h"
#include "core/process.h"
#include "core/stop.h"
#include "core/text.h"

namespace phasespace::core {
namespace {

using ::testing::HasSubstr;

SpawnOptions command(std::vector<std::string> argv) {
    SpawnOptions o;
    o.argv = std::move(argv);
    return o;
}

TEST(Parallel, EveryItemRunsExactlyOnceForAnyThreadCount) {
    for (const int threads : {0, 1, 2, 3, 16}) {
        for (const std::size_t count : {0u, 1u, 2u, 7u, 1000u}) {
            std::vector<std::atomic<int>> calls(count);
            parallel_for(count, threads, [&](std::size_t i) { ++calls[i]; });
            for (std::size_t i = 0; i < count; ++i) {
                EXPECT_EQ(calls[i].load(), 1)
                    << "item " << i << " of " << count << " on " << threads << " threads";
            }
        }
    }
}

TEST(Parallel, ANestedCallFromAWorkerCompletes) {
    std::atomic<int> sum{0};
    parallel_for(8, 4, [&](std::size_t i) {
        parallel_for(10, 4, [&](std::size_t j) { sum += static_cast<int>(i * 10 + j); });
    });
    EXPECT_EQ(sum.load(), 79 * 80 / 2);  // 0 + 1 + ... + 79
}

TEST(Parallel, AnExceptionReachesTheCallerAfterTheOtherItems) {
    std::atomic<int> done{0};
    EXPECT_THROW(parallel_for(100, 4,
                              [&](std::size_t i) {
                                  if (i == 37) throw std::runtime_error("item 37");
                                  ++done;
                              }),
                 std::runtime_error);
    EXPECT_EQ(done.load(), 99);
}

TEST(Parallel, ThreadCountsAreClamped) {
    EXPECT_EQ(thread_count(3), 3);
    EXPECT_EQ(thread_count(1000), kMaxThreads);
    EXPECT_GE(thread_count(0), 1);
    EXPECT_EQ(thread_count(8, 100), 1);  // one thread per 64 rows at most
    EXPECT_EQ(thread_count(8, 200), 3);
}

TEST(Process, AnExitCodeAndASignalAreReported) {
    Child exits(command({"sh", "-c", "exit 3"}));
    const ChildExit e = exits.wait();
    EXPECT_EQ(e.how, ChildExit::How::exited);
    EXPECT_EQ(e.code, 3);
    EXPECT_EQ(e.describe(), "exit code 3");
    Child killed(command({"sh", "-c", "kill -9 $$"}));
    const ChildExit k = killed.wait();
    EXPECT_EQ(k.how, ChildExit::How::signaled);
    EXPECT_EQ(k.code, SIGKILL);
}

TEST(Process, AProgramThatDoesNotExistIsAnErrorNamingIt) {
    try {
        Child c(command({"./phasespace-no-such-program"}));
        FAIL() << "started";
    } catch (const Error& e) {
        EXPECT_THAT(e.what(), HasSubstr("cannot start ./phasespace-no-such-program: No such file"));
    }
}

TEST(Process, ADeadlineEndsAChildThatIgnoresSigterm) {
    // SIGTERM is ignored by the child: it takes the SIGKILL after the grace period.
    // Its own group: the SIGKILL reaches the shell's sleep too, so nothing outlives the test.
    SpawnOptions o = command({"sh", "-c", "trap '' TERM; sleep 30"});
    o.own_process_group = true;
    Child c(o);
    const ChildExit e = c.wait(0.1, StopToken(), 0.1);
    EXPECT_EQ(e.how, ChildExit::How::timed_out);
    EXPECT_EQ(c.pid(), -1);  // reaped
}

TEST(Process, AStopRequestEndsTheWaitAndTheChild) {
    volatile std::sig_atomic_t flag = SIGINT;  // asked before the wait starts
    Child c(command({"sleep", "30"}));
    const ChildExit e = c.wait(60, StopToken(&flag));
    EXPECT_EQ(e.how, ChildExit::How::stopped);
    EXPECT_EQ(c.pid(), -1);
}

TEST(Process, TheChildWritesWhereItIsTold) {
    const std::string path = ::testing::TempDir() + "phasespace-core-child.txt";
    SpawnOptions o = command({"sh", "-c", "echo out; echo err >&2"});
    o.stdout_path = path;
    o.stderr_to_stdout = true;
    Child c(o);
    EXPECT_EQ(c.wait().code, 0);
    FILE* f = std::fopen(path.c_str(), "r");
    ASSERT_NE(f, nullptr);
    char buf[64] = {};
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    EXPECT_EQ(std::string(buf, n), "out\nerr\n");
}

TEST(Stop, ATokenThrowsInterruptedWithTheSignalsExitCode) {
    EXPECT_FALSE(StopToken().requested());
    volatile std::sig_atomic_t flag = 0;
    const StopToken token(&flag);
    EXPECT_NO_THROW(token.throw_if_requested("x"));
    flag = SIGTERM;
    try {
        token.throw_if_requested("out.png was not written");
        FAIL() << "no throw";
    } catch (const Interrupted& e) {
        EXPECT_STREQ(e.what(), "interrupted by SIGTERM; out.png was not written");
        EXPECT_EQ(e.exit_code(), 143);
        EXPECT_EQ(e.signal(), SIGTERM);
        EXPECT_EQ(e.what_undone(), "out.png was not written");
    }
}

TEST(Stop, StopSignalsRecordsARaisedSignalAndClears) {
    StopSignals stop({.restart = true, .second_signal_ends = false});
    EXPECT_EQ(stop.signal(), 0);
    std::raise(SIGINT);
    EXPECT_EQ(stop.signal(), SIGINT);
    EXPECT_TRUE(stop.token().requested());
    stop.clear();
    EXPECT_EQ(stop.signal(), 0);
    std::raise(SIGTERM);  // caught again after clear()
    EXPECT_EQ(stop.signal(), SIGTERM);
}

TEST(Text, TrimAndUtf8) {
    EXPECT_EQ(trim("  a b \t"), "a b");
    EXPECT_EQ(trim(" \t "), "");
    EXPECT_EQ(trim("xxaxx", "x"), "a");
    const Utf8Char omega = decode_utf8_char("\xcf\x89z");
    EXPECT_TRUE(omega.valid);
    EXPECT_EQ(omega.code_point, U'ω');
    EXPECT_EQ(omega.length, 2u);
    EXPECT_FALSE(decode_utf8_char("\xc0\x80").valid);          // overlong NUL
    EXPECT_EQ(decode_utf8_char("\xc0\x80").length, 2u);        // read as one bad sequence
    EXPECT_FALSE(decode_utf8_char("\xed\xa0\x80").valid);      // a surrogate
    EXPECT_FALSE(decode_utf8_char("\xf4\x90\x80\x80").valid);  // past U+10FFFF
    EXPECT_FALSE(decode_utf8_char("\xe2\x82").valid);          // truncated
    EXPECT_EQ(decode_utf8_char("\xe2\x82").length, 2u);
    EXPECT_EQ(decode_utf8_char("\xf0\x9f\x98\x80").code_point, U'\U0001F600');
}

TEST(CheckDeathTest, AFailedCheckNamesTheFileTheLineAndTheCondition) {
    EXPECT_DEATH(PHASESPACE_CHECK(1 + 1 == 3),
                 "phasespace: internal error: .*core_test\\.cpp:[0-9]+: check `1 \\+ 1 == 3` "
                 "failed");
}

TEST(BoundedLine, ControlCharactersBecomeBlanksAndLongRunsAndLinesAreCut) {
    EXPECT_EQ(bounded_line("a\nb\tc\x7f d"), "a b c  d");
    EXPECT_EQ(bounded_line("short line"), "short line");
    const std::string run(300, 'x');
    EXPECT_EQ(bounded_line("at " + run + " end"),
              "at " + std::string(96, 'x') + "... (300 characters) end");
    EXPECT_EQ(bounded_line(std::string(256, 'y')), std::string(256, 'y'));  // the longest kept
    std::string many;
    for (int i = 0; i < 2000; ++i) many += "word ";
    const std::string cut = bounded_line(many);
    EXPECT_EQ(cut.size(), 4096u + 3);
    EXPECT_TRUE(cut.ends_with("..."));
    EXPECT_EQ(cut.substr(0, 10), "word word ");
}

}  // namespace
}  // namespace phasespace::core

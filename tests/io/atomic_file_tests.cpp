#include "io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"

namespace phasespace::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() /
                         ("phasespace_atomic_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::ptrdiff_t entries(const fs::path& dir) {
    return std::distance(fs::directory_iterator(dir), fs::directory_iterator{});
}

TEST(AtomicFile, CommitRenamesTheTemporaryIntoPlace) {
    const fs::path dir = scratch_dir("commit");
    AtomicFile file(dir / "out.txt");
    file.write(std::string_view("hello "));
    file.write(std::string_view("world"));
    EXPECT_FALSE(fs::exists(dir / "out.txt")) << "not visible before commit";
    EXPECT_EQ(entries(dir), 1) << "one temporary file";
    file.commit();
    EXPECT_EQ(read_text(dir / "out.txt"), "hello world");
    EXPECT_EQ(entries(dir), 1) << "temporary renamed, not copied";
    fs::remove_all(dir);
}

TEST(AtomicFile, DestructionWithoutCommitLeavesNoFile) {
    const fs::path dir = scratch_dir("discard");
    {
        AtomicFile file(dir / "out.txt");
        file.write(std::string_view("partial"));
    }
    EXPECT_EQ(entries(dir), 0);
    fs::remove_all(dir);
}

TEST(AtomicFile, UncommittedRewriteKeepsTheOldContent) {
    const fs::path dir = scratch_dir("keep");
    write_file_atomic(dir / "out.txt", std::as_bytes(std::span(std::string_view("old"))));
    {
        AtomicFile file(dir / "out.txt");
        file.write(std::string_view("new"));
    }
    EXPECT_EQ(read_text(dir / "out.txt"), "old");
    EXPECT_EQ(entries(dir), 1);
    fs::remove_all(dir);
}

TEST(AtomicFile, MovedFromObjectDoesNotDiscardTheMovedFile) {
    const fs::path dir = scratch_dir("move");
    AtomicFile a(dir / "out.txt");
    a.write(std::string_view("moved"));
    AtomicFile b(std::move(a));
    b.commit();
    EXPECT_EQ(read_text(dir / "out.txt"), "moved");
    fs::remove_all(dir);
}

TEST(AtomicFile, LargeWritesSpanSeveralBuffers) {
    const fs::path dir = scratch_dir("large");
    std::string text(3 * (1 << 20) + 17, 'x');
    for (std::size_t i = 0; i < text.size(); i += 4093) text[i] = static_cast<char>('a' + i % 26);
    write_file_atomic(dir / "big.bin", std::as_bytes(std::span(text)));
    EXPECT_EQ(read_text(dir / "big.bin"), text);
    fs::remove_all(dir);
}

TEST(AtomicFile, CommittedFileHasPermissions0644LessTheUmask) {
    const fs::path dir = scratch_dir("mode");
    const mode_t mask = ::umask(022);
    write_file_atomic(dir / "out.txt", std::as_bytes(std::span(std::string_view("x"))));
    ::umask(mask);
    struct stat st {};
    ASSERT_EQ(::stat((dir / "out.txt").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0644u);
    fs::remove_all(dir);
}

TEST(AtomicFile, ConcurrentWritersInOneFolderDoNotInterfere) {
    const fs::path dir = scratch_dir("threads");
    std::vector<std::thread> threads;
    for (int t = 0; t < 6; ++t) {
        threads.emplace_back([&dir, t] {
            for (int i = 0; i < 40; ++i) {
                const std::string text = std::to_string(t) + ":" + std::to_string(i);
                std::string name = std::to_string(t);  // (no "f" + string: GCC 12 -Wrestrict)
                name += '_';
                name += std::to_string(i);
                write_file_atomic(dir / name, std::as_bytes(std::span(text)));
                write_file_atomic(dir / "shared.txt", std::as_bytes(std::span(text)));
            }
        });
    }
    for (std::thread& thread : threads) thread.join();
    EXPECT_EQ(entries(dir), 6 * 40 + 1) << "every file, no temporary left";
    EXPECT_EQ(read_text(dir / "3_17"), "3:17");
    EXPECT_EQ(read_text(dir / "shared.txt").back(), '9') << "one complete write won";
    fs::remove_all(dir);
}

TEST(AtomicFile, FullDiskThrowsNamingTheDestination) {
    if (!fs::exists("/dev/full")) GTEST_SKIP() << "/dev/full is not available";
    AtomicFile file("/dev/full");
    file.write(std::string_view("x"));
    try {
        file.commit();
        ADD_FAILURE() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    }
}

TEST(AtomicFile, DirectoryDestinationThrows) {
    const fs::path dir = scratch_dir("isdir");
    EXPECT_THROW(AtomicFile{dir}, Error);
    fs::remove_all(dir);
}

TEST(AtomicFile, FolderThatCannotBeCreatedThrows) {
    const fs::path dir = scratch_dir("blocked");
    std::ofstream(dir / "file") << "a regular file where a folder is needed";
    try {
        AtomicFile file(dir / "file" / "sub" / "out.txt");
        ADD_FAILURE() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("out.txt"), std::string::npos) << e.what();
    }
    EXPECT_EQ(entries(dir), 1);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace phasespace::io

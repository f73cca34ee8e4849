// The bounded reader (core/bounded_read.h) and the output-path mechanism (io/atomic_file.h):
// caps per kind of input, FIFOs, PNGs capped by their header; outputs that are inputs, two
// outputs that are one file, devices written in place, symlinks written through.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <fcntl.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "core/bounded_read.h"
#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "io/png.h"

namespace phasespace {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() /
                         ("phasespace_bounded_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(BoundedRead, TheCapsAreThoseDocumented) {
    EXPECT_EQ(input_cap(InputKind::scene), 16u << 20);
    EXPECT_EQ(input_cap(InputKind::manifest), 16u << 20);
    EXPECT_EQ(input_cap(InputKind::font), 64u << 20);
    EXPECT_EQ(input_cap(InputKind::shader), 1u << 20);
    EXPECT_EQ(byte_size_text(16u << 20), "16 MiB");
    EXPECT_EQ(byte_size_text(1536), "1.5 KiB");
    EXPECT_EQ(byte_size_text(12), "12 bytes");
}

TEST(BoundedRead, AFileOfExactlyTheCapIsReadAndOneByteMoreIsRefused) {
    const auto dir = scratch_dir("cap");
    std::ofstream(dir / "exact.glsl", std::ios::binary) << std::string(1 << 20, 'x');
    std::ofstream(dir / "over.glsl", std::ios::binary) << std::string((1 << 20) + 1, 'x');
    EXPECT_EQ(read_bounded(dir / "exact.glsl", InputKind::shader).size(), 1u << 20);
    EXPECT_EQ(message_of([&] { (void)read_bounded(dir / "over.glsl", InputKind::shader); }),
              (dir / "over.glsl").string() +
                  ": the shader file is larger than 1 MiB (the limit for a shader file)");
}

TEST(BoundedRead, DevZeroStopsAtTheCapAndAMissingFileOrAFolderNameTheReason) {
    try {
        (void)read_bounded("/dev/zero", InputKind::shader);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.exit_code(), exit_code::unreadable);
        EXPECT_EQ(e.error_number(), 0);
        EXPECT_EQ(e.reason(), "larger than 1 MiB (the limit for a shader file)");
    }
    const auto dir = scratch_dir("missing");
    EXPECT_EQ(
        message_of([&] { (void)read_bounded(dir / "no.toml", InputKind::scene); }),
        (dir / "no.toml").string() + ": cannot read the scene file (No such file or directory)");
    EXPECT_EQ(message_of([&] { (void)read_bounded(dir, InputKind::manifest); }),
              dir.string() + ": cannot read the manifest (it is a folder)");
}

TEST(BoundedRead, AFifoIsReadToItsEndAndStopsAtTheCap) {
    std::signal(SIGPIPE, SIG_IGN);
    const auto dir = scratch_dir("fifo");
    ASSERT_EQ(::mkfifo((dir / "f").c_str(), 0644), 0);
    const std::string text = "[sim]\ndt = 0.1\n";
    std::thread writer([&] {
        const int fd = ::open((dir / "f").c_str(), O_WRONLY);
        (void)!::write(fd, text.data(), text.size());
        ::close(fd);
    });
    EXPECT_EQ(read_bounded(dir / "f", InputKind::scene), text);
    writer.join();
    std::size_t written = 0;
    std::thread endless([&] {
        const int fd = ::open((dir / "f").c_str(), O_WRONLY);
        const std::string block(4096, 'x');
        for (ssize_t n; (n = ::write(fd, block.data(), block.size())) > 0;) written += n;
        ::close(fd);
    });
    EXPECT_EQ(message_of([&] { (void)read_bounded(dir / "f", InputKind::shader); }),
              (dir / "f").string() +
                  ": the shader file is larger than 1 MiB (the limit for a shader file)");
    endless.join();
    EXPECT_GT(written, 1u << 20);
}

// ------------------------------------------------------------------------------------------
// PNGs: capped by their header

std::uint32_t crc_of(const std::string& type_and_data) {
    return static_cast<std::uint32_t>(::crc32(0,
                                              reinterpret_cast<const Bytef*>(type_and_data.data()),
                                              static_cast<uInt>(type_and_data.size())));
}

void put32(std::string& s, std::uint32_t v) {
    for (int shift : {24, 16, 8, 0}) s += static_cast<char>((v >> shift) & 0xff);
}

std::string chunk(const std::string& type, const std::string& data) {
    std::string out;
    put32(out, static_cast<std::uint32_t>(data.size()));
    out += type + data;
    put32(out, crc_of(type + data));
    return out;
}

/// A PNG from the specification with zlib (not our encoder): 16-bit RGBA `samples` (4 per
/// pixel, row-major), filter 0, deflated at `level`, plus `padding` bytes of a tEXt chunk.
std::string png16(int w, int h, const std::vector<std::uint16_t>& samples, int level,
                  std::size_t padding = 0) {
    std::string raw;
    for (int y = 0; y < h; ++y) {
        raw += '\0';
        for (int i = 0; i < w * 4; ++i) {
            const std::uint16_t v = samples[static_cast<std::size_t>(y * w * 4 + i)];
            raw += static_cast<char>(v >> 8), raw += static_cast<char>(v & 0xff);
        }
    }
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    std::string z(size, '\0');
    compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
              static_cast<uLong>(raw.size()), level);
    z.resize(size);
    std::string ihdr;
    put32(ihdr, static_cast<std::uint32_t>(w));
    put32(ihdr, static_cast<std::uint32_t>(h));
    ihdr += std::string("\x10\x06\x00\x00\x00", 5);
    std::string png = "\x89PNG\r\n\x1a\n" + chunk("IHDR", ihdr);
    if (padding > 0)
        png += chunk("tEXt", "Comment" + std::string(1, '\0') + std::string(padding, 'p'));
    return png + chunk("IDAT", z) + chunk("IEND", "");
}

TEST(BoundedPng, A16BitRgbaFileIsReadAsTheHighBytesOfItsSamples) {
    const auto dir = scratch_dir("png16");
    const int w = 300, h = 200;
    std::mt19937 random(7);
    std::vector<std::uint16_t> samples(static_cast<std::size_t>(w * h * 4));
    for (auto& v : samples) v = static_cast<std::uint16_t>(random());
    std::ofstream(dir / "a.png", std::ios::binary) << png16(w, h, samples, 0);  // stored: large
    const io::Image image = io::read_png(dir / "a.png");
    ASSERT_EQ(image.width(), w);
    ASSERT_EQ(image.height(), h);
    const auto bytes = image.bytes();
    for (std::size_t i = 0; i < samples.size(); ++i) {
        ASSERT_EQ(static_cast<unsigned>(bytes[i]), samples[i] >> 8u) << "sample " << i;
    }
    const io::PngHeader header = io::read_png_header(dir / "a.png");
    EXPECT_EQ(header, (io::PngHeader{300, 200, 16, 6}));
}

TEST(BoundedPng, AFileLargerThanItsHeaderCanNeedIsRefusedBeforeItIsAllRead) {
    const auto dir = scratch_dir("png-padded");
    // 1 x 1 pixel: at most 9 bytes of rows + 1/16 + 1 KiB + 16 MiB of ancillary chunks
    const std::string png = png16(1, 1, {1, 2, 3, 4}, 9, (16u << 20) + 4096);
    std::ofstream(dir / "padded.png", std::ios::binary) << png;
    const std::string m = message_of([&] { (void)io::read_png(dir / "padded.png"); });
    EXPECT_EQ(m.rfind("cannot read PNG '" + (dir / "padded.png").string() + "': larger than ", 0),
              0u)
        << m;
    EXPECT_EQ(message_of([] { (void)io::read_png_header("/dev/zero"); }),
              "cannot read PNG '/dev/zero': not a PNG file (no PNG signature)");
}

// ------------------------------------------------------------------------------------------
// Outputs

TEST(Outputs, OutsideARunNothingIsRememberedAndARunForgetsWhenItEnds) {
    const auto dir = scratch_dir("out-scope");
    std::ofstream(dir / "in.png") << "x";
    (void)read_bounded(dir / "in.png", InputKind::scene);  // no run: a library caller
    io::claim_output(dir / "in.png", "-o");
    {
        const RunScope run;
        (void)read_bounded(dir / "in.png", InputKind::scene);
        EXPECT_THROW(io::claim_output(dir / "in.png", "-o"), InvalidInput);
    }
    io::claim_output(dir / "in.png", "-o");  // the run ended: forgotten
}

TEST(Outputs, AnOutputThatIsAnInputIsRefusedAndReplacingItCanBeAllowed) {
    const RunScope run;  // as main holds for a command
    const auto dir = scratch_dir("out-input");
    std::ofstream(dir / "in.toml") << "[sim]\n";
    (void)read_bounded(dir / "in.toml", InputKind::scene);
    fs::create_hard_link(dir / "in.toml", dir / "alias.toml");
    for (const fs::path& p : {dir / "in.toml", dir / "alias.toml", dir / "." / "in.toml"}) {
        EXPECT_NE(message_of([&] { io::claim_output(p, "-o"); }).find("the output is the input"),
                  std::string::npos)
            << p;
        EXPECT_THROW(io::write_file_atomic(p, std::as_bytes(std::span(std::string_view("x")))),
                     InvalidInput);
    }
    EXPECT_EQ(read_text(dir / "in.toml"), "[sim]\n");
    io::write_file_atomic(dir / "in.toml", std::as_bytes(std::span(std::string_view("saved"))),
                          io::InputReplace::allowed);
    EXPECT_EQ(read_text(dir / "in.toml"), "saved");
}

TEST(Outputs, TwoOutputsThatAreOneFileAreRefusedAndEmptyOrControlCharactersToo) {
    const RunScope run;
    const auto dir = scratch_dir("out-twice");
    io::claim_output(dir / "x" / "a.png", "-o");
    EXPECT_NE(message_of([&] {
                  io::claim_output(dir / "x" / ".." / "x" / "a.png", "--diff");
              }).find("the same file as the output -o"),
              std::string::npos);
    io::claim_output("/dev/null", "-o");
    io::claim_output("/dev/null", "--diff");  // a device may take several outputs
    EXPECT_EQ(message_of([] { io::claim_output("", "--diff"); }), "--diff '': an empty path");
    EXPECT_EQ(
        message_of([&] { io::claim_output(dir / "a\nb.png", "-o"); }),
        "-o '" + one_line((dir / "a\nb.png").string()) + "': a control character in the path");
}

TEST(Outputs, ADeviceIsWrittenInPlaceAndAFifoToo) {
    {
        io::AtomicFile null("/dev/null");
        null.write("bytes");
        null.commit();
    }
    struct stat st {};
    ASSERT_EQ(::lstat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    EXPECT_TRUE(io::is_stream_output("/dev/null"));
    EXPECT_TRUE(io::is_stream_output("/dev/stdout"));
    EXPECT_TRUE(io::is_stream_output("-"));

    const auto dir = scratch_dir("out-fifo");
    ASSERT_EQ(::mkfifo((dir / "f").c_str(), 0644), 0);
    std::string got;
    std::thread reader([&] { got = read_text(dir / "f"); });
    io::write_file_atomic(dir / "f", std::as_bytes(std::span(std::string_view("through"))));
    reader.join();
    EXPECT_EQ(got, "through");
    ASSERT_EQ(::lstat((dir / "f").c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(Outputs, ASymlinkIsWrittenThroughToItsTarget) {
    const auto dir = scratch_dir("out-link");
    fs::create_directories(dir / "real");
    std::ofstream(dir / "real" / "t.txt") << "old";
    fs::create_symlink("real/t.txt", dir / "link.txt");
    fs::create_symlink("real/new.txt", dir / "dangling.txt");
    io::write_file_atomic(dir / "link.txt", std::as_bytes(std::span(std::string_view("new"))));
    io::write_file_atomic(dir / "dangling.txt", std::as_bytes(std::span(std::string_view("n"))));
    EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
    EXPECT_TRUE(fs::is_symlink(dir / "dangling.txt"));
    EXPECT_EQ(read_text(dir / "real" / "t.txt"), "new");
    EXPECT_EQ(read_text(dir / "real" / "new.txt"), "n");
}

}  // namespace
}  // namespace phasespace

#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <string>
#include <utility>

#include "core/error.h"

namespace phasespace::io {
namespace {

constexpr std::size_t kBufferSize = 1 << 20;

std::string errno_text(int err) { return std::strerror(err); }

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
    throw WriteError("cannot write '" + path.string() + "': " + what + ": " + errno_text(err));
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path destination) : destination_(std::move(destination)) {
    namespace fs = std::filesystem;
    struct stat st {};
    const bool exists = ::stat(destination_.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        throw WriteError("cannot write '" + destination_.string() + "': it is a directory");
    }
    // /dev/stdout may lead to a regular file (a redirection): written in place, never replaced
    if (exists && (!S_ISREG(st.st_mode) || destination_.string().starts_with("/dev/"))) {
        fd_ = ::open(destination_.c_str(), O_WRONLY | O_CLOEXEC);
        if (fd_ < 0) fail(destination_, "open", errno);
    } else {
        fs::path folder = destination_.parent_path();
        if (folder.empty()) folder = ".";
        std::error_code ec;
        fs::create_directories(folder, ec);
        if (ec) {
            throw WriteError("cannot write '" + destination_.string() +
                             "': cannot create folder '" + folder.string() + "': " + ec.message());
        }
        // open(O_CREAT | O_EXCL, 0644) lets the kernel apply the umask: reading it with umask()
        // would briefly set it process-wide and race with other threads creating files.
        std::random_device random;
        for (int attempt = 0; fd_ < 0; ++attempt) {
            // Appended piecewise: GCC 12 at -O3 reports a false -Wrestrict for "." + std::string.
            std::string name = ".";
            name += destination_.filename().string();
            name += '.';
            name += std::to_string(random() % 1000000000u);
            name += ".tmp";
            const fs::path candidate = folder / name;
            fd_ = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
            if (fd_ >= 0) {
                temporary_ = candidate;
            } else if (errno != EEXIST || attempt == 100) {
                fail(destination_, "create temporary file", errno);
            }
        }
    }
}

AtomicFile AtomicFile::standard_output() {
    AtomicFile out;
    out.destination_ = "-";
    out.fd_ = ::dup(STDOUT_FILENO);
    if (out.fd_ < 0) fail("-", "duplicate standard output", errno);
    return out;
}

AtomicFile::~AtomicFile() { discard(); }

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : destination_(std::move(other.destination_)),
      temporary_(std::move(other.temporary_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::exchange(other.buffer_, nullptr)),
      used_(std::exchange(other.used_, 0)) {}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
    if (this != &other) {
        discard();
        destination_ = std::move(other.destination_);
        temporary_ = std::move(other.temporary_);
        fd_ = std::exchange(other.fd_, -1);
        buffer_ = std::exchange(other.buffer_, nullptr);
        used_ = std::exchange(other.used_, 0);
    }
    return *this;
}

void AtomicFile::write(std::span<const std::byte> bytes) {
    if (fd_ < 0) throw WriteError("cannot write '" + destination_.string() + "': file is closed");
    if (bytes.size() > kBufferSize - used_) {
        // what does not fit goes to the file at once, without a copy into the buffer (a
        // whole encoded image handed over in one write)
        flush();
        write_through(bytes.data(), bytes.size());
        return;
    }
    if (buffer_ == nullptr) buffer_ = new std::byte[kBufferSize];  // on the first small write
    std::memcpy(buffer_ + used_, bytes.data(), bytes.size());
    used_ += bytes.size();
}

void AtomicFile::write(std::string_view text) { write(std::as_bytes(std::span(text))); }

void AtomicFile::write_through(const std::byte* data, std::size_t size) {
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd_, data + done, size - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int err = errno;
            discard();
            fail(destination_, "write", err);
        }
        done += static_cast<std::size_t>(n);
    }
}

void AtomicFile::flush() {
    if (used_ == 0) return;
    write_through(buffer_, used_);
    used_ = 0;
}

void AtomicFile::commit() {
    if (fd_ < 0) throw WriteError("cannot write '" + destination_.string() + "': file is closed");
    flush();
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) {
        const int err = errno;
        discard();
        fail(destination_, "close", err);
    }
    if (!temporary_.empty()) {
        if (::rename(temporary_.c_str(), destination_.c_str()) != 0) {
            const int err = errno;
            discard();
            fail(destination_, "rename", err);
        }
        temporary_.clear();
    }
    delete[] std::exchange(buffer_, nullptr);
}

void AtomicFile::discard() noexcept {
    if (fd_ >= 0) ::close(std::exchange(fd_, -1));
    if (!temporary_.empty()) {
        ::unlink(temporary_.c_str());
        temporary_.clear();
    }
    delete[] std::exchange(buffer_, nullptr);
    used_ = 0;
}

void write_file_atomic(const std::filesystem::path& destination, std::span<const std::byte> bytes) {
    AtomicFile file(destination);
    file.write(bytes);
    file.commit();
}

}  // namespace phasespace::io

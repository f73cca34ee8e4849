#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <string>
#include <utility>

#include "core/bounded_read.h"
#include "core/error.h"
#include "core/streams.h"
#include "core/text.h"

namespace phasespace::io {
namespace {

constexpr std::size_t kBufferSize = 1 << 20;

std::string errno_text(int err) { return std::strerror(err); }

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int err) {
    throw WriteError("cannot write '" + path.string() + "': " + what + ": " + errno_text(err));
}

/// The fd that /dev/stdout, /dev/stderr, /dev/stdin, /dev/fd/N or /proc/self/fd/N names (-1
/// for any other path).
int own_fd(const std::filesystem::path& path) {
    const std::string p = path.lexically_normal().string();
    if (p == "/dev/stdout") return STDOUT_FILENO;
    if (p == "/dev/stderr") return STDERR_FILENO;
    for (const std::string_view prefix : {"/dev/fd/", "/proc/self/fd/"}) {
        if (!p.starts_with(prefix) || p.size() == prefix.size() || p.size() > prefix.size() + 6) {
            continue;
        }
        int fd = 0;
        for (const char ch : std::string_view(p).substr(prefix.size())) {
            if (ch < '0' || ch > '9') return -1;
            fd = fd * 10 + (ch - '0');
        }
        return fd;
    }
    return -1;
}

/// Where a chain of symlinks at `path` ends (the path itself when it is not a symlink); a
/// dangling link names the file to create.
std::filesystem::path link_target(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    fs::path at = path;
    for (int hops = 0; hops < 40; ++hops) {
        std::error_code ec;
        if (!fs::is_symlink(fs::symlink_status(at, ec))) return at;
        const fs::path next = fs::read_symlink(at, ec);
        if (ec) return at;
        at = next.is_absolute() ? next : at.parent_path() / next;
    }
    throw WriteError("cannot write '" + path.string() + "': too many levels of symbolic links");
}

/// Refuses `path` when it is a file this run has read; `flag` names the option in the message.
void refuse_input_path(const std::filesystem::path& path, std::string_view flag) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;
    const std::string input = input_path(st.st_dev, st.st_ino);
    if (input.empty()) return;
    // an input deleted or replaced since (a watched scene saved by rename) no longer owns its
    // inode, which the file system may give to a new file
    struct stat now {};
    if (::stat(input.c_str(), &now) != 0 || now.st_dev != st.st_dev || now.st_ino != st.st_ino) {
        return;
    }
    std::string message(flag);
    if (!message.empty()) message += ' ';
    // appended piecewise: GCC 12 -O3 reports a false -Wrestrict for "'" + std::string
    message += '\'';
    message += path.string();
    message += "': the output is the input '";
    message += input;
    message += "' of this command (refused: writing it would destroy the input)";
    throw InvalidInput(message);
}

}  // namespace

std::filesystem::path written_path(const std::filesystem::path& path) { return link_target(path); }

void refuse_input(const std::filesystem::path& path, std::string_view flag) {
    refuse_input_path(path, flag);
}

bool is_stream_output(const std::filesystem::path& path) {
    if (path == "-" || own_fd(path) >= 0) return true;
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

void claim_output(const std::filesystem::path& path, std::string_view flag) {
    const std::string shown = std::string(flag) + " '" + one_line(path.string()) + "'";
    if (path.empty()) throw InvalidInput(std::string(flag) + " '': an empty path");
    for (const char ch : path.string()) {
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
            throw InvalidInput(shown + ": a control character in the path");
        }
    }
    refuse_input_path(path, flag);
    std::string key;
    if (path == "-" || own_fd(path) == STDOUT_FILENO) {
        key = "fd:1";
    } else if (const int fd = own_fd(path); fd >= 0) {
        key = "fd:" + std::to_string(fd);
    } else {
        struct stat st {};
        if (::stat(path.c_str(), &st) == 0) {
            if (!S_ISREG(st.st_mode)) return;  // /dev/null twice is fine
            key = "inode:" + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
        } else {
            std::error_code ec;
            key = "path:" +
                  std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec).string();
        }
    }
    if (const std::string before = claim_output_key(key, shown); !before.empty()) {
        throw InvalidInput(shown + ": the same file as the output " + before +
                           " of this run (refused: one would overwrite the other)");
    }
}

AtomicFile::AtomicFile(std::filesystem::path destination, InputReplace replace)
    : destination_(std::move(destination)) {
    namespace fs = std::filesystem;
    if (destination_.empty()) throw WriteError("cannot write '': an empty path");
    if (const int own = own_fd(destination_); own >= 0) {
        if (own == STDOUT_FILENO && core::stdout_was_closed()) {
            throw WriteError("cannot write '" + destination_.string() +
                             "': standard output is closed");
        }
        fd_ = ::fcntl(own, F_DUPFD_CLOEXEC, 3);
        if (fd_ < 0) fail(destination_, "duplicate the file descriptor", errno);
        if (own == STDOUT_FILENO) core::claim_stdout();
        return;
    }
    if (replace == InputReplace::refused) refuse_input_path(destination_, "");
    // a symlink is written through: the temporary file goes beside its target
    const fs::path target = link_target(destination_);
    struct stat st {};
    const bool exists = ::stat(target.c_str(), &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        throw WriteError("cannot write '" + destination_.string() + "': it is a directory");
    }
    if (exists && !S_ISREG(st.st_mode)) {
        // a device, FIFO or socket: written in place, never replaced
        fd_ = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
        if (fd_ < 0) fail(destination_, "open", errno);
    } else {
        fs::path folder = target.parent_path();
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
            name += target.filename().string();
            name += '.';
            name += std::to_string(random() % 1000000000u);
            name += ".tmp";
            const fs::path candidate = folder / name;
            fd_ = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
            if (fd_ >= 0) {
                temporary_ = candidate;
                final_ = target;
            } else if (errno != EEXIST || attempt == 100) {
                fail(destination_, "create temporary file", errno);
            }
        }
    }
}

AtomicFile AtomicFile::standard_output() {
    AtomicFile out;
    out.destination_ = "-";
    if (core::stdout_was_closed()) throw WriteError("cannot write '-': standard output is closed");
    out.fd_ = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
    if (out.fd_ < 0) fail("-", "duplicate standard output", errno);
    core::claim_stdout();
    return out;
}

AtomicFile::~AtomicFile() { discard(); }

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : destination_(std::move(other.destination_)),
      temporary_(std::move(other.temporary_)),
      final_(std::move(other.final_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::exchange(other.buffer_, nullptr)),
      used_(std::exchange(other.used_, 0)) {}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
    if (this != &other) {
        discard();
        destination_ = std::move(other.destination_);
        temporary_ = std::move(other.temporary_);
        final_ = std::move(other.final_);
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
    // the new bytes are on disk before they replace the old file's
    if (!temporary_.empty() && ::fsync(fd_) != 0) {
        const int err = errno;
        discard();
        fail(destination_, "fsync", err);
    }
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) {
        const int err = errno;
        discard();
        fail(destination_, "close", err);
    }
    if (!temporary_.empty()) {
        if (::rename(temporary_.c_str(), final_.c_str()) != 0) {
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

void write_file_atomic(const std::filesystem::path& destination, std::span<const std::byte> bytes,
                       InputReplace replace) {
    AtomicFile file(destination, replace);
    file.write(bytes);
    file.commit();
}

}  // namespace phasespace::io

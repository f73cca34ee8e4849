#include "core/bounded_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <utility>

#include "core/error.h"

namespace phasespace {
namespace {

struct Inputs {
    std::mutex mutex;
    std::map<std::pair<dev_t, ino_t>, std::string> files;
    std::map<std::string, std::string> outputs;  ///< claimed output key -> its name
    int runs = 0;                                ///< active RunScopes
};

Inputs& inputs() {
    static Inputs* all = new Inputs;  // never destroyed: used until exit, from any thread
    return *all;
}

void remember(const struct stat& st, const std::filesystem::path& path) {
    // pipes and devices are not files an output could replace
    if (!S_ISREG(st.st_mode)) return;
    Inputs& in = inputs();
    const std::lock_guard lock(in.mutex);
    if (in.runs > 0) in.files.emplace(std::pair{st.st_dev, st.st_ino}, path.string());
}

[[noreturn]] void cannot(const std::filesystem::path& path, std::string_view what,
                         const std::string& why, int err) {
    std::string message = path.string();
    message += ": cannot read the ";
    message += what;
    message += " (" + why + ")";
    throw InputError(message, why, err);
}

[[noreturn]] void cannot(const std::filesystem::path& path, std::string_view what, int err) {
    cannot(path, what, std::strerror(err), err);
}

[[noreturn]] void too_large(const std::filesystem::path& path, std::string_view what,
                            std::size_t cap) {
    std::string message = path.string();
    message += ": the ";
    message += what;
    std::string reason = "larger than ";
    reason += byte_size_text(cap);
    reason += " (the limit for a ";
    reason += what;
    reason += ")";
    message += " is " + reason;
    throw InputError(message, reason, 0);
}

}  // namespace

std::string_view input_name(InputKind kind) {
    switch (kind) {
        case InputKind::scene:
            return "scene file";
        case InputKind::manifest:
            return "manifest";
        case InputKind::font:
            return "font";
        case InputKind::shader:
            return "shader file";
        case InputKind::image:
            return "PNG";
    }
    return "file";
}

std::size_t input_cap(InputKind kind) {
    constexpr std::size_t MiB = std::size_t{1} << 20;
    switch (kind) {
        case InputKind::scene:
        case InputKind::manifest:
            return 16 * MiB;
        case InputKind::font:
            return 64 * MiB;
        case InputKind::shader:
            return 1 * MiB;
        case InputKind::image:
            return 4096 * MiB;  // the caller's header cap decides
    }
    return 16 * MiB;
}

std::string byte_size_text(std::size_t bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB"};
    double x = static_cast<double>(bytes);
    int u = 0;
    while (x >= 1024 && u < 3) x /= 1024, ++u;
    char buf[48];
    if (u == 0) {
        std::snprintf(buf, sizeof buf, "%zu bytes", bytes);
    } else {
        std::snprintf(buf, sizeof buf, "%.4g %s", x, units[u]);
    }
    return buf;
}

static std::string read_bounded_unguarded(const std::filesystem::path& path,
                                          const BoundedRead& how);

std::string read_bounded(const std::filesystem::path& path, InputKind kind) {
    return read_bounded(path, BoundedRead{input_name(kind), input_cap(kind), 0, {}});
}

std::string read_bounded(const std::filesystem::path& path, const BoundedRead& how) {
    try {
        return read_bounded_unguarded(path, how);
    } catch (const std::bad_alloc&) {
        std::string message = path.string();
        message += ": out of memory reading the ";
        message += how.what;
        throw Error(message + " (at most " + byte_size_text(how.cap) + ")", exit_code::failure);
    }
}

static std::string read_bounded_unguarded(const std::filesystem::path& path,
                                          const BoundedRead& how) {
    if (path.empty()) cannot(path, how.what, "empty path", 0);
    // a FIFO's open waits for its writer (a non-blocking open would read an early EOF)
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) cannot(path, how.what, errno);
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) cannot(path, how.what, errno);
    if (S_ISDIR(st.st_mode)) cannot(path, how.what, "it is a folder", 0);
    std::size_t cap = how.cap;
    if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > cap && !how.cap_from_header) {
        too_large(path, how.what, cap);
    }
    remember(st, path);
    std::string out;
    if (S_ISREG(st.st_mode)) out.reserve(std::min<std::size_t>(st.st_size, cap) + 1);
    std::size_t limit = how.header_bytes > 0 ? how.header_bytes : cap + 1;
    bool header_done = how.header_bytes == 0;
    char chunk[1 << 16];
    for (;;) {
        if (out.size() >= limit) {
            if (!header_done) {
                header_done = true;
                cap = std::min(cap, how.cap_from_header(out));
                if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > cap) {
                    too_large(path, how.what, cap);
                }
                limit = cap + 1;
                continue;
            }
            too_large(path, how.what, cap);
        }
        const std::size_t want = std::min(sizeof chunk, limit - out.size());
        const ssize_t n = ::read(fd, chunk, want);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) cannot(path, how.what, errno);
        if (n == 0) break;
        out.append(chunk, static_cast<std::size_t>(n));
    }
    if (!header_done && how.cap_from_header && out.size() > cap) {
        too_large(path, how.what, cap);
    }
    if (!header_done && how.cap_from_header) (void)how.cap_from_header(out);
    return out;
}

std::string read_tail(const std::filesystem::path& path, std::size_t bytes) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return {};
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return {};
    const auto size = static_cast<std::size_t>(st.st_size);
    const std::size_t start = size > bytes ? size - bytes : 0;
    std::string out(size - start, '\0');
    std::size_t done = 0;
    while (done < out.size()) {
        const ssize_t n =
            ::pread(fd, out.data() + done, out.size() - done, static_cast<off_t>(start + done));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
    }
    out.resize(done);
    return out;
}

RunScope::RunScope() {
    Inputs& in = inputs();
    const std::lock_guard lock(in.mutex);
    ++in.runs;
}

RunScope::~RunScope() {
    Inputs& in = inputs();
    const std::lock_guard lock(in.mutex);
    if (--in.runs > 0) return;
    in.files.clear();
    in.outputs.clear();
}

std::string claim_output_key(const std::string& key, const std::string& shown) {
    Inputs& in = inputs();
    const std::lock_guard lock(in.mutex);
    if (in.runs == 0) return {};
    const auto [it, fresh] = in.outputs.emplace(key, shown);
    return fresh ? std::string() : it->second;
}

void note_input(const std::filesystem::path& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) remember(st, path);
}

bool is_input(dev_t device, ino_t inode) {
    Inputs& in = inputs();
    const std::lock_guard lock(in.mutex);
    return in.files.contains({device, inode});
}

std::string input_path(dev_t device, ino_t inode) {
    Inputs& in = inputs();
    const std::lock_guard lock(in.mutex);
    const auto it = in.files.find({device, inode});
    return it == in.files.end() ? std::string() : it->second;
}

}  // namespace phasespace

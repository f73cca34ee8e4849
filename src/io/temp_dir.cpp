#include "io/temp_dir.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "core/bounded_read.h"
#include "core/error.h"

namespace phasespace::io {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& prefix) {
    std::error_code ec;
    const fs::path tmp = fs::temp_directory_path(ec);
    std::string pattern = (tmp / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) {
        throw WriteError("cannot create a temporary folder in " + tmp.string() + ": " +
                         std::strerror(errno));
    }
    path_ = pattern;
}

TempDir::~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

fs::path find_on_path(const std::string& name) {
    const char* path = std::getenv("PATH");
    const std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
    std::size_t start = 0;
    while (start <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const fs::path dir = dirs.substr(start, end - start);
        const fs::path exe = (dir.empty() ? "." : dir) / name;
        std::error_code ec;
        if (::access(exe.c_str(), X_OK) == 0 && !fs::is_directory(exe, ec)) return exe;
        start = end + 1;
    }
    return {};
}

std::vector<std::string> last_lines(const fs::path& path, std::size_t count,
                                    std::size_t max_bytes) {
    const std::string text = read_tail(path, max_bytes);
    std::vector<std::string> all;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        if (end > start) all.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    if (all.size() > count) all.erase(all.begin(), all.end() - std::ptrdiff_t(count));
    return all;
}

}  // namespace phasespace::io

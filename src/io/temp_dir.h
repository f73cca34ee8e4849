#pragma once
// What the commands that run child processes share: a private temporary folder, the lookup of
// a program on PATH, and the last lines of a child's log for a message.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace phasespace::io {

/// A private folder (mode 0700, mkdtemp) in the system's temporary folder, removed with
/// everything in it on destruction.
class TempDir {
  public:
    /// Makes TMPDIR/PREFIX-XXXXXX; throws WriteError (exit 4) when it cannot.
    explicit TempDir(const std::string& prefix);
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

/// The executable `name` in the first folder of $PATH that has one (as execvp looks; an empty
/// entry is the current folder; without PATH, /usr/local/bin:/usr/bin:/bin), or empty.
std::filesystem::path find_on_path(const std::string& name);

/// The last `count` non-empty lines of the last `max_bytes` of the file at `path` (a log of any
/// size), oldest first; none when it cannot be read.
std::vector<std::string> last_lines(const std::filesystem::path& path, std::size_t count,
                                    std::size_t max_bytes = std::size_t{64} << 10);

}  // namespace phasespace::io

#pragma once
// The one reader of every input file: a size cap per kind of input, so that /dev/zero, a huge
// file or an endless pipe ends promptly with one line instead of exhausting memory. Regular
// files, FIFOs and pipes (process substitution) and character devices are read alike; every
// file it reads is remembered (device + inode) so that no output of the same run replaces it
// (io/atomic_file.h refuses such an output).

#include <sys/types.h>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

#include "core/error.h"

namespace phasespace {

/// What read_bounded throws: a ReadError whose message names the path, with the reason alone
/// (and the errno, 0 for "too large" or "a folder") for callers that word their own message.
class InputError : public ReadError {
  public:
    InputError(const std::string& message, std::string reason, int err)
        : ReadError(message), reason_(std::move(reason)), errno_(err) {}
    const std::string& reason() const noexcept { return reason_; }
    int error_number() const noexcept { return errno_; }

  private:
    std::string reason_;
    int errno_;
};

/// The kinds of inputs and their caps (README "Limits").
enum class InputKind {
    scene,     ///< a scene file: 16 MiB
    manifest,  ///< a golden manifest or fingerprint file: 16 MiB
    font,      ///< a TrueType font: 64 MiB
    shader,    ///< a GLSL source in --shader-dir: 1 MiB
    image,     ///< a PNG: capped by the caller from its header (see BoundedRead)
};

/// "scene file", "manifest", "font", "shader file", "PNG".
std::string_view input_name(InputKind kind);
/// The cap of a kind in bytes.
std::size_t input_cap(InputKind kind);

/// How one input is read: its name in messages, its cap and, optionally, a tighter cap
/// computed from its first `header_bytes` bytes (a PNG's pixel count) before the rest is read.
struct BoundedRead {
    std::string_view what;  ///< "scene file"
    std::size_t cap = 0;
    std::size_t header_bytes = 0;
    /// Given the first min(header_bytes, size) bytes, the cap for the whole file; may throw.
    std::function<std::size_t(std::string_view header)> cap_from_header;
};

/// The whole content of `path`. Throws ReadError (exit code 3) "PATH: cannot read the WHAT
/// (reason)" when it cannot be opened, is a folder or fails, and "PATH: the WHAT is larger
/// than CAP (the limit for WHATs)" as soon as more than the cap has arrived.
std::string read_bounded(const std::filesystem::path& path, const BoundedRead& how);
std::string read_bounded(const std::filesystem::path& path, InputKind kind);

/// "16 MiB", "1.5 KiB", "12 bytes".
std::string byte_size_text(std::size_t bytes);

/// The last `bytes` bytes of the file at `path` (all of it when shorter; "" when unreadable):
/// a bounded tail of a log that may be of any size.
std::string read_tail(const std::filesystem::path& path, std::size_t bytes);

/// A run of a command: inputs are remembered and outputs claimed only while one is active
/// (main holds one for the whole process; golden's run_golden holds its own, so a test or tool
/// calling it in-process is unaffected by what it read). When the outermost ends, what was
/// read and claimed is forgotten.
class RunScope {
  public:
    RunScope();
    ~RunScope();
    RunScope(const RunScope&) = delete;
    RunScope& operator=(const RunScope&) = delete;
};

/// Claims the output `key` (a device + inode or a path, see io::claim_output) for this run
/// under the name `shown`; returns "" or the name of the output that claimed it before.
std::string claim_output_key(const std::string& key, const std::string& shown);

/// Records `path` (if it exists) as an input of this run, as read_bounded does for what it
/// reads: for inputs read by someone else (a child process, a library).
void note_input(const std::filesystem::path& path);
/// Whether the file with this device and inode is an input of this run.
bool is_input(dev_t device, ino_t inode);
/// The path an input with this device and inode was read as ("" when it is none).
std::string input_path(dev_t device, ino_t inode);

}  // namespace phasespace

#pragma once
// Output files that never exist half-written under their final name.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

namespace phasespace::io {

// The one output-path mechanism of every command:
// - claim_output() before any work: refuses an empty path, an output that is (realpath, or
//   the same device + inode through a hard link) an input of the run (core/bounded_read.h
//   remembers every input read) and two outputs of one run that are the same file;
// - AtomicFile writes it: a regular file or a new path under a temporary name, fsync'ed and
//   renamed into place; an existing character device, FIFO or socket is opened and written in
//   place; /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N are the process's own fd N;
//   a symlink is written through (its target is replaced, the link stays).

/// Whether an output may replace a file this run has read (interactive's `save` over the scene
/// it edits, golden's fingerprint file): by default it may not.
enum class InputReplace { refused, allowed };

/// Checks an output of this run before any work: throws InvalidInput (exit code 2) naming
/// `flag` ("--diff") and the path when it is empty, contains a control character, is an input
/// of the run, or is the same file as an output claimed before.
void claim_output(const std::filesystem::path& path, std::string_view flag);

/// The input half of claim_output: throws InvalidInput naming `flag` when `path` is a file
/// this run has read (for outputs that several producers may share, such as golden baselines).
void refuse_input(const std::filesystem::path& path, std::string_view flag);

/// The file a write to `path` replaces: where a chain of symlinks at `path` ends (a dangling
/// link names the file to create), `path` itself when it is no symlink. Writers that cannot
/// use AtomicFile (ffmpeg's output) put their temporary file beside it and rename onto it, so
/// that a link is written through as AtomicFile does. Throws WriteError past 40 links.
std::filesystem::path written_path(const std::filesystem::path& path);

/// Whether `path` names a stream rather than a file to be replaced: the process's standard
/// output or error, an fd, an existing character device, FIFO or socket. Nothing but the
/// output's bytes may then go to stdout when it is stdout (see core/streams.h).
bool is_stream_output(const std::filesystem::path& path);

/// A file written under a temporary name in its destination folder and renamed into place by
/// commit() (see above for devices, stdout and symlinks). Missing parent folders are created.
/// Destroying an uncommitted AtomicFile removes the temporary file. Errors throw
/// WriteError (exit code 4) naming the destination and the errno; a destination that is an
/// input of the run is refused with InvalidInput unless `replace` allows it.
class AtomicFile {
  public:
    explicit AtomicFile(std::filesystem::path destination,
                        InputReplace replace = InputReplace::refused);
    /// A writer to the process's standard output (named "-" in messages).
    static AtomicFile standard_output();
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&& other) noexcept;

    /// Appends bytes (buffered); throws on a write error such as a full disk.
    void write(std::span<const std::byte> bytes);
    void write(std::string_view text);
    /// Flushes, closes and renames the temporary file to the destination.
    void commit();

    const std::filesystem::path& destination() const { return destination_; }

  private:
    AtomicFile() = default;
    void flush();
    void write_through(const std::byte* data, std::size_t size);  ///< unbuffered, whole
    void discard() noexcept;

    std::filesystem::path destination_;
    std::filesystem::path temporary_;  ///< empty when writing the destination directly
    std::filesystem::path final_;      ///< what the temporary file is renamed to (a link's target)
    int fd_ = -1;
    std::byte* buffer_ = nullptr;  ///< allocated by the first write that is buffered
    std::size_t used_ = 0;
};

/// Writes `bytes` to `destination` atomically (see AtomicFile).
void write_file_atomic(const std::filesystem::path& destination, std::span<const std::byte> bytes,
                       InputReplace replace = InputReplace::refused);

}  // namespace phasespace::io

#pragma once
// Output files that never exist half-written under their final name.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>

namespace phasespace::io {

/// A file written under a temporary name in its destination folder and renamed into place by
/// commit(). Missing parent folders are created. If the destination already exists and is not
/// a regular file (a device such as /dev/stdout or /dev/full), or it is under /dev/ (where
/// /dev/stdout may lead to a redirected regular file), it is written directly.
/// Destroying an uncommitted AtomicFile removes the temporary file. Errors throw
/// WriteError (exit code 4) naming the destination.
class AtomicFile {
  public:
    explicit AtomicFile(std::filesystem::path destination);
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
    int fd_ = -1;
    std::byte* buffer_ = nullptr;  ///< allocated by the first write that is buffered
    std::size_t used_ = 0;
};

/// Writes `bytes` to `destination` atomically (see AtomicFile).
void write_file_atomic(const std::filesystem::path& destination, std::span<const std::byte> bytes);

}  // namespace phasespace::io

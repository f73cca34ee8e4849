#pragma once
// The HDF5 files of `simulate` (libhdf5): datasets q, v and energy [run][spring][sample],
// chunked and compressed (shuffle + deflate), written a block of springs at a time so that
// memory holds one block; t [run][sample], step [sample], spring, m, k, c [spring]; root
// attributes format, phasespace_version, scheme and dt (one entry per run), steps, every. The
// bytes depend on the values only: no timestamps, fixed format versions (HDF5 1.10).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace phasespace::io {

/// The shape and labels of one file: runs x springs x samples.
struct SampleFileLayout {
    std::vector<std::string> schemes;   ///< per run
    std::vector<double> dt;             ///< per run [s]
    std::int64_t steps = 0, every = 1;  ///< of every run
    std::vector<std::int64_t> sample_steps;
    std::size_t springs = 0;
    std::size_t runs() const { return schemes.size(); }
    std::size_t samples() const { return sample_steps.size(); }
};

/// Per spring: its index in the whole ensemble and its parameters.
struct SpringColumns {
    std::vector<std::int64_t> spring;
    std::vector<double> m, k, c;
};

/// The springs of one block written or read at a time: the same partition for a whole run, a
/// shard's merge and every thread count (chunks are then written in the same order).
std::size_t sample_file_block_springs(std::size_t samples);

/// An HDF5 file being written under a temporary name beside `destination`, renamed into place
/// by commit(); destroying it uncommitted removes the temporary file. Errors throw WriteError
/// naming the destination.
class Hdf5SampleWriter {
  public:
    Hdf5SampleWriter(std::filesystem::path destination, const SampleFileLayout& layout,
                     const SpringColumns& springs);
    ~Hdf5SampleWriter();
    Hdf5SampleWriter(const Hdf5SampleWriter&) = delete;
    Hdf5SampleWriter& operator=(const Hdf5SampleWriter&) = delete;

    /// Writes springs [first, first + count) of run `run`: q, v and energy each count x
    /// samples values, spring-major.
    void write_block(std::size_t run, std::size_t first, std::size_t count, const double* q,
                     const double* v, const double* energy);
    /// Closes the file and renames it to the destination.
    void commit();

  private:
    struct Handles;
    std::filesystem::path destination_, temporary_;
    SampleFileLayout layout_;
    Handles* h_ = nullptr;
};

/// An HDF5 file Hdf5SampleWriter wrote, read back block by block (for `merge`). Errors throw
/// ReadError naming the file.
class Hdf5SampleReader {
  public:
    explicit Hdf5SampleReader(const std::filesystem::path& file);
    ~Hdf5SampleReader();
    Hdf5SampleReader(const Hdf5SampleReader&) = delete;
    Hdf5SampleReader& operator=(const Hdf5SampleReader&) = delete;

    const SampleFileLayout& layout() const { return layout_; }
    const SpringColumns& springs() const { return springs_; }
    /// Reads springs [first, first + count) of run `run` into count x samples values each.
    void read_block(std::size_t run, std::size_t first, std::size_t count, double* q, double* v,
                    double* energy) const;

  private:
    struct Handles;
    std::filesystem::path file_;
    SampleFileLayout layout_;
    SpringColumns springs_;
    Handles* h_ = nullptr;
};

}  // namespace phasespace::io

#pragma once
// The sample files of `simulate` and `merge`: CSV, NPY (a structured array, one record per CSV
// row) and HDF5 (io/hdf5.h), written a block of springs at a time while the runs are stepped,
// and shards of one ensemble (`simulate --springs A:B`) merged into the file of the whole run.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/hdf5.h"
#include "sim/ensemble.h"
#include "sim/trajectory.h"

namespace phasespace::app {

enum class DataFormat { csv, npy, hdf5 };

/// The format of `simulate -o OUTPUT --format FORMAT`: FORMAT when given ("" = none), else
/// OUTPUT's extension (.csv, .npy, .h5 or .hdf5), else CSV. Throws InvalidInput for an unknown
/// format or one that contradicts a known extension of OUTPUT.
DataFormat data_format(const std::string& format, const std::string& output);

/// The springs [begin, end) of `simulate --springs A:B` (0-based, B excluded; "A:" and ":B"
/// run to the ends) of an ensemble of `springs` springs ("" = all). Throws InvalidInput
/// naming --springs for a malformed or empty slice or one past the end.
struct SpringSlice {
    std::size_t begin = 0, end = 0;
};
SpringSlice parse_spring_slice(const std::string& text, std::size_t springs);

/// The first row of a run whose energy overflowed while q and v are finite.
struct EnergyOverflow {
    std::size_t rows = 0;  ///< how many rows
    std::size_t spring = 0;
    std::int64_t step = 0;
};

/// What a sample file holds: its runs, samples and springs (the slice's), the slice's first
/// spring in the whole ensemble, and whether a CSV starts with its header line.
struct SampleFileSpec {
    io::SampleFileLayout layout;
    std::size_t first_spring = 0;
    bool header = true;
};

/// A sample file being written: blocks of springs in order, run by run, then commit().
class SampleSink {
  public:
    virtual ~SampleSink() = default;
    /// Springs [first, first + params.size()) of the file (relative to its first spring) of run
    /// `run`, recorded in `traj`; `params` gives their m and k for the energy. Counts the rows
    /// whose energy overflowed though q and v are finite into `overflow`.
    virtual void write_block(std::size_t run, std::size_t first, const sim::Ensemble& params,
                             const sim::Trajectory& traj, EnergyOverflow& overflow) = 0;
    /// Completes the file (renamed into place).
    virtual void commit() = 0;
};

/// A sink writing `output` ("-" = standard output, not for HDF5) in `format`; `springs` holds
/// the file's springs (m, k, c: the HDF5 columns).
std::unique_ptr<SampleSink> make_sample_sink(DataFormat format, const std::string& output,
                                             const SampleFileSpec& spec,
                                             const sim::Ensemble& springs);

/// The springs of one block the runs are stepped and written in (io::sample_file_block_springs).
std::size_t sample_block_springs(std::size_t samples);

/// Merges shard files of one ensemble (`simulate --springs` slices in spring order, all in
/// one format) into the file the whole run writes, byte for byte: `output` in `format`.
/// Throws ReadError for an unreadable shard and InvalidInput for shards that do not fit
/// together (other runs or samples, springs not contiguous).
void merge_sample_files(DataFormat format, const std::vector<std::string>& shards,
                        const std::string& output);

}  // namespace phasespace::app

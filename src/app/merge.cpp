// `phasespace merge`: the shards of a `simulate --springs A:B` run joined into its whole file.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/density_counts.h"
#include "app/options.h"
#include "app/sample_output.h"
#include "core/bounded_read.h"
#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"

namespace phasespace::app {
namespace {

namespace fs = std::filesystem;

struct MergeOptions {
    std::vector<std::string> shards;
    std::string output;
    std::string format;
    bool density = false;
};

int run_merge(const MergeOptions& o) {
    if (o.density) {
        for (const std::string& shard : o.shards) note_input(shard);
        if (o.output != "-") {
            check_output_extension(o.output, {".npy"}, false, "-o", "merge");
            io::claim_output(o.output, "-o");
        }
        sum_density_counts(o.shards, o.output);
        return exit_code::ok;
    }
    const DataFormat format = data_format(o.format, o.output);
    for (const std::string& shard : o.shards) {
        if (data_format("", shard) != format)
            throw InvalidInput(std::string("merge: '") + one_line(shard) +
                               "' is not a file of the format -o '" + one_line(o.output) +
                               "' names");
    }
    for (const std::string& shard : o.shards) {
        // a shard is read twice (its blocks, then their bytes): a pipe or a device cannot be
        std::error_code ec;
        const fs::file_status st = fs::status(shard, ec);
        if (!fs::exists(st))
            throw ReadError(std::string("merge: '") + one_line(shard) + "': no such file");
        if (!fs::is_regular_file(st))
            throw ReadError(std::string("merge: '") + one_line(shard) +
                            "' is not a regular file (a shard is read twice: not a folder, pipe "
                            "or device)");
        note_input(shard);  // -o may not name it
    }
    if (o.output != "-") {
        check_output_extension(o.output, {".csv", ".npy", ".h5", ".hdf5"}, false, "-o", "merge");
        io::claim_output(o.output, "-o");
    }
    if (format == DataFormat::hdf5 && (o.output == "-" || io::is_stream_output(o.output)))
        throw InvalidInput(std::string("-o ") + one_line(o.output) +
                           ": an HDF5 file needs a file to seek in, not a stream");
    merge_sample_files(format, o.shards, o.output);
    return exit_code::ok;
}

}  // namespace

void add_merge_command(CLI::App& app, int& status) {
    const auto [cmd, o] = add_command<MergeOptions>(
        app, status, run_merge, "merge",
        "Join the shards of a `simulate --springs A:B` run (in spring order, one format: CSV, "
        "NPY or HDF5) into the file the whole run writes, byte for byte");
    cmd->add_option("shards", o->shards, "Shard files, in spring order")->required();
    cmd->add_option("--output,-o", o->output, "File to write ('-' = standard output; not HDF5)")
        ->required();
    cmd->add_option("--format,-f", o->format, "csv, npy or hdf5; default: by -o's extension");
    cmd->add_flag("--density", o->density,
                  "The shards are density counts (`render --springs A:B --density-counts`): "
                  "write their sum (a .npy) for `render --density-from`");
}

}  // namespace phasespace::app

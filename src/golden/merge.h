#pragma once
// `phasespace golden merge-reports DIR...`: the report folders of several runs (the shards of
// one suite, --shard I/N) merged into one report.html, junit.xml and report.json.

#include <filesystem>
#include <vector>

namespace phasespace::golden {

struct MergeSummary {
    int reports = 0, cases = 0, passed = 0, failed = 0, written = 0, updated = 0, flaky = 0;
    std::filesystem::path html, junit, json;
    int exit_code() const;  ///< 1 when a merged case failed, else 0
};

/// Reads DIR/report.json of every folder (Error, exit 3, naming the file when one is missing or
/// not a report), writes the merged report files into `out` atomically (WriteError, exit 4) and
/// copies the failed cases' kept images next to them.
MergeSummary merge_reports(const std::vector<std::filesystem::path>& dirs,
                           const std::filesystem::path& out);

}  // namespace phasespace::golden

#pragma once
// `phasespace golden approve`: the actual images a report kept become the new baselines of the
// rendering environment's set (assets/docs/golden.md#approve).

#include <filesystem>
#include <string>
#include <vector>

#include "golden/manifest.h"

namespace phasespace::golden {

struct ApproveParams {
    std::filesystem::path report_dir;  ///< holds report.json and the kept NAME.actual.png
    std::vector<std::string> cases;    ///< case names; with `all_failed` ignored
    bool all_failed = false;           ///< every case the report failed with an actual image
};

/// One approved case: the files written (baseline PNG, hashes.toml, fingerprint file).
struct Approved {
    std::string name;
    std::vector<std::filesystem::path> written;
};

/// The manifest a report was made from (report.json's manifest_absolute). Throws Error (exit 3)
/// when REPORT_DIR/report.json cannot be read or is not a golden report.
std::filesystem::path report_manifest(const std::filesystem::path& report_dir);

/// Writes each selected case's kept actual image as its baseline (atomically, with its pixel
/// hash when the case stores one and the report's fingerprint) into the set the run wrote to
/// (report.json's baseline_write_set) or, without sets, the case's baseline path. Every case is
/// checked before anything is written. Throws InvalidInput (exit 2) for a case that is not in
/// the report or the manifest, did not fail, kept no actual image, whose baseline changed after
/// the report was written (a stale report), or when the report was made from another manifest
/// or a baseline would replace the manifest or a scene; Error (exit 3) when report.json or an
/// actual image cannot be read; WriteError (exit 4) when a baseline cannot be written.
std::vector<Approved> approve_baselines(const Manifest& manifest, const ApproveParams& params);

}  // namespace phasespace::golden

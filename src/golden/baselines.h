#pragma once
// Baseline sets per rendering environment (baselines/<key>/NAME.png, assets/docs/golden.md):
// the environment's key and its fallback chain, hash baselines (hashes.toml) and the lookup of
// a case's baseline along the chain.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "golden/fingerprint.h"
#include "io/image.h"

namespace phasespace::golden {

/// The sets a run looks in, most specific first: RENDERER-DRIVER-BACKEND, RENDERER-DRIVER,
/// RENDERER, default (e.g. llvmpipe-mesa-22.3.6-osmesa, llvmpipe-mesa-22.3.6, llvmpipe,
/// default); without GL: nogl, default. The first is where new baselines are written.
std::vector<std::string> baseline_set_chain(const Fingerprint& fingerprint);

/// SHA-256 of the decoded pixels, as 64 hex digits: the width and height as 4-byte big-endian
/// integers, then the RGBA8 bytes row by row, top row first.
std::string pixel_sha256(const io::Image& image);

/// Case name -> pixel_sha256, one set's hashes.toml.
using Hashes = std::map<std::string, std::string>;

/// Reads a hashes.toml ([hashes] NAME = "64 hex digits"); a missing file gives none. Throws
/// ManifestError (file:line:column) when it is not one.
Hashes read_hashes(const std::filesystem::path& path);

/// Writes a hashes.toml atomically, names in order.
void write_hashes(const std::filesystem::path& path, const Hashes& hashes);

/// Where a case's baseline was found.
struct BaselineLookup {
    std::string set;              ///< the set used (or, when none has it, the one to write)
    bool fallback = false;        ///< `set` is not the chain's first
    std::filesystem::path image;  ///< SET/NAME.png (it may not exist)
    bool has_image = false;
    std::optional<std::string> hash;  ///< the set's hash for the case
};

/// Looks `file` (a case's baseline file name) and `name` (its hash key) up in the sets of
/// `chain` under `root`: the first set holding the image or a hash wins; none: the first set.
BaselineLookup find_baseline(const std::filesystem::path& root,
                             const std::vector<std::string>& chain,
                             const std::filesystem::path& file, const std::string& name,
                             std::map<std::string, Hashes>& hash_cache);

}  // namespace phasespace::golden

namespace phasespace::golden {

struct Manifest;

/// What `golden prune` found: one line per unused baseline file or stale hash or fingerprint
/// entry ("baselines/default/old.png", "baselines/default/hashes.toml: old").
struct PruneResult {
    std::vector<std::string> unused;
};

/// Lists (and unless `dry_run`, removes atomically) the PNGs of every baseline set that no case
/// of `manifest` uses, and the entries of hashes.toml and fingerprint.toml files naming no case.
/// Throws InvalidInput (exit 2) when the manifest has no `baselines` folder.
PruneResult prune_baselines(const Manifest& manifest, bool dry_run);

}  // namespace phasespace::golden

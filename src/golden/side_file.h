#pragma once
// Internal: the small TOML files that sit beside golden baselines (fingerprint.toml,
// hashes.toml), read through the bounded reader and the TOML guard, as the manifest is.

#include <filesystem>
#include <optional>
#include <string>

#include "toml/include.h"

namespace phasespace::golden {

/// "path:line:col" of a node of the side file at `path`.
std::string where(const std::filesystem::path& path, const toml::source_region& r);

/// The table of the side file at `path`, nullopt when there is none; throws ManifestError
/// naming path:line:col for a file that is not TOML (or that toml++ must not see).
std::optional<toml::table> read_side_file(const std::filesystem::path& path);

}  // namespace phasespace::golden

#pragma once
// The rendering environment a baseline was made in (what `phasespace info` reports), stored per
// case in a fingerprint.toml next to the manifest.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace phasespace::golden {

struct Fingerprint {
    std::string phasespace;   ///< tool version
    std::string backend;      ///< osmesa, egl, or "unavailable: why"
    std::string gl_renderer;  ///< GL_RENDERER
    std::string gl_version;   ///< GL_VERSION
    std::string glsl;         ///< GL_SHADING_LANGUAGE_VERSION
    friend bool operator==(const Fingerprint&, const Fingerprint&) = default;
};

/// "backend osmesa -> egl", one entry per field that differs from `stored` to `current`.
std::vector<std::string> fingerprint_differences(const Fingerprint& stored,
                                                 const Fingerprint& current);

/// Case name -> the fingerprint its baseline was written with.
using Fingerprints = std::map<std::string, Fingerprint>;

/// Reads a fingerprint file; a missing file gives none. Throws ManifestError (file:line) when
/// it is not a fingerprint file.
Fingerprints read_fingerprints(const std::filesystem::path& path);

/// Writes `fingerprints` atomically (cases in name order, so the bytes depend on the content).
void write_fingerprints(const std::filesystem::path& path, const Fingerprints& fingerprints);

}  // namespace phasespace::golden
